//! What is at an offset: the name under the cursor, the tokens before it, the node a field
//! belongs to and what the node table or a PROTO says about that field.

use wrl_scene::field_type::{Access, FieldType, NodeClasses};
use wrl_scene::syntax_view::{text_of, DeclView, FieldView, NodeView};
use wrl_syntax::{NodeKind, SyntaxElement, SyntaxNode, SyntaxToken, TokenKind};

use crate::document::Document;
use wrl_scene::names::TypeRef;

/// The name token at `offset`, or the one just before it (a cursor right after a name).
pub fn name_at<'a>(root: SyntaxNode<'a>, offset: u32) -> Option<SyntaxToken<'a>> {
    let is_name = |t: &SyntaxToken<'_>| t.kind() == TokenKind::Ident;
    if let Some(t) = root.token_at(offset).filter(is_name) {
        return Some(t);
    }
    offset
        .checked_sub(1)
        .and_then(|o| root.token_at(o))
        .filter(is_name)
}

/// The last token that is not whitespace or a comment and ends at or before `offset`.
pub fn prev_significant<'a>(node: SyntaxNode<'a>, offset: u32) -> Option<SyntaxToken<'a>> {
    let mut best: Option<SyntaxElement<'a>> = None;
    for child in node.children() {
        if child.start() >= offset {
            break;
        }
        if child.end() > offset {
            // The child straddles the offset: look inside it first.
            if let Some(n) = child.as_node() {
                if let Some(t) = prev_significant(n, offset) {
                    return Some(t);
                }
            }
            break;
        }
        match child {
            SyntaxElement::Token(t) if t.kind().is_trivia() => {}
            SyntaxElement::Node(n) if last_significant(n).is_none() => {}
            c => best = Some(c),
        }
    }
    match best? {
        SyntaxElement::Token(t) => Some(t),
        SyntaxElement::Node(n) => last_significant(n),
    }
}

fn last_significant<'a>(node: SyntaxNode<'a>) -> Option<SyntaxToken<'a>> {
    let children: Vec<SyntaxElement<'a>> = node.children().collect();
    for child in children.into_iter().rev() {
        match child {
            SyntaxElement::Token(t) if !t.kind().is_trivia() => return Some(t),
            SyntaxElement::Node(n) => {
                if let Some(t) = last_significant(n) {
                    return Some(t);
                }
            }
            _ => {}
        }
    }
    None
}

/// The `Node` that owns a `Body`, found on an ancestor path (`path[i]` is the body).
pub fn owner_of_body<'a>(path: &[SyntaxNode<'a>], i: usize) -> Option<SyntaxNode<'a>> {
    (i > 0 && path[i - 1].kind() == NodeKind::Node).then(|| path[i - 1])
}

/// A field or event of a node, from the node table, a PROTO's interface or a Script's
/// declarations.
#[derive(Clone, Debug, PartialEq)]
pub struct MemberInfo {
    pub name: String,
    pub ty: Option<FieldType>,
    pub type_name: String,
    pub access: Access,
    /// The default as VRML text (empty for events); may be shortened.
    pub default: String,
    pub doc: Option<&'static str>,
    pub accepts: NodeClasses,
    /// Where it is declared, for PROTO and Script declarations.
    pub declared_at: Option<(u32, u32)>,
}

/// Shortens VRML text for a one-line summary.
pub fn summary(text: &str, max: usize) -> String {
    let squashed: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
    if squashed.chars().count() <= max {
        return squashed;
    }
    let cut: String = squashed.chars().take(max).collect();
    format!("{cut} …")
}

/// The type of the node `n` (a `Node`).
pub fn type_of(doc: &Document, n: SyntaxNode<'_>) -> TypeRef {
    match NodeView(n).type_name() {
        Some(t) => doc.index().node_type(&t),
        None => TypeRef::Unknown,
    }
}

