//! The lossless syntax tree.
//!
//! Green nodes hold kinds and lengths only (no offsets, no text), so a subtree can be reused
//! unchanged when text before it shifts; the [`Tree`] holds the bytes. Red views
//! ([`SyntaxNode`], [`SyntaxToken`]) add absolute offsets while walking down.

use std::sync::Arc;

use crate::text_buffer::TextBuffer;
use crate::token::{ArrayInfo, TokenKind};

/// What a tree node is.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum NodeKind {
    Root,
    /// The first line of the file when it is a comment (`#VRML V2.0 utf8`).
    Header,
    /// `[DEF name] Type { ... }`
    Node,
    /// `{ ... }` of a node: fields, interface declarations (Script), ROUTEs, PROTOs.
    Body,
    /// `USE name`
    Use,
    /// `name value` or `name IS name` inside a body.
    Field,
    /// `IS name`
    Is,
    /// An unbracketed value: a run of numbers, one string, or one of TRUE/FALSE/NULL.
    SfValue,
    /// `[ ... ]` holding nodes, strings or booleans (number-only brackets are one token).
    MfValue,
    /// `PROTO name [ interface ] { body }`
    Proto,
    /// `[ ... ]` of PROTO or EXTERNPROTO interface declarations.
    Interface,
    /// `{ ... }` of a PROTO: statements.
    ProtoBody,
    /// `EXTERNPROTO name [ interface ] urls`
    ExternProto,
    /// `eventIn|eventOut|field|exposedField Type name [value | IS name]`
    InterfaceDecl,
    /// `ROUTE a.b TO c.d`
    Route,
    /// X3D classic statements: PROFILE, COMPONENT, META, UNIT, IMPORT, EXPORT.
    X3dStatement,
    /// Text the parser could not make sense of, or a zero-width marker of something missing.
    Error,
}

#[derive(Clone, PartialEq, Eq, Debug)]
pub struct GreenToken {
    pub kind: TokenKind,
    pub len: u32,
    pub info: ArrayInfo,
}

#[derive(Clone, PartialEq, Eq, Debug)]
pub enum GreenChild {
    Node(Arc<GreenNode>),
    Token(GreenToken),
}

