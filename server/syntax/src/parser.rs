//! Recursive-descent parser for VRML97 (ISO/IEC 14772-1 Annex A) and the X3D classic
//! statements, building the lossless green tree.
//!
//! Errors never stop the parse: unexpected tokens are wrapped in an `Error` node, missing
//! tokens become zero-width `Error` nodes, and the parser resynchronises at `}`, `]`, the next
//! name or statement keyword. A closing bracket only closes the construct it belongs to: a `]`
//! inside a node body ends the body only when a `[` is open around it, so one missing brace
//! does not cascade.

use std::sync::Arc;

use crate::lexer::{LexToken, Lexed};
use crate::token::ArrayInfo;
use crate::token::TokenKind as T;
use crate::tree::{GreenChild, GreenNode, GreenToken, NodeKind as N};

/// Region kinds the parser can start in: the whole file, or one balanced region of it.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Entry {
    Root,
    /// Top-level statements from a statement boundary after the header.
    Statements,
    Body,
    ProtoBody,
    MfValue,
    Interface {
        values: bool,
    },
}

pub(crate) struct Parser<'t> {
    text: &'t [u8],
    toks: &'t [LexToken],
    arrays: &'t [ArrayInfo],
    pos: usize,
    /// Byte offset of `toks[pos]`, and index in `arrays` of the next number array.
    offset: usize,
    array: usize,
    stack: Vec<(N, Vec<GreenChild>)>,
    /// Open delimiters around the current position (`{` or `[`), outermost first.
    open: Vec<T>,
}

/// Deeper nesting than this is an error: it keeps every recursive walk of the tree (parsing,
/// checking, printing, dropping) far from the end of the stack. Real scenes nest a few dozen
/// levels.
pub(crate) const MAX_DEPTH: usize = 400;

const X3D_STATEMENTS: [&[u8]; 6] = [
    b"PROFILE",
    b"COMPONENT",
    b"META",
    b"UNIT",
    b"IMPORT",
    b"EXPORT",
];
const X3D_ACCESS: [&[u8]; 4] = [
    b"initializeOnly",
    b"inputOutput",
    b"inputOnly",
    b"outputOnly",
];

