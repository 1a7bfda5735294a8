//! Semantic tokens: what each name of the scene is, for colouring that a grammar cannot do.
//! A grammar sees a capitalised word and calls it a type; the tree knows whether it is a
//! node type, a field, a PROTO's interface field, a DEF or USE name.
//!
//! Only names and the structural keywords get a token: numbers, strings and comments are left
//! to the grammar, so a scene of big number arrays costs its names, not its numbers. A range
//! request walks only the nodes that overlap the range.
//!
//! The kinds ([`TOKEN_TYPES`]) and modifiers ([`TOKEN_MODIFIERS`]) are the protocol's standard
//! ones, and `coded`: the type name of a coded node (and the PROTO that declares it).

use wrl_scene::names::TypeRef;
use wrl_scene::node_summary::Kind;
use wrl_scene::syntax_view::DeclView;
use wrl_syntax::{NodeKind, SyntaxNode, SyntaxToken, TokenKind};

use crate::document::Document;
use crate::lines::{Encoding, LinePos};

/// What a name is, by its index in [`TOKEN_TYPES`].
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
#[repr(u32)]
pub enum TokenType {
    /// A built-in node type, or a field type in a declaration.
    Type,
    /// A PROTO or EXTERNPROTO: where it is declared, and the type name of its instances.
    Class,
    /// A built-in node's field, a Script's own field, an event in a ROUTE.
    Property,
    /// A PROTO's interface field: its declaration, an IS that names it, and the field of an
    /// instance that sets it.
    Parameter,
    /// A DEF name, a USE of it, a ROUTE's node.
    Variable,
    Keyword,
}

/// The legend's token types, in [`TokenType`] order.
pub const TOKEN_TYPES: [&str; 6] = [
    "type",
    "class",
    "property",
    "parameter",
    "variable",
    "keyword",
];

/// The legend's modifiers; bit `i` of a token's modifiers is `TOKEN_MODIFIERS[i]`.
pub const TOKEN_MODIFIERS: [&str; 4] = ["declaration", "definition", "defaultLibrary", "coded"];

pub const DECLARATION: u32 = 1 << 0;
pub const DEFINITION: u32 = 1 << 1;
/// A built-in node type or field, or a field type.
pub const DEFAULT_LIBRARY: u32 = 1 << 2;
/// The node type name of a coded node (CodedIndexedFaceSet, ...) and its PROTO declaration.
pub const CODED: u32 = 1 << 3;

/// One token, at a byte range of the text.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Token {
    pub start: u32,
    pub end: u32,
    pub ty: TokenType,
    pub modifiers: u32,
}

/// The tokens of the names in `range` (bytes; `None`: the whole document), in text order.
pub fn tokens(doc: &Document, range: Option<(u32, u32)>) -> Vec<Token> {
    let root = doc.tree().root();
    let range = range.unwrap_or((0, root.end()));
    let mut walk = Walk {
        doc,
        range,
        out: Vec::new(),
    };
    walk.children(root, Owner::None);
    walk.out
}

/// The protocol's encoding of `tokens`: five numbers each (line delta, start delta, length,
/// type, modifiers), with columns in `enc`.
pub fn encode(doc: &Document, tokens: &[Token], enc: Encoding) -> Vec<[u32; 5]> {
    let text = doc.text();
    let mut out = Vec::with_capacity(tokens.len());
    let mut prev: Option<(u32, LinePos)> = None;
    for t in tokens {
        let pos = match prev {
            Some((at, p)) if same_line(&text[at as usize..t.start as usize]) => LinePos {
                line: p.line,
                col: p.col + units(&text[at as usize..t.start as usize], enc),
            },
            _ => doc.lines().position(t.start as usize, enc),
        };
        let len = units(&text[t.start as usize..t.end as usize], enc);
        let (line_delta, col_delta) = match prev {
            Some((_, p)) if p.line == pos.line => (0, pos.col - p.col),
            Some((_, p)) => (pos.line - p.line, pos.col),
            None => (pos.line, pos.col),
        };
        out.push([line_delta, col_delta, len, t.ty as u32, t.modifiers]);
        prev = Some((t.start, pos));
    }
    out
}

