//! Extraction of the arrays of data-heavy nodes from the syntax tree, for the coders. What
//! cannot be coded safely comes back as a [`Refusal`] with the reason (coding-spec §8.6).

mod ifs;
mod interpolator;
mod numbers;
mod point_set;
mod refusal;

pub use ifs::{extract_ifs, extract_shared_coord_user, IfsArrays};
pub use interpolator::{extract_interpolator, InterpolatorArrays, PrintedKey};
pub use numbers::{
    as_decoded, floats as floats_of, held_by_f32, ints as ints_of, not_held_by_f32, Numbers,
    NumbersError,
};
pub use point_set::{extract_point_set, PointSetArrays};
pub use refusal::Refusal;

use crate::syntax_view::NodeView;
use wrl_syntax::{NodeKind, SyntaxNode, Tree};

/// A node of a given type found in the tree, and whether it lies in a PROTO body.
#[derive(Clone, Copy, Debug)]
pub struct Found<'a> {
    pub node: NodeView<'a>,
    pub in_proto: bool,
}

/// Every node whose type is `type_name`, in text order (inside PROTO bodies and default
/// values too).
pub fn find_nodes<'a>(tree: &'a Tree, type_name: &str) -> Vec<Found<'a>> {
    let mut out = Vec::new();
    walk(tree.root(), type_name.as_bytes(), false, &mut out);
    out
}

fn walk<'a>(n: SyntaxNode<'a>, type_name: &[u8], in_proto: bool, out: &mut Vec<Found<'a>>) {
    for child in n.child_nodes() {
        let inside = in_proto || matches!(child.kind(), NodeKind::ProtoBody | NodeKind::Interface);
        if child.kind() == NodeKind::Node {
            let view = NodeView(child);
            if view.type_name().is_some_and(|t| t.text() == type_name) {
                out.push(Found {
                    node: view,
                    in_proto: inside,
                });
            }
        }
        walk(child, type_name, inside, out);
    }
}

/// Whether `n` or a node below it is of `kind` (an error, an IS, ...).
pub(crate) fn has_kind(n: SyntaxNode<'_>, kind: NodeKind) -> bool {
    n.kind() == kind || n.child_nodes().any(|c| has_kind(c, kind))
}
