//! Document symbols: DEF'd nodes (nested as in the scene), PROTOs with their interfaces and
//! bodies, and ROUTEs. Nodes without a DEF name are not symbols; what they hold is lifted to
//! the nearest symbol around them.

use wrl_scene::field_type::Access;
use wrl_scene::syntax_view::{text_of, NodeView, ProtoView, RouteView};
use wrl_syntax::{NodeKind, SyntaxNode};

use crate::document::Document;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum SymbolKind {
    Node,
    Proto,
    ExternProto,
    Field,
    Event,
    Route,
}

#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Symbol {
    pub name: String,
    pub detail: Option<String>,
    pub kind: SymbolKind,
    /// The whole construct.
    pub range: (u32, u32),
    /// Its name.
    pub selection: (u32, u32),
    pub children: Vec<Symbol>,
}

pub fn document_symbols(doc: &Document) -> Vec<Symbol> {
    let mut out = Vec::new();
    collect(doc.tree().root(), &mut out);
    out
}

fn collect(n: SyntaxNode<'_>, out: &mut Vec<Symbol>) {
    for c in n.child_nodes() {
        match c.kind() {
            NodeKind::Node => {
                let view = NodeView(c);
                let mut children = Vec::new();
                collect_below(c, &mut children);
                match view.def_name() {
                    Some(name) => out.push(Symbol {
                        name: text_of(&name),
                        detail: view.type_name().map(|t| text_of(&t)),
                        kind: SymbolKind::Node,
                        range: (c.start(), c.end()),
                        selection: (name.start(), name.end()),
                        children,
                    }),
                    None => out.extend(children),
                }
            }
            NodeKind::Proto | NodeKind::ExternProto => {
                let view = ProtoView(c);
                let Some(name) = view.name() else { continue };
                let mut children: Vec<Symbol> = view
                    .decls()
                    .filter_map(|d| {
                        let (access, ty, decl) = (d.access_token()?, d.type_token()?, d.name()?);
                        let access = Access::from_keyword(&text_of(&access))?;
                        let kind = if matches!(access, Access::EventIn | Access::EventOut) {
                            SymbolKind::Event
                        } else {
                            SymbolKind::Field
                        };
                        Some(Symbol {
                            name: text_of(&decl),
                            detail: Some(format!("{} {}", access.keyword(), text_of(&ty))),
                            kind,
                            range: (d.0.start(), d.0.end()),
                            selection: (decl.start(), decl.end()),
                            children: Vec::new(),
                        })
                    })
                    .collect();
                if let Some(body) = view.body() {
                    collect(body, &mut children);
                }
                let external = c.kind() == NodeKind::ExternProto;
                out.push(Symbol {
                    name: text_of(&name),
                    detail: Some(if external { "EXTERNPROTO" } else { "PROTO" }.to_string()),
                    kind: if external {
                        SymbolKind::ExternProto
                    } else {
                        SymbolKind::Proto
                    },
                    range: (c.start(), c.end()),
                    selection: (name.start(), name.end()),
                    children,
                });
            }
            NodeKind::Route => {
                let Some([a, ae, b, be]) = RouteView(c).parts() else {
                    continue;
                };
                out.push(Symbol {
                    name: format!(
                        "{}.{} TO {}.{}",
                        text_of(&a),
                        text_of(&ae),
                        text_of(&b),
                        text_of(&be)
                    ),
                    detail: Some("ROUTE".to_string()),
                    kind: SymbolKind::Route,
                    range: (c.start(), c.end()),
                    selection: (a.start(), be.end()),
                    children: Vec::new(),
                });
            }
            // Field values, lists and bodies hold nodes further down.
            _ => collect(c, out),
        }
    }
}

/// Symbols inside a node: those of its body.
fn collect_below(node: SyntaxNode<'_>, out: &mut Vec<Symbol>) {
    if let Some(body) = NodeView(node).body() {
        collect(body, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hierarchy_of_defs_protos_and_routes() {
        let src = "#VRML V2.0 utf8
PROTO Lamp [ exposedField SFColor color 1 1 1  eventIn SFBool on ] { DEF Bulb PointLight { } }
DEF Room Group { children [
  Transform { children [ DEF L1 Lamp { } DEF T TimeSensor { } ] }
] }
ROUTE T.isActive TO L1.on
";
        let doc = Document::new(src, 1);
        let syms = document_symbols(&doc);
        let names: Vec<(&str, SymbolKind)> =
            syms.iter().map(|s| (s.name.as_str(), s.kind)).collect();
        assert_eq!(
            names,
            [
                ("Lamp", SymbolKind::Proto),
                ("Room", SymbolKind::Node),
                ("T.isActive TO L1.on", SymbolKind::Route)
            ]
        );
        let lamp: Vec<&str> = syms[0].children.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(lamp, ["color", "on", "Bulb"]);
        assert_eq!(syms[0].children[1].kind, SymbolKind::Event);
        // The un-named Transform is not a symbol: its DEF'd children sit directly under Room.
        let room: Vec<(&str, Option<&str>)> = syms[1]
            .children
            .iter()
            .map(|s| (s.name.as_str(), s.detail.as_deref()))
            .collect();
        assert_eq!(room, [("L1", Some("Lamp")), ("T", Some("TimeSensor"))]);
        let sel = syms[1].selection;
        assert_eq!(&src[sel.0 as usize..sel.1 as usize], "Room");
    }
}
