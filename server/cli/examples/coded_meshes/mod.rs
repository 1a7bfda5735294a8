//! The meshes one coding of a file coded, each with its original IndexedFaceSet and its coded
//! node, for the corpus examples that compare the two (draco_compare.rs,
//! connectivity_compare.rs).

use wrl_scene::encode::{Encoded, NodeOutcome};
use wrl_scene::extract::{find_nodes, Found};
use wrl_syntax::Tree;

/// Each IndexedFaceSet that `encoded` coded: its outcome, its node in `tree` and its coded
/// node in `coded_tree` (the tree of the coded text), in text order (inside PROTO bodies too).
/// `name` names the file when the two trees disagree.
pub fn coded_meshes<'e, 't, 'c>(
    name: &str,
    tree: &'t Tree,
    encoded: &'e Encoded,
    coded_tree: &'c Tree,
) -> Vec<(&'e NodeOutcome, Found<'t>, Found<'c>)> {
    let originals = find_nodes(tree, "IndexedFaceSet");
    let coded_nodes = find_nodes(coded_tree, "CodedIndexedFaceSet");
    let outcomes: Vec<&NodeOutcome> = encoded
        .nodes
        .iter()
        .filter(|n| n.type_name == "IndexedFaceSet" && n.result.is_ok())
        .collect();
    assert_eq!(outcomes.len(), coded_nodes.len(), "{name}");
    outcomes
        .into_iter()
        .zip(coded_nodes)
        .map(|(outcome, coded)| {
            let original = *originals
                .iter()
                .find(|f| f.node.0.start() == outcome.start)
                .expect("the coded node's original");
            (outcome, original, coded)
        })
        .collect()
}