/// Short runs without a line end are counted over; longer gaps ask the line map.
fn same_line(gap: &[u8]) -> bool {
    gap.len() <= 256 && !gap.iter().any(|&b| b == b'\n' || b == b'\r')
}

fn units(bytes: &[u8], enc: Encoding) -> u32 {
    match enc {
        Encoding::Utf8 => bytes.len() as u32,
        Encoding::Utf16 if bytes.is_ascii() => bytes.len() as u32,
        Encoding::Utf16 => String::from_utf8_lossy(bytes).encode_utf16().count() as u32,
    }
}

/// Whose body a field is in: what its name is coloured as.
#[derive(Clone, Copy)]
enum Owner {
    /// Not in a node's body (a PROTO body's statements, the file).
    None,
    /// A built-in node, or one whose type is unknown.
    Builtin,
    /// A PROTO instance: its fields are the PROTO's interface fields.
    Proto,
}

struct Walk<'d> {
    doc: &'d Document,
    range: (u32, u32),
    out: Vec<Token>,
}

impl Walk<'_> {
    fn overlaps(&self, start: u32, end: u32) -> bool {
        start < self.range.1 && self.range.0 < end
    }

    fn push(&mut self, t: &SyntaxToken<'_>, ty: TokenType, modifiers: u32) {
        if self.overlaps(t.start(), t.end()) {
            self.out.push(Token {
                start: t.start(),
                end: t.end(),
                ty,
                modifiers,
            });
        }
    }

    /// The child nodes of `n` that overlap the range, in order.
    fn children(&mut self, n: SyntaxNode<'_>, owner: Owner) {
        for c in n.child_nodes() {
            if c.start() >= self.range.1 {
                break;
            }
            if c.end() > self.range.0 || c.start() == c.end() {
                self.node(c, owner);
            }
        }
    }

    fn keywords(&mut self, n: SyntaxNode<'_>) {
        for t in n.significant_tokens() {
            if is_structural_keyword(t.kind()) {
                self.push(&t, TokenType::Keyword, 0);
            }
        }
    }

    fn node(&mut self, n: SyntaxNode<'_>, owner: Owner) {
        match n.kind() {
            NodeKind::Node => self.scene_node(n),
            NodeKind::Field => {
                let mut first = true;
                for t in n.significant_tokens() {
                    if t.kind() == TokenKind::Ident && first {
                        first = false;
                        let (ty, modifiers) = match owner {
                            Owner::Proto => (TokenType::Parameter, 0),
                            Owner::Builtin => (TokenType::Property, DEFAULT_LIBRARY),
                            Owner::None => (TokenType::Property, 0),
                        };
                        self.push(&t, ty, modifiers);
                    }
                }
                self.children(n, owner);
            }
            NodeKind::Use => {
                self.keywords(n);
                if let Some(name) = n.first_token_of(TokenKind::Ident) {
                    self.push(&name, TokenType::Variable, 0);
                }
            }
            NodeKind::Is => {
                self.keywords(n);
                if let Some(name) = n.first_token_of(TokenKind::Ident) {
                    self.push(&name, TokenType::Parameter, 0);
                }
            }
            NodeKind::Proto | NodeKind::ExternProto => {
                self.keywords(n);
                if let Some(name) = n.first_token_of(TokenKind::Ident) {
                    let coded = Kind::of_type(&name.text_lossy()).is_some_and(|(_, c)| c);
                    let definition = if n.kind() == NodeKind::Proto {
                        DEFINITION
                    } else {
                        0
                    };
                    let modifiers = DECLARATION | definition | if coded { CODED } else { 0 };
                    self.push(&name, TokenType::Class, modifiers);
                }
                for c in n.child_nodes() {
                    if !self.overlaps(c.start(), c.end()) {
                        continue;
                    }
                    match c.kind() {
                        NodeKind::Interface => {
                            for d in c.child_nodes() {
                                if self.overlaps(d.start(), d.end()) {
                                    self.declaration(d, TokenType::Parameter);
                                }
                            }
                        }
                        NodeKind::ProtoBody => self.children(c, Owner::None),
                        // EXTERNPROTO's URLs: strings, left to the grammar.
                        _ => {}
                    }
                }
            }
            NodeKind::InterfaceDecl => self.declaration(n, TokenType::Property),
            NodeKind::Route => {
                let mut idents = 0;
                for t in n.significant_tokens() {
                    if is_structural_keyword(t.kind()) {
                        self.push(&t, TokenType::Keyword, 0);
                    } else if t.kind() == TokenKind::Ident {
                        // from . event TO to . event
                        let ty = if idents % 2 == 0 {
                            TokenType::Variable
                        } else {
                            TokenType::Property
                        };
                        self.push(&t, ty, 0);
                        idents += 1;
                    }
                }
            }
            NodeKind::MfValue | NodeKind::Body | NodeKind::ProtoBody => self.children(n, owner),
            // Numbers, strings and TRUE/FALSE: the grammar's.
            NodeKind::SfValue => {}
            NodeKind::Root
            | NodeKind::Header
            | NodeKind::Interface
            | NodeKind::X3dStatement
            | NodeKind::Error => self.children(n, Owner::None),
        }
    }

    /// `[DEF name] Type { body }`
    fn scene_node(&mut self, n: SyntaxNode<'_>) {
        let mut toks = n.significant_tokens();
        let mut type_name = None;
        if let Some(first) = toks.next() {
            if first.kind() == TokenKind::KwDef {
                self.push(&first, TokenType::Keyword, 0);
                if let Some(name) = toks.next().filter(|t| t.kind() == TokenKind::Ident) {
                    self.push(&name, TokenType::Variable, DECLARATION | DEFINITION);
                }
                type_name = toks.find(|t| t.kind() == TokenKind::Ident);
            } else if first.kind() == TokenKind::Ident {
                type_name = Some(first);
            }
        }
        let mut owner = Owner::Builtin;
        if let Some(t) = type_name {
            let coded = Kind::of_type(&t.text_lossy()).is_some_and(|(_, c)| c);
            let coded = if coded { CODED } else { 0 };
            let (ty, modifiers) = match self.doc.index().node_type(&t) {
                TypeRef::Proto(_) => {
                    owner = Owner::Proto;
                    (TokenType::Class, coded)
                }
                TypeRef::Builtin(_) => (TokenType::Type, DEFAULT_LIBRARY | coded),
                TypeRef::Unknown => (TokenType::Type, coded),
            };
            self.push(&t, ty, modifiers);
        }
        self.children(n, owner);
    }

    /// `access Type name [value | IS name]`: the name as `name_type`.
    fn declaration(&mut self, d: SyntaxNode<'_>, name_type: TokenType) {
        if d.kind() != NodeKind::InterfaceDecl {
            return self.node(d, Owner::None);
        }
        let view = DeclView(d);
        // X3D's access words (inputOnly, ...) are names to the lexer.
        if let Some(access) = view.access_token() {
            self.push(&access, TokenType::Keyword, 0);
        }
        if let Some(ty) = view.type_token() {
            self.push(&ty, TokenType::Type, DEFAULT_LIBRARY);
        }
        if let Some(name) = view.name() {
            self.push(&name, name_type, DECLARATION);
        }
        for v in d.child_nodes() {
            if self.overlaps(v.start(), v.end()) {
                self.node(v, Owner::None);
            }
        }
    }
}

