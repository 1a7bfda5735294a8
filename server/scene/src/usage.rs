//! Who refers to a DEF'd node: how often it is USE'd and which of its events are ROUTEd.
//! The encoder needs this to refuse nodes whose arrays it would reorder for other users. It is
//! read off the scene index ([`crate::names`]), which resolves the names.

use std::collections::HashMap;

use crate::names::{Index, Role, Symbol};
use wrl_syntax::Tree;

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

/// References to every DEF'd node, keyed by the node's start offset, as the scene index
/// resolves them (a USE or ROUTE names the latest DEF of the name before it in its name space).
#[derive(Clone, Debug, Default)]
pub struct Usage {
    by_node: HashMap<u32, NodeUsage>,
}

impl Usage {
    pub fn of_tree(tree: &Tree) -> Usage {
        Usage::of_index(&Index::build(tree))
    }

    pub fn of_index(index: &Index) -> Usage {
        let mut by_def: Vec<NodeUsage> = index
            .defs
            .iter()
            .map(|d| NodeUsage {
                name: d.name.to_string(),
                ..NodeUsage::default()
            })
            .collect();
        for o in &index.occurrences {
            if let (Symbol::Def(i), Role::Use) = (o.symbol, o.role) {
                by_def[i].uses += 1;
            }
        }
        for r in &index.routes {
            if let Some(i) = r.from {
                by_def[i].routed_out.push(r.from_event.clone());
            }
            if let Some(i) = r.to {
                by_def[i].routed_in.push(r.to_event.clone());
            }
        }
        let mut by_node = HashMap::with_capacity(by_def.len());
        for (d, u) in index.defs.iter().zip(by_def) {
            by_node.insert(d.node_span.0, u);
        }
        Usage { by_node }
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
