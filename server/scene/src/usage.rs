//! Who refers to a DEF'd node: how often it is USE'd and which of its events are ROUTEd.
//! The encoder needs this to refuse nodes whose arrays it would reorder for other users.

use std::collections::HashMap;

use crate::syntax_view::{text_of, use_name, NodeView, ProtoView, RouteView};
use wrl_syntax::{NodeKind, SyntaxNode, Tree};

/// The references to one DEF'd node.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct NodeUsage {
    pub name: String,
    pub uses: u32,
    /// Events of the node that ROUTEs send to.
    pub routed_in: Vec<String>,
    /// Events of the node that ROUTEs come from.
    pub routed_out: Vec<String>,
}

/// References to every DEF'd node, keyed by the node's start offset. USE and ROUTE resolve to
/// the latest DEF of the name before them in the same name space (file or PROTO body).
#[derive(Clone, Debug, Default)]
pub struct Usage {
    by_node: HashMap<u32, NodeUsage>,
}

impl Usage {
    pub fn of_tree(tree: &Tree) -> Usage {
        let mut walk = Walk {
            usage: Usage::default(),
            scopes: vec![HashMap::new()],
        };
        walk.statements(tree.root());
        walk.usage
    }

    /// References to the node starting at `start`, if it is DEF'd.
    pub fn node(&self, start: u32) -> Option<&NodeUsage> {
        self.by_node.get(&start)
    }

    /// Whether anything but its own place in the tree refers to the node at `start`.
    pub fn is_shared_or_routed(&self, start: u32) -> bool {
        self.node(start)
            .is_some_and(|u| u.uses > 0 || !u.routed_in.is_empty() || !u.routed_out.is_empty())
    }
}

struct Walk {
    usage: Usage,
    /// DEF name → node start, innermost name space last.
    scopes: Vec<HashMap<String, u32>>,
}

impl Walk {
    fn statements(&mut self, parent: SyntaxNode<'_>) {
        for n in parent.child_nodes() {
            self.element(n);
        }
    }

    fn element(&mut self, n: SyntaxNode<'_>) {
        match n.kind() {
            NodeKind::Node => {
                let view = NodeView(n);
                if let Some(name) = view.def_name() {
                    let name = text_of(&name);
                    self.scopes
                        .last_mut()
                        .expect("scope")
                        .insert(name.clone(), n.start());
                    self.usage.by_node.insert(
                        n.start(),
                        NodeUsage {
                            name,
                            ..NodeUsage::default()
                        },
                    );
                }
                for item in view.items() {
                    self.element(item);
                }
            }
            NodeKind::Use => {
                if let Some(name) = use_name(n) {
                    if let Some(start) = self.scopes.last().and_then(|s| s.get(&text_of(&name))) {
                        if let Some(u) = self.usage.by_node.get_mut(start) {
                            u.uses += 1;
                        }
                    }
                }
            }
            NodeKind::Route => {
                let Some([from, from_event, to, to_event]) = RouteView(n).parts() else {
                    return;
                };
                let scope = self.scopes.last().expect("scope");
                let (from, to) = (
                    scope.get(&text_of(&from)).copied(),
                    scope.get(&text_of(&to)).copied(),
                );
                if let Some(u) = from.and_then(|s| self.usage.by_node.get_mut(&s)) {
                    u.routed_out.push(text_of(&from_event));
                }
                if let Some(u) = to.and_then(|s| self.usage.by_node.get_mut(&s)) {
                    u.routed_in.push(text_of(&to_event));
                }
            }
            NodeKind::Proto => {
                let view = ProtoView(n);
                for decl in view.decls() {
                    self.scopes.push(HashMap::new());
                    self.element_children(decl.0);
                    self.scopes.pop();
                }
                if let Some(body) = view.body() {
                    self.scopes.push(HashMap::new());
                    self.statements(body);
                    self.scopes.pop();
                }
            }
            // Field values, declarations with values and lists hold nodes further down.
            NodeKind::Field | NodeKind::InterfaceDecl | NodeKind::MfValue => {
                self.element_children(n)
            }
            _ => {}
        }
    }

    fn element_children(&mut self, n: SyntaxNode<'_>) {
        for c in n.child_nodes() {
            self.element(c);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_uses_and_routes_per_name_space() {
        let src = b"#VRML V2.0 utf8\nDEF C Coordinate { }\nGroup { children [ Shape { geometry IndexedFaceSet { coord USE C } } ] }\nDEF T Transform { }\nROUTE T.translation_changed TO T.set_translation\nPROTO P [ ] { DEF C Coordinate { } }\n";
        let tree = wrl_syntax::parse(src.to_vec());
        let usage = Usage::of_tree(&tree);
        let start = |needle: &[u8]| {
            tree.text()
                .windows(needle.len())
                .position(|w| w == needle)
                .unwrap() as u32
        };
        let c = usage.node(start(b"DEF C")).unwrap();
        assert_eq!((c.name.as_str(), c.uses), ("C", 1));
        let t = usage.node(start(b"DEF T")).unwrap();
        assert_eq!(
            (t.routed_in.clone(), t.routed_out.clone()),
            (
                vec!["set_translation".to_string()],
                vec!["translation_changed".to_string()]
            )
        );
        let in_proto = tree.text().windows(5).rposition(|w| w == b"DEF C").unwrap() as u32;
        assert!(
            !usage.is_shared_or_routed(in_proto),
            "the PROTO's C is another node"
        );
    }
}
