//! Typed views over the syntax tree: what the scene layer reads from a node, a field, a
//! declaration or a ROUTE, without caring about whitespace and comments.

use wrl_syntax::{NodeKind, SyntaxElement, SyntaxNode, SyntaxToken, TokenKind};

/// A value as written in the text.
#[derive(Clone, Copy, Debug)]
pub enum Value<'a> {
    /// `[ numbers ]`, one opaque token.
    NumArray(SyntaxToken<'a>),
    /// An unbracketed run of numbers, one string, or TRUE/FALSE/NULL.
    Sf(SyntaxNode<'a>),
    /// `[ ... ]` of nodes, strings or booleans.
    Mf(SyntaxNode<'a>),
    Node(SyntaxNode<'a>),
    Use(SyntaxNode<'a>),
    Is(SyntaxNode<'a>),
}

impl<'a> Value<'a> {
    pub fn start(&self) -> u32 {
        self.syntax_start_end().0
    }
    pub fn end(&self) -> u32 {
        self.syntax_start_end().1
    }
    fn syntax_start_end(&self) -> (u32, u32) {
        match self {
            Value::NumArray(t) => (t.start(), t.end()),
            Value::Sf(n) | Value::Mf(n) | Value::Node(n) | Value::Use(n) | Value::Is(n) => {
                (n.start(), n.end())
            }
        }
    }

    /// The value that follows a name in a field or declaration.
    pub fn of(parent: SyntaxNode<'a>) -> Option<Value<'a>> {
        parent.children().find_map(|c| match c {
            SyntaxElement::Token(t) if t.kind() == TokenKind::NumArray => Some(Value::NumArray(t)),
            SyntaxElement::Node(n) => match n.kind() {
                NodeKind::SfValue => Some(Value::Sf(n)),
                NodeKind::MfValue => Some(Value::Mf(n)),
                NodeKind::Node => Some(Value::Node(n)),
                NodeKind::Use => Some(Value::Use(n)),
                NodeKind::Is => Some(Value::Is(n)),
                _ => None,
            },
            _ => None,
        })
    }
}

fn idents<'a>(node: SyntaxNode<'a>) -> impl Iterator<Item = SyntaxToken<'a>> + 'a {
    node.significant_tokens()
        .filter(|t| t.kind() == TokenKind::Ident)
}

/// `[DEF name] Type { body }`
#[derive(Clone, Copy, Debug)]
pub struct NodeView<'a>(pub SyntaxNode<'a>);

impl<'a> NodeView<'a> {
    /// An SFBool field whose default is TRUE (`colorPerVertex`, `normalPerVertex`, `ccw`, ...):
    /// false only when it is written FALSE.
    pub fn flag_true_unless_false(&self, name: &str) -> bool {
        match self.field(name).and_then(|f| f.value()) {
            Some(Value::Sf(n)) => n
                .significant_tokens()
                .next()
                .is_none_or(|t| t.kind() != TokenKind::KwFalse),
            _ => true,
        }
    }

    pub fn def_name(&self) -> Option<SyntaxToken<'a>> {
        let mut toks = self.0.significant_tokens();
        (toks.next()?.kind() == TokenKind::KwDef)
            .then(|| toks.next())
            .flatten()
            .filter(|t| t.kind() == TokenKind::Ident)
    }
    pub fn type_name(&self) -> Option<SyntaxToken<'a>> {
        let skip = usize::from(self.def_name().is_some());
        idents(self.0).nth(skip)
    }
    pub fn body(&self) -> Option<SyntaxNode<'a>> {
        self.0.first_child_of(NodeKind::Body)
    }
    /// The body's fields, declarations, ROUTEs and PROTOs.
    pub fn items(&self) -> impl Iterator<Item = SyntaxNode<'a>> + 'a {
        self.body().into_iter().flat_map(|b| b.child_nodes())
    }
    pub fn fields(&self) -> impl Iterator<Item = FieldView<'a>> + 'a {
        self.items()
            .filter(|n| n.kind() == NodeKind::Field)
            .map(FieldView)
    }
    pub fn field(&self, name: &str) -> Option<FieldView<'a>> {
        self.fields()
            .filter(|f| f.name().is_some_and(|n| n.text() == name.as_bytes()))
            .last()
    }
}

/// `name value` or `name IS other`
#[derive(Clone, Copy, Debug)]
pub struct FieldView<'a>(pub SyntaxNode<'a>);

impl<'a> FieldView<'a> {
    pub fn name(&self) -> Option<SyntaxToken<'a>> {
        idents(self.0).next()
    }
    pub fn value(&self) -> Option<Value<'a>> {
        Value::of(self.0)
    }
}

/// `access Type name [value | IS name]`
#[derive(Clone, Copy, Debug)]
pub struct DeclView<'a>(pub SyntaxNode<'a>);

impl<'a> DeclView<'a> {
    pub fn access_token(&self) -> Option<SyntaxToken<'a>> {
        self.0.significant_tokens().next()
    }
    fn idents_after_access(&self) -> impl Iterator<Item = SyntaxToken<'a>> + 'a {
        let access_is_ident = self
            .access_token()
            .is_some_and(|t| t.kind() == TokenKind::Ident);
        idents(self.0).skip(usize::from(access_is_ident))
    }
    pub fn type_token(&self) -> Option<SyntaxToken<'a>> {
        self.idents_after_access().next()
    }
    pub fn name(&self) -> Option<SyntaxToken<'a>> {
        self.idents_after_access().nth(1)
    }
    pub fn value(&self) -> Option<Value<'a>> {
        Value::of(self.0)
    }
}

/// `ROUTE from.event TO to.event`
#[derive(Clone, Copy, Debug)]
pub struct RouteView<'a>(pub SyntaxNode<'a>);

impl<'a> RouteView<'a> {
    /// The four names, when all are present: from node, from event, to node, to event.
    pub fn parts(&self) -> Option<[SyntaxToken<'a>; 4]> {
        let mut it = idents(self.0);
        Some([it.next()?, it.next()?, it.next()?, it.next()?])
    }
}

/// `PROTO name [interface] { body }` or `EXTERNPROTO name [interface] urls`
#[derive(Clone, Copy, Debug)]
pub struct ProtoView<'a>(pub SyntaxNode<'a>);

impl<'a> ProtoView<'a> {
    pub fn name(&self) -> Option<SyntaxToken<'a>> {
        idents(self.0).next()
    }
    pub fn decls(&self) -> impl Iterator<Item = DeclView<'a>> + 'a {
        self.0
            .first_child_of(NodeKind::Interface)
            .into_iter()
            .flat_map(|i| i.child_nodes())
            .filter(|n| n.kind() == NodeKind::InterfaceDecl)
            .map(DeclView)
    }
    pub fn body(&self) -> Option<SyntaxNode<'a>> {
        self.0.first_child_of(NodeKind::ProtoBody)
    }
}

/// The `Use` node's name.
pub fn use_name<'a>(node: SyntaxNode<'a>) -> Option<SyntaxToken<'a>> {
    idents(node).next()
}

/// The name an `IS` refers to.
pub fn is_target<'a>(node: SyntaxNode<'a>) -> Option<SyntaxToken<'a>> {
    idents(node).next()
}

/// Text of a token as a string (names are ASCII in practice; other bytes are replaced).
pub fn text_of(t: &SyntaxToken<'_>) -> String {
    t.text_lossy().into_owned()
}