impl<'t> Parser<'t> {
    pub(crate) fn new(text: &'t [u8], lexed: &'t Lexed, open: Vec<T>) -> Parser<'t> {
        Parser {
            text,
            toks: &lexed.tokens,
            arrays: &lexed.arrays,
            pos: 0,
            offset: 0,
            array: 0,
            stack: vec![(N::Root, Vec::new())],
            open,
        }
    }

    /// Parses the whole token list as `entry` and returns the children built at top level
    /// and whether every token was consumed.
    pub(crate) fn run(mut self, entry: Entry) -> (Vec<GreenChild>, bool) {
        match entry {
            Entry::Root => self.root_items(),
            Entry::Statements => self.statements(),
            Entry::Body => self.body(),
            Entry::ProtoBody => self.proto_body(),
            Entry::MfValue => self.mf_value(),
            Entry::Interface { values } => self.interface(values),
        }
        self.flush_trivia();
        let done = self.pos == self.toks.len();
        let (_, children) = self.stack.pop().expect("root frame");
        (children, done)
    }

    // ---- token access -------------------------------------------------------------------

    fn nth_index(&self, n: usize) -> Option<usize> {
        let mut seen = 0;
        let mut i = self.pos;
        while i < self.toks.len() {
            if !self.toks[i].kind.is_trivia() {
                if seen == n {
                    return Some(i);
                }
                seen += 1;
            }
            i += 1;
        }
        None
    }

    /// Kind of the n-th significant token ahead; `None` at the end.
    fn nth(&self, n: usize) -> Option<T> {
        self.nth_index(n).map(|i| self.toks[i].kind)
    }

    fn peek(&self) -> Option<T> {
        self.nth(0)
    }

    fn nth_text(&self, n: usize) -> &'t [u8] {
        match self.nth_index(n) {
            Some(i) => {
                let start = self.offset
                    + self.toks[self.pos..i]
                        .iter()
                        .map(|t| t.len as usize)
                        .sum::<usize>();
                &self.text[start..start + self.toks[i].len as usize]
            }
            None => b"",
        }
    }

    fn flush_trivia(&mut self) {
        while self.pos < self.toks.len() && self.toks[self.pos].kind.is_trivia() {
            self.take();
        }
    }

    /// Moves `toks[pos]` into the current node.
    fn take(&mut self) {
        let t = self.toks[self.pos];
        let info = if t.kind == T::NumArray {
            self.array += 1;
            self.arrays[self.array - 1]
        } else {
            ArrayInfo::default()
        };
        let green = GreenToken {
            kind: t.kind,
            len: t.len,
            info,
        };
        self.stack
            .last_mut()
            .expect("open frame")
            .1
            .push(GreenChild::Token(green));
        self.pos += 1;
        self.offset += t.len as usize;
    }

    /// Scan facts of the number array that is the n-th significant token ahead.
    fn nth_array(&self, n: usize) -> ArrayInfo {
        let i = self.nth_index(n).expect("a token ahead");
        let before = self.toks[self.pos..i]
            .iter()
            .filter(|t| t.kind == T::NumArray)
            .count();
        self.arrays[self.array + before]
    }

    /// Moves the next significant token (and the trivia before it) into the current node.
    fn bump(&mut self) {
        self.flush_trivia();
        if self.pos < self.toks.len() {
            self.take();
        }
    }

    fn at(&self, kind: T) -> bool {
        self.peek() == Some(kind)
    }

    fn eat(&mut self, kind: T) -> bool {
        if self.at(kind) {
            self.bump();
            true
        } else {
            false
        }
    }

    // ---- tree building ------------------------------------------------------------------

    fn start(&mut self, kind: N) {
        self.flush_trivia();
        self.stack.push((kind, Vec::new()));
    }

    fn finish(&mut self) {
        self.finish_with(None);
    }

    fn finish_with(&mut self, message: Option<String>) {
        let (kind, children) = self.stack.pop().expect("node to finish");
        let node = GreenNode::new(kind, children, message.map(String::into_boxed_str));
        self.stack
            .last_mut()
            .expect("parent frame")
            .1
            .push(GreenChild::Node(Arc::new(node)));
    }

    /// A zero-width error right after the last token taken (something is missing there).
    fn missing(&mut self, message: impl Into<String>) {
        self.stack.push((N::Error, Vec::new()));
        self.finish_with(Some(message.into()));
    }

    /// Wraps the next token in an error node.
    fn error_token(&mut self, message: impl Into<String>) {
        self.start(N::Error);
        self.bump();
        self.finish_with(Some(message.into()));
    }

    /// Wraps tokens up to the next point where `stop` holds (outside nested brackets) in one
    /// error node. Always takes at least one token.
    fn error_until(&mut self, message: impl Into<String>, stop: fn(T) -> bool) {
        self.start(N::Error);
        let mut first = true;
        while let Some(kind) = self.peek() {
            if !first && stop(kind) {
                break;
            }
            // Closers are left to the loop that owns them.
            if !first && matches!(kind, T::RBrace | T::RBracket) {
                break;
            }
            first = false;
            match kind {
                T::LBrace | T::LBracket => self.skip_balanced(),
                _ => self.bump(),
            }
        }
        self.finish_with(Some(message.into()));
    }

    /// Takes a `{...}` or `[...]` group whole, stopping at a closer that belongs outside it.
    fn skip_balanced(&mut self) {
        let mut depth: Vec<T> = Vec::new();
        while let Some(kind) = self.peek() {
            match kind {
                T::LBrace | T::LBracket => depth.push(kind),
                T::RBrace | T::RBracket => {
                    let opener = if kind == T::RBrace {
                        T::LBrace
                    } else {
                        T::LBracket
                    };
                    match depth.last() {
                        Some(&top) if top == opener => {
                            depth.pop();
                        }
                        _ => return,
                    }
                }
                _ => {}
            }
            self.bump();
            if depth.is_empty() {
                return;
            }
        }
    }

    /// At the nesting limit, takes the group that starts here as one error and returns true.
    fn too_deep(&mut self) -> bool {
        if self.open.len() < MAX_DEPTH {
            return false;
        }
        self.start(N::Error);
        self.skip_balanced();
        self.finish_with(Some(format!(
            "brackets nest deeper than {MAX_DEPTH} levels"
        )));
        true
    }

    /// Whether a closer of this kind belongs to a construct that is open around us.
    fn closes_outer(&self, closer: T) -> bool {
        let opener = if closer == T::RBrace {
            T::LBrace
        } else {
            T::LBracket
        };
        self.open.contains(&opener)
    }

    fn describe_next(&self) -> String {
        match self.peek() {
            None => "the end of the file".to_string(),
            Some(T::Ident) | Some(T::Number) | Some(T::BadNumber) => {
                format!("'{}'", String::from_utf8_lossy(self.nth_text(0)))
            }
            Some(kind) => kind.describe().to_string(),
        }
    }

    // ---- statements ---------------------------------------------------------------------

    fn root_items(&mut self) {
        if self.pos < self.toks.len() && self.toks[self.pos].kind == T::Bom {
            self.bump_trivia_one();
        }
        if self.pos < self.toks.len() && self.toks[self.pos].kind == T::Comment {
            self.stack.push((N::Header, Vec::new()));
            self.bump_trivia_one();
            self.finish();
        }
        self.statements();
    }

    /// The top-level loop after the header.
    fn statements(&mut self) {
        loop {
            match self.peek() {
                None => break,
                Some(T::RBrace) | Some(T::RBracket) => {
                    let what = self.describe_next();
                    self.error_token(format!("unmatched {what}"));
                }
                Some(_) => self.statement(),
            }
        }
    }

    fn bump_trivia_one(&mut self) {
        self.take();
    }

    fn is_statement_start(kind: T) -> bool {
        matches!(
            kind,
            T::Ident | T::KwDef | T::KwUse | T::KwProto | T::KwExternProto | T::KwRoute
        )
    }

    /// One statement: a node, USE, PROTO, EXTERNPROTO, ROUTE or X3D statement.
    fn statement(&mut self) {
        match self.peek() {
            Some(T::KwDef) => self.node(),
            Some(T::Ident) => {
                let word = self.nth_text(0);
                if self.nth(1) != Some(T::LBrace) && X3D_STATEMENTS.contains(&word) {
                    self.x3d_statement();
                } else {
                    self.node();
                }
            }
            Some(T::KwUse) => self.use_node(),
            Some(T::KwProto) => self.proto(),
            Some(T::KwExternProto) => self.extern_proto(),
            Some(T::KwRoute) => self.route(),
            _ => {
                let what = self.describe_next();
                self.error_until(
                    format!("expected a node or statement, found {what}"),
                    Self::is_statement_start,
                );
            }
        }
    }

    fn node(&mut self) {
        self.start(N::Node);
        if self.eat(T::KwDef) && !self.eat(T::Ident) {
            let what = self.describe_next();
            self.missing(format!("expected a name after DEF, found {what}"));
        }
        if !self.eat(T::Ident) {
            let what = self.describe_next();
            self.missing(format!("expected a node type, found {what}"));
            self.finish();
            return;
        }
        if self.at(T::LBrace) {
            self.body();
        } else {
            let what = self.describe_next();
            self.missing(format!("expected '{{' after the node type, found {what}"));
        }
        self.finish();
    }

    fn use_node(&mut self) {
        self.start(N::Use);
        self.bump();
        if !self.eat(T::Ident) {
            let what = self.describe_next();
            self.missing(format!("expected a name after USE, found {what}"));
        }
        self.finish();
    }

    fn body(&mut self) {
        if self.too_deep() {
            return;
        }
        self.start(N::Body);
        self.bump(); // {
        self.open.push(T::LBrace);
        loop {
            match self.peek() {
                None => {
                    self.missing("expected '}' to close the node body, found the end of the file");
                    break;
                }
                Some(T::RBrace) => {
                    self.bump();
                    break;
                }
                Some(T::RBracket) if self.closes_outer(T::RBracket) => {
                    self.missing("expected '}' to close the node body before ']'");
                    break;
                }
                Some(T::Ident) if self.at_x3d_decl() => self.interface_decl(true),
                Some(T::Ident) => self.field(),
                Some(k) if k.is_access_keyword() => self.interface_decl(true),
                Some(T::KwProto) => self.proto(),
                Some(T::KwExternProto) => self.extern_proto(),
                Some(T::KwRoute) => self.route(),
                Some(_) => {
                    let what = self.describe_next();
                    self.error_until(
                        format!("expected a field name, found {what}"),
                        Self::is_body_sync,
                    );
                }
            }
        }
        self.open.pop();
        self.finish();
    }

    fn is_body_sync(kind: T) -> bool {
        matches!(kind, T::Ident | T::KwProto | T::KwExternProto | T::KwRoute)
            || kind.is_access_keyword()
    }

    /// An X3D access word (`inputOnly SFTime name`) starting an interface declaration.
    fn at_x3d_decl(&self) -> bool {
        X3D_ACCESS.contains(&self.nth_text(0))
            && self.nth(1) == Some(T::Ident)
            && self.nth(2) == Some(T::Ident)
    }

    fn field(&mut self) {
        self.start(N::Field);
        self.bump(); // name
        if self.at(T::KwIs) {
            self.is_ref();
        } else {
            self.field_value();
        }
        self.finish();
    }

    fn is_ref(&mut self) {
        self.start(N::Is);
        self.bump();
        if !self.eat(T::Ident) {
            let what = self.describe_next();
            self.missing(format!("expected an interface name after IS, found {what}"));
        }
        self.finish();
    }

    /// A field value: brackets, a node, USE, NULL, or an unbracketed scalar run.
    fn field_value(&mut self) {
        match self.peek() {
            Some(T::NumArray) => self.bump(),
            Some(T::LBracket) => self.mf_value(),
            Some(T::KwDef) | Some(T::KwUse) => self.mf_element(),
            Some(T::Ident) if self.nth(1) == Some(T::LBrace) => self.node(),
            Some(T::Number) | Some(T::BadNumber) => {
                self.start(N::SfValue);
                while matches!(self.peek(), Some(T::Number) | Some(T::BadNumber)) {
                    if self.at(T::BadNumber) {
                        self.error_token("malformed number");
                    } else {
                        self.bump();
                    }
                }
                // `size 8 8 asd }`: a word that has no value after it is a bad number of
                // this value, not the name of the next field.
                if self.at(T::Ident) && !self.starts_value(1) && !self.at_x3d_decl() {
                    let what = self.describe_next();
                    self.error_token(format!("expected a number, found {what}"));
                }
                self.finish();
            }
            Some(T::String) | Some(T::KwTrue) | Some(T::KwFalse) | Some(T::KwNull) => {
                self.start(N::SfValue);
                self.bump();
                self.finish();
            }
            Some(T::UnterminatedString) => {
                self.start(N::SfValue);
                self.error_token("string has no closing '\"'");
                self.finish();
            }
            Some(T::KwIs) => self.is_ref(),
            _ => {
                let what = self.describe_next();
                self.missing(format!("expected a value, found {what}"));
            }
        }
    }

    /// Whether the n-th significant token ahead can start a field value.
    fn starts_value(&self, n: usize) -> bool {
        matches!(
            self.nth(n),
            Some(
                T::Number
                    | T::BadNumber
                    | T::String
                    | T::UnterminatedString
                    | T::NumArray
                    | T::LBracket
                    | T::KwTrue
                    | T::KwFalse
                    | T::KwNull
                    | T::KwDef
                    | T::KwUse
                    | T::KwIs
            )
        ) || (self.nth(n) == Some(T::Ident) && self.nth(n + 1) == Some(T::LBrace))
    }

    fn mf_value(&mut self) {
        if self.too_deep() {
            return;
        }
        self.start(N::MfValue);
        self.bump(); // [
        self.open.push(T::LBracket);
        loop {
            match self.peek() {
                None => {
                    self.missing("expected ']' to close the value list, found the end of the file");
                    break;
                }
                Some(T::RBracket) => {
                    self.bump();
                    break;
                }
                Some(T::RBrace) if self.closes_outer(T::RBrace) => {
                    self.missing("expected ']' to close the value list before '}'");
                    break;
                }
                Some(T::Number) | Some(T::String) | Some(T::KwTrue) | Some(T::KwFalse)
                | Some(T::KwNull) => self.bump(),
                Some(T::BadNumber) => self.error_token("malformed number"),
                Some(T::UnterminatedString) => self.error_token("string has no closing '\"'"),
                Some(T::KwDef) | Some(T::KwUse) => self.mf_element(),
                Some(T::Ident) if self.nth(1) == Some(T::LBrace) => self.node(),
                Some(_) => {
                    let what = self.describe_next();
                    self.error_until(
                        format!("expected a value in the list, found {what}"),
                        Self::is_mf_sync,
                    );
                }
            }
        }
        self.open.pop();
        self.finish();
    }

    fn is_mf_sync(kind: T) -> bool {
        matches!(
            kind,
            T::Number | T::String | T::KwTrue | T::KwFalse | T::KwDef | T::KwUse | T::KwNull
        )
    }

    fn mf_element(&mut self) {
        if self.at(T::KwUse) {
            self.use_node();
        } else {
            self.node();
        }
    }

    fn proto(&mut self) {
        self.start(N::Proto);
        self.bump(); // PROTO
        if !self.eat(T::Ident) {
            let what = self.describe_next();
            self.missing(format!("expected the PROTO's name, found {what}"));
        }
        self.interface_or_empty(true);
        if self.at(T::LBrace) {
            self.proto_body();
        } else {
            let what = self.describe_next();
            self.missing(format!(
                "expected '{{' to start the PROTO body, found {what}"
            ));
        }
        self.finish();
    }

    fn interface_or_empty(&mut self, values: bool) {
        match self.peek() {
            Some(T::LBracket) => self.interface(values),
            Some(T::NumArray) if self.nth_array(0).count == 0 => self.bump(),
            Some(T::NumArray) => self.error_token("expected interface declarations, found numbers"),
            _ => {
                let what = self.describe_next();
                self.missing(format!("expected '[' to start the interface, found {what}"));
            }
        }
    }

    fn proto_body(&mut self) {
        if self.too_deep() {
            return;
        }
        self.start(N::ProtoBody);
        self.bump(); // {
        self.open.push(T::LBrace);
        loop {
            match self.peek() {
                None => {
                    self.missing("expected '}' to close the PROTO body, found the end of the file");
                    break;
                }
                Some(T::RBrace) => {
                    self.bump();
                    break;
                }
                Some(T::RBracket) if self.closes_outer(T::RBracket) => {
                    self.missing("expected '}' to close the PROTO body before ']'");
                    break;
                }
                Some(T::RBracket) => self.error_token("unmatched ']'"),
                Some(_) => self.statement(),
            }
        }
        self.open.pop();
        self.finish();
    }

    fn interface(&mut self, values: bool) {
        if self.too_deep() {
            return;
        }
        self.start(N::Interface);
        self.bump(); // [
        self.open.push(T::LBracket);
        loop {
            match self.peek() {
                None => {
                    self.missing("expected ']' to close the interface, found the end of the file");
                    break;
                }
                Some(T::RBracket) => {
                    self.bump();
                    break;
                }
                Some(T::RBrace) if self.closes_outer(T::RBrace) => {
                    self.missing("expected ']' to close the interface before '}'");
                    break;
                }
                Some(k) if k.is_access_keyword() => self.interface_decl(values),
                Some(T::Ident) if self.at_x3d_decl() => self.interface_decl(values),
                Some(_) => {
                    let what = self.describe_next();
                    self.error_until(
                        format!("expected eventIn, eventOut, field or exposedField, found {what}"),
                        |k| k.is_access_keyword(),
                    );
                }
            }
        }
        self.open.pop();
        self.finish();
    }

    /// `access Type name [value | IS name]`; `values` is false in EXTERNPROTO interfaces.
    fn interface_decl(&mut self, values: bool) {
        self.start(N::InterfaceDecl);
        let access = self.nth_text(0);
        let takes_value = matches!(
            access,
            b"field" | b"exposedField" | b"initializeOnly" | b"inputOutput"
        );
        self.bump();
        for what in ["a field type", "a name"] {
            if !self.eat(T::Ident) {
                let found = self.describe_next();
                self.missing(format!("expected {what}, found {found}"));
                self.finish();
                return;
            }
        }
        if self.at(T::KwIs) {
            self.is_ref();
        } else if values && takes_value {
            self.field_value();
        }
        self.finish();
    }

    fn extern_proto(&mut self) {
        self.start(N::ExternProto);
        self.bump();
        if !self.eat(T::Ident) {
            let what = self.describe_next();
            self.missing(format!("expected the EXTERNPROTO's name, found {what}"));
        }
        self.interface_or_empty(false);
        match self.peek() {
            Some(T::String) | Some(T::LBracket) | Some(T::NumArray) => self.field_value(),
            _ => {
                let what = self.describe_next();
                self.missing(format!("expected the EXTERNPROTO's URL list, found {what}"));
            }
        }
        self.finish();
    }

    fn route(&mut self) {
        self.start(N::Route);
        self.bump();
        let steps: [(T, &str); 7] = [
            (T::Ident, "a node name"),
            (T::Dot, "'.'"),
            (T::Ident, "an event name"),
            (T::KwTo, "TO"),
            (T::Ident, "a node name"),
            (T::Dot, "'.'"),
            (T::Ident, "an event name"),
        ];
        for (kind, what) in steps {
            if !self.eat(kind) {
                let found = self.describe_next();
                self.missing(format!("expected {what} in ROUTE, found {found}"));
                break;
            }
        }
        self.finish();
    }

    fn x3d_statement(&mut self) {
        self.start(N::X3dStatement);
        let word = self.nth_text(0);
        self.bump();
        let steps: &[(T, &str)] = match word {
            b"PROFILE" | b"COMPONENT" => &[(T::Ident, "a name")],
            b"META" => &[(T::String, "a string"), (T::String, "a string")],
            b"UNIT" => &[
                (T::Ident, "a category"),
                (T::Ident, "a name"),
                (T::Number, "a number"),
            ],
            b"IMPORT" => &[
                (T::Ident, "an Inline name"),
                (T::Dot, "'.'"),
                (T::Ident, "an exported name"),
            ],
            _ => &[(T::Ident, "a node name")],
        };
        for &(kind, what) in steps {
            if !self.eat(kind) {
                let found = self.describe_next();
                self.missing(format!("expected {what}, found {found}"));
                self.finish();
                return;
            }
        }
        if matches!(word, b"IMPORT" | b"EXPORT") && self.nth_text(0) == b"AS" {
            self.bump();
            if !self.eat(T::Ident) {
                let found = self.describe_next();
                self.missing(format!("expected a name after AS, found {found}"));
            }
        }
        self.finish();
    }
}
