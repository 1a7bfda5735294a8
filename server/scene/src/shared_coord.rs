//! `coord USE C` in a mesh (docs/coded-format.md §7.3): the Coordinate node the USE names, and
//! how many points it holds once decoded, which bounds the coded user mesh's vertex map.

use crate::coded::read::read_coded_ifs;
use crate::extract::find_nodes;
use crate::names::Index;
use crate::syntax_view::{use_name, NodeView, Value};
use wrl_syntax::{NodeKind, SyntaxNode, Tree};

/// The node that the USE `use_node` names (the latest DEF of its name before it), if it is a
/// Coordinate.
pub(crate) fn coordinate_of_use<'a>(
    tree: &'a Tree,
    index: &Index,
    use_node: SyntaxNode<'a>,
) -> Option<(NodeView<'a>, String)> {
    let name = use_name(use_node)?;
    let def = &index.defs[index.def_at(name.start())?];
    let node = node_at(tree.root(), def.node_span.0)?;
    let view = NodeView(node);
    view.type_name()
        .is_some_and(|t| t.text() == b"Coordinate")
        .then(|| (view, def.name.to_string()))
}

fn node_at(n: SyntaxNode<'_>, start: u32) -> Option<SyntaxNode<'_>> {
    n.child_nodes()
        .filter(|c| c.start() <= start && start < c.end().max(c.start() + 1))
        .find_map(|c| {
            if c.kind() == NodeKind::Node && c.start() == start {
                Some(c)
            } else {
                node_at(c, start)
            }
        })
}

/// The number of points `coordinate` holds once its holder is decoded: a CodedIndexedFaceSet
/// that codes it keeps the vertex order (`order`, one entry per decoded point); any other
/// holder leaves its `point` array as written.
pub(crate) fn decoded_point_count(tree: &Tree, coordinate: NodeView<'_>) -> Result<usize, String> {
    let start = coordinate.0.start();
    let coder = find_nodes(tree, "CodedIndexedFaceSet").into_iter().find(|f| {
        matches!(f.node.field("coord").and_then(|c| c.value()), Some(Value::Node(n)) if n.start() == start)
    });
    if let Some(coder) = coder {
        let fields = read_coded_ifs(&coder.node).map_err(|e| {
            format!(
                "the CodedIndexedFaceSet that holds the shared Coordinate does not read: {}",
                e.message
            )
        })?;
        if !fields.plain.iter().any(|p| p == "coord") {
            if fields.order.is_empty() {
                return Err("the CodedIndexedFaceSet that holds the shared Coordinate renumbers its points (it has no order)".into());
            }
            return Ok(fields.order.len());
        }
    }
    match coordinate.field("point").and_then(|f| f.value()) {
        None => Ok(0),
        Some(Value::NumArray(t)) => Ok(wrl_syntax::numbers::words(t.text()).count() / 3),
        Some(Value::Sf(n) | Value::Mf(n)) => Ok(wrl_syntax::numbers::words(n.text()).count() / 3),
        Some(_) => Err("the shared Coordinate's point field has no values here".into()),
    }
}