/// The keywords that shape a scene (not the values TRUE, FALSE and NULL).
fn is_structural_keyword(kind: TokenKind) -> bool {
    kind.is_access_keyword()
        || matches!(
            kind,
            TokenKind::KwDef
                | TokenKind::KwUse
                | TokenKind::KwProto
                | TokenKind::KwExternProto
                | TokenKind::KwIs
                | TokenKind::KwRoute
                | TokenKind::KwTo
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "#VRML V2.0 utf8
PROTO Lamp [ field SFColor Tint 1 1 0 eventIn SFBool Switch ]
{ PointLight { color IS Tint on IS Switch } }
DEF Main Transform { children [ Lamp { Tint 0 0 1 } ] }
ROUTE Main.translation_changed TO Other.set_translation
CodedIndexedFaceSet { }
";

    /// Each token with its text.
    fn named(doc: &Document, tokens: &[Token]) -> Vec<(String, TokenType, u32)> {
        tokens
            .iter()
            .map(|t| {
                let text = &doc.text()[t.start as usize..t.end as usize];
                (
                    String::from_utf8_lossy(text).into_owned(),
                    t.ty,
                    t.modifiers,
                )
            })
            .collect()
    }

    fn find<'a>(
        all: &'a [(String, TokenType, u32)],
        name: &str,
    ) -> Vec<&'a (String, TokenType, u32)> {
        all.iter().filter(|(n, ..)| n == name).collect()
    }

    #[test]
    fn names_get_what_they_are() {
        let doc = Document::new(SCENE, 1);
        let all = named(&doc, &tokens(&doc, None));
        let tint = find(&all, "Tint");
        // The declaration, the IS that names it, the instance's field: none is a type.
        assert_eq!(tint.len(), 3, "{all:?}");
        assert_eq!(tint[0].1, TokenType::Parameter);
        assert_eq!(tint[0].2, DECLARATION);
        assert!(tint.iter().all(|t| t.1 == TokenType::Parameter));
        let lamp = find(&all, "Lamp");
        assert_eq!(
            lamp.iter().map(|t| (t.1, t.2)).collect::<Vec<_>>(),
            [
                (TokenType::Class, DECLARATION | DEFINITION),
                (TokenType::Class, 0)
            ]
        );
        assert_eq!(
            find(&all, "Main")[0].1,
            TokenType::Variable,
            "DEF and the ROUTE's node"
        );
        assert_eq!(find(&all, "Main")[0].2, DECLARATION | DEFINITION);
        assert_eq!(find(&all, "Main").len(), 2);
        assert_eq!(find(&all, "color")[0].1, TokenType::Property);
        assert_eq!(find(&all, "SFColor")[0].1, TokenType::Type);
        assert_eq!(find(&all, "Transform")[0].2, DEFAULT_LIBRARY);
        assert_eq!(find(&all, "translation_changed")[0].1, TokenType::Property);
        let coded = find(&all, "CodedIndexedFaceSet");
        assert_eq!(coded[0].2 & CODED, CODED);
        // No number, no string, no TRUE/FALSE.
        assert!(find(&all, "1").is_empty() && find(&all, "0").is_empty());
        assert_eq!(find(&all, "PROTO")[0].1, TokenType::Keyword);
    }

    #[test]
    fn a_range_gives_the_tokens_inside_it_and_the_encoding_is_relative() {
        let doc = Document::new(SCENE, 1);
        let line4 = SCENE.find("DEF Main").unwrap() as u32;
        let end = SCENE[line4 as usize..].find('\n').unwrap() as u32 + line4;
        let some = named(&doc, &tokens(&doc, Some((line4, end))));
        let names: Vec<&str> = some.iter().map(|t| t.0.as_str()).collect();
        assert_eq!(
            names,
            ["DEF", "Main", "Transform", "children", "Lamp", "Tint"]
        );
        let all = tokens(&doc, None);
        let data = encode(&doc, &all, Encoding::Utf16);
        // Back to absolute positions: each must be where its token starts.
        let (mut line, mut col) = (0, 0);
        for (t, d) in all.iter().zip(&data) {
            if d[0] > 0 {
                line += d[0];
                col = d[1];
            } else {
                col += d[1];
            }
            let p = doc.lines().position(t.start as usize, Encoding::Utf16);
            assert_eq!((p.line, p.col), (line, col));
            assert_eq!(d[2], t.end - t.start);
        }
    }
}
