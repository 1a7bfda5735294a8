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
    find_nodes_in(tree, type_name, None)
}

/// [`find_nodes`], of the nodes whose span overlaps `selection` (both ends included; every node
/// with `None`): only the branches that overlap it are walked, so a cursor in a file of
/// thousands of shapes costs a walk down to it, not a walk of the file.
pub fn find_nodes_in<'a>(
    tree: &'a Tree,
    type_name: &str,
    selection: Option<(u32, u32)>,
) -> Vec<Found<'a>> {
    let mut out = Vec::new();
    walk(
        tree.root(),
        type_name.as_bytes(),
        selection,
        false,
        &mut out,
    );
    out
}

/// [`find_nodes`] in the top-level statement `stmt` (itself included).
pub(crate) fn find_nodes_of_statement<'a>(stmt: SyntaxNode<'a>, type_name: &str) -> Vec<Found<'a>> {
    let mut out = Vec::new();
    if type_of(stmt) == Some(type_name.as_bytes()) {
        out.push(Found {
            node: NodeView(stmt),
            in_proto: false,
        });
    }
    walk(stmt, type_name.as_bytes(), None, false, &mut out);
    out
}

fn walk<'a>(
    n: SyntaxNode<'a>,
    type_name: &[u8],
    selection: Option<(u32, u32)>,
    in_proto: bool,
    out: &mut Vec<Found<'a>>,
) {
    for child in n.child_nodes() {
        // What lies inside a node that does not overlap the selection does not either.
        if selection.is_some_and(|(a, b)| child.start() > b || child.end() < a) {
            continue;
        }
        let inside = in_proto || matches!(child.kind(), NodeKind::ProtoBody | NodeKind::Interface);
        if type_of(child) == Some(type_name) {
            out.push(Found {
                node: NodeView(child),
                in_proto: inside,
            });
        }
        walk(child, type_name, selection, inside, out);
    }
}

/// Whether `tree` has a node of one of `type_names` that does not overlap `except` (any such
/// node with `None`; both ends included, as in [`find_nodes_in`]). The text is searched for the
/// names first (all in one pass), so a file without them is not walked; the walk stops at the
/// first node found.
pub fn has_node_of(tree: &Tree, type_names: &[&str], except: Option<(u32, u32)>) -> bool {
    let named = aho_corasick::AhoCorasick::new(type_names)
        .ok()
        .is_none_or(|names| names.is_match(tree.text()));
    let names: Vec<&[u8]> = type_names.iter().map(|t| t.as_bytes()).collect();
    named && any_node(tree.root(), &names, except)
}

fn any_node(n: SyntaxNode<'_>, type_names: &[&[u8]], except: Option<(u32, u32)>) -> bool {
    n.child_nodes().any(|child| {
        let (start, end) = (child.start(), child.end());
        // Every node inside one wholly inside `except` overlaps it.
        if except.is_some_and(|(a, b)| a <= start && end <= b) {
            return false;
        }
        let counts = except.is_none_or(|(a, b)| start > b || end < a)
            && type_of(child).is_some_and(|t| type_names.contains(&t));
        counts || any_node(child, type_names, except)
    })
}

/// The type name of `n`, when it is a node.
fn type_of<'a>(n: SyntaxNode<'a>) -> Option<&'a [u8]> {
    if n.kind() != NodeKind::Node {
        return None;
    }
    NodeView(n).type_name().map(|t| t.text())
}

/// Whether `n` or a node below it is of `kind` (an error, an IS, ...).
pub(crate) fn has_kind(n: SyntaxNode<'_>, kind: NodeKind) -> bool {
    n.kind() == kind || n.child_nodes().any(|c| has_kind(c, kind))
}