impl GreenChild {
    pub fn len(&self) -> u32 {
        match self {
            GreenChild::Node(n) => n.len,
            GreenChild::Token(t) => t.len,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[derive(Clone, PartialEq, Eq, Debug)]
pub struct GreenNode {
    pub kind: NodeKind,
    pub len: u32,
    pub children: Box<[GreenChild]>,
    /// The message of an [`NodeKind::Error`] node. It never holds positions, so a reused
    /// subtree stays correct after text before it moves.
    pub message: Option<Box<str>>,
    /// Whether an [`NodeKind::Error`] node is in this subtree (this one included): finding
    /// the errors of a big statement then skips the subtrees without any.
    has_errors: bool,
}

impl GreenNode {
    pub fn new(kind: NodeKind, children: Vec<GreenChild>, message: Option<Box<str>>) -> GreenNode {
        let len = children.iter().map(GreenChild::len).sum();
        let has_errors = kind == NodeKind::Error
            || children
                .iter()
                .any(|c| matches!(c, GreenChild::Node(n) if n.has_errors));
        GreenNode {
            kind,
            len,
            children: children.into_boxed_slice(),
            message,
            has_errors,
        }
    }

    /// Whether an error node is in this subtree, this one included.
    pub fn has_errors(&self) -> bool {
        self.has_errors
    }
}

/// A parsed file: its bytes and the tree over them.
#[derive(Clone, Debug)]
pub struct Tree {
    /// A buffer rather than a slice: a language server gets the allocation back once no
    /// version uses it (see [`Tree::into_text_buffer`]), and patches it into a later version's
    /// text.
    text: Arc<TextBuffer>,
    root: Arc<GreenNode>,
    /// Some string has no closing quote. Such a string looks ahead for any later `"`, so an
    /// edit that adds or removes one can change tokens before it (the reparser must know).
    unterminated_string: bool,
}

impl Tree {
    pub(crate) fn from_parts(
        text: Arc<TextBuffer>,
        root: Arc<GreenNode>,
        unterminated_string: bool,
    ) -> Tree {
        debug_assert_eq!(root.len as usize, text.len());
        Tree {
            text,
            root,
            unterminated_string,
        }
    }

    pub(crate) fn has_unterminated_string(&self) -> bool {
        self.unterminated_string
    }

    pub fn text(&self) -> &[u8] {
        self.text.text()
    }

    /// The text's buffer, when no clone of this tree shares it: reusing it for the next
    /// version of a big document saves a fresh allocation's page faults on every edit, and
    /// patching it (`TextBuffer::replace`) saves copying the text.
    pub fn into_text_buffer(self) -> Option<TextBuffer> {
        Arc::try_unwrap(self.text).ok()
    }

    pub fn green(&self) -> &Arc<GreenNode> {
        &self.root
    }

    pub fn root(&self) -> SyntaxNode<'_> {
        SyntaxNode {
            green: &self.root,
            offset: 0,
            text: self.text.text(),
        }
    }

    /// Prints the tree: the text of every token, in order.
    pub fn print(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.text.len());
        self.root().write_tokens(&mut out);
        out
    }

    /// Whether the tokens tile the text: each starts where the one before it ends and the last
    /// ends at the end. The parser's guarantee, checked by the round-trip tests and the fuzzer;
    /// the error names the first byte where it breaks.
    pub fn check_tiling(&self) -> Result<(), String> {
        fn walk(node: SyntaxNode<'_>, at: &mut u32) -> Result<(), String> {
            for child in node.children() {
                if child.start() != *at {
                    return Err(format!("gap or overlap at byte {at}"));
                }
                match child {
                    SyntaxElement::Node(n) => walk(n, at)?,
                    SyntaxElement::Token(t) => *at = t.end(),
                }
            }
            Ok(())
        }
        let mut at = 0;
        walk(self.root(), &mut at)?;
        if at as usize != self.text.len() {
            return Err(format!(
                "tokens end at byte {at}, the text at {}",
                self.text.len()
            ));
        }
        Ok(())
    }

    /// Every error node with its byte range and message, in text order.
    pub fn errors(&self) -> Vec<SyntaxError> {
        self.root().errors()
    }
}

#[derive(Clone, PartialEq, Eq, Debug)]
pub struct SyntaxError {
    pub start: u32,
    pub end: u32,
    pub message: String,
}

fn collect_errors(node: SyntaxNode<'_>, out: &mut Vec<SyntaxError>) {
    if !node.green.has_errors {
        return;
    }
    if node.kind() == NodeKind::Error {
        out.push(SyntaxError {
            start: node.start(),
            end: node.end(),
            message: node
                .green
                .message
                .as_deref()
                .unwrap_or("syntax error")
                .to_string(),
        });
    }
    for child in node.child_nodes() {
        collect_errors(child, out);
    }
}

impl SyntaxNode<'_> {
    /// Every error node in this subtree, this one included, in text order.
    pub fn errors(&self) -> Vec<SyntaxError> {
        let mut out = Vec::new();
        collect_errors(*self, &mut out);
        out
    }
}

/// A node of the tree at its place in the text.
#[derive(Clone, Copy, Debug)]
pub struct SyntaxNode<'a> {
    green: &'a Arc<GreenNode>,
    offset: u32,
    text: &'a [u8],
}

/// A token of the tree at its place in the text.
#[derive(Clone, Copy, Debug)]
pub struct SyntaxToken<'a> {
    green: &'a GreenToken,
    offset: u32,
    text: &'a [u8],
}

#[derive(Clone, Copy, Debug)]
pub enum SyntaxElement<'a> {
    Node(SyntaxNode<'a>),
    Token(SyntaxToken<'a>),
}

impl<'a> SyntaxElement<'a> {
    pub fn start(&self) -> u32 {
        match self {
            SyntaxElement::Node(n) => n.start(),
            SyntaxElement::Token(t) => t.start(),
        }
    }
    pub fn end(&self) -> u32 {
        match self {
            SyntaxElement::Node(n) => n.end(),
            SyntaxElement::Token(t) => t.end(),
        }
    }
    pub fn as_node(&self) -> Option<SyntaxNode<'a>> {
        match self {
            SyntaxElement::Node(n) => Some(*n),
            SyntaxElement::Token(_) => None,
        }
    }
    pub fn as_token(&self) -> Option<SyntaxToken<'a>> {
        match self {
            SyntaxElement::Token(t) => Some(*t),
            SyntaxElement::Node(_) => None,
        }
    }
}