/// The type name of node `n` as written.
pub fn type_of_name(_doc: &Document, n: SyntaxNode<'_>) -> String {
    NodeView(n)
        .type_name()
        .map(|t| text_of(&t))
        .unwrap_or_default()
}

/// The member `name` of node `n`: a standard field (also `set_x` / `x_changed` forms), a PROTO
/// declaration, or a Script's own declaration.
pub fn member(doc: &Document, n: SyntaxNode<'_>, name: &str) -> Option<MemberInfo> {
    match type_of(doc, n) {
        TypeRef::Builtin(def) => {
            if def.name == "Script" {
                for item in NodeView(n)
                    .items()
                    .filter(|i| i.kind() == NodeKind::InterfaceDecl)
                {
                    let d = DeclView(item);
                    if d.name().is_some_and(|t| t.text() == name.as_bytes()) {
                        return decl_member(doc, d);
                    }
                }
            }
            let f = def.field(name)?;
            Some(MemberInfo {
                name: f.name.to_string(),
                ty: Some(f.ty),
                type_name: f.ty.name().to_string(),
                access: f.access,
                default: f.default.to_string(),
                doc: Some(f.doc),
                accepts: if f.ty.is_node() {
                    f.accepts
                } else {
                    NodeClasses::NONE
                },
                declared_at: None,
            })
        }
        TypeRef::Proto(p) => {
            let proto = &doc.index().protos[p];
            let d = proto.decls.iter().find(|d| d.name == name)?;
            let default = d.value.map(|(a, b)| {
                String::from_utf8_lossy(&doc.text()[a as usize..b as usize]).into_owned()
            });
            Some(MemberInfo {
                name: d.name.clone(),
                ty: d.ty,
                type_name: d.type_name.clone(),
                access: d.access,
                default: summary(&default.unwrap_or_default(), 60),
                doc: None,
                accepts: if d.ty.is_some_and(FieldType::is_node) {
                    NodeClasses::ANY
                } else {
                    NodeClasses::NONE
                },
                declared_at: Some(d.name_span),
            })
        }
        TypeRef::Unknown => None,
    }
}

/// A Script's (or any node body's) interface declaration as a member.
pub fn decl_member(doc: &Document, d: DeclView<'_>) -> Option<MemberInfo> {
    let access = Access::from_keyword(&text_of(&d.access_token()?))?;
    let type_name = text_of(&d.type_token()?);
    let name = d.name()?;
    let ty = FieldType::from_name(&type_name);
    let default = d.value().map(|v| {
        String::from_utf8_lossy(&doc.text()[v.start() as usize..v.end() as usize]).into_owned()
    });
    Some(MemberInfo {
        name: text_of(&name),
        ty,
        type_name,
        access,
        default: summary(&default.unwrap_or_default(), 60),
        doc: None,
        accepts: if ty.is_some_and(FieldType::is_node) {
            NodeClasses::ANY
        } else {
            NodeClasses::NONE
        },
        declared_at: Some((name.start(), name.end())),
    })
}

/// The field a value belongs to: for a `Field` node, its owning node and its name.
pub fn field_name<'a>(f: SyntaxNode<'a>) -> Option<SyntaxToken<'a>> {
    FieldView(f).name()
}

/// Formats a count with thousands separators: 2048 → "2,048".
pub fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn previous_token_skips_trivia_and_empty_errors() {
        let src = "Shape { geometry # note\n Bo }";
        let tree = wrl_syntax::parse(src.as_bytes().to_vec());
        let at = src.find("Bo").unwrap() as u32;
        let prev = prev_significant(tree.root(), at).unwrap();
        assert_eq!(prev.text(), b"geometry");
        assert_eq!(prev_significant(tree.root(), 0).map(|t| t.start()), None);
        assert_eq!(name_at(tree.root(), at + 2).unwrap().text(), b"Bo");
    }

    #[test]
    fn thousands_separators() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(2048), "2,048");
        assert_eq!(thousands(1234567), "1,234,567");
    }
}