impl<'a> SyntaxNode<'a> {
    pub fn kind(&self) -> NodeKind {
        self.green.kind
    }
    pub fn green(&self) -> &'a Arc<GreenNode> {
        self.green
    }
    pub fn start(&self) -> u32 {
        self.offset
    }
    pub fn end(&self) -> u32 {
        self.offset + self.green.len
    }
    pub fn text(&self) -> &'a [u8] {
        &self.text[self.start() as usize..self.end() as usize]
    }
    /// The message of an error node.
    pub fn message(&self) -> Option<&'a str> {
        self.green.message.as_deref()
    }

    pub fn children(&self) -> impl Iterator<Item = SyntaxElement<'a>> + 'a {
        let mut offset = self.offset;
        let text = self.text;
        self.green.children.iter().map(move |c| {
            let at = offset;
            offset += c.len();
            match c {
                GreenChild::Node(n) => SyntaxElement::Node(SyntaxNode {
                    green: n,
                    offset: at,
                    text,
                }),
                GreenChild::Token(t) => SyntaxElement::Token(SyntaxToken {
                    green: t,
                    offset: at,
                    text,
                }),
            }
        })
    }

    pub fn child_nodes(&self) -> impl Iterator<Item = SyntaxNode<'a>> + 'a {
        self.children().filter_map(|c| c.as_node())
    }

    /// Child tokens that are not whitespace or comments.
    pub fn significant_tokens(&self) -> impl Iterator<Item = SyntaxToken<'a>> + 'a {
        self.children()
            .filter_map(|c| c.as_token())
            .filter(|t| !t.kind().is_trivia())
    }

    pub fn first_child_of(&self, kind: NodeKind) -> Option<SyntaxNode<'a>> {
        self.child_nodes().find(|n| n.kind() == kind)
    }

    pub fn first_token_of(&self, kind: TokenKind) -> Option<SyntaxToken<'a>> {
        self.significant_tokens().find(|t| t.kind() == kind)
    }

    /// Writes the text of every token below this node, in order.
    pub fn write_tokens(&self, out: &mut Vec<u8>) {
        for child in self.children() {
            match child {
                SyntaxElement::Node(n) => n.write_tokens(out),
                SyntaxElement::Token(t) => out.extend_from_slice(t.text()),
            }
        }
    }

    /// The innermost element covering byte `offset` (ties go to the element that starts there).
    pub fn token_at(&self, offset: u32) -> Option<SyntaxToken<'a>> {
        for child in self.children() {
            if child.start() <= offset && offset < child.end() {
                return match child {
                    SyntaxElement::Node(n) => n.token_at(offset),
                    SyntaxElement::Token(t) => Some(t),
                };
            }
        }
        None
    }

    /// The chain of nodes from this one down to the innermost node containing `offset`.
    pub fn ancestors_at(&self, offset: u32) -> Vec<SyntaxNode<'a>> {
        let mut path = vec![*self];
        let mut node = *self;
        'down: loop {
            for child in node.child_nodes() {
                if child.start() <= offset && offset < child.end() {
                    path.push(child);
                    node = child;
                    continue 'down;
                }
            }
            return path;
        }
    }
}

impl<'a> SyntaxToken<'a> {
    pub fn kind(&self) -> TokenKind {
        self.green.kind
    }
    pub fn start(&self) -> u32 {
        self.offset
    }
    pub fn end(&self) -> u32 {
        self.offset + self.green.len
    }
    pub fn text(&self) -> &'a [u8] {
        &self.text[self.start() as usize..self.end() as usize]
    }
    /// The text as a string, with bytes that are not UTF-8 replaced.
    pub fn text_lossy(&self) -> std::borrow::Cow<'a, str> {
        String::from_utf8_lossy(self.text())
    }
    /// Count and kind of numbers of a [`TokenKind::NumArray`] token.
    pub fn array_info(&self) -> ArrayInfo {
        self.green.info
    }
}
