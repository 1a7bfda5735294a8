//! What an editor's status bar shows of a document: how many of its nodes are coded. Counted
//! from the syntax tree (no decoding), so asking after every change costs a walk of the tree.

use wrl_scene::coded::protos::CODED_TYPES;
use wrl_scene::extract::find_nodes;

use crate::document::Document;

/// The state of one document version.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DocumentState {
    pub version: i32,
    /// Nodes whose type is one of the coded PROTOs, PROTO bodies and default values included.
    pub coded_nodes: usize,
}

pub fn document_state(doc: &Document) -> DocumentState {
    DocumentState {
        version: doc.version(),
        coded_nodes: CODED_TYPES
            .iter()
            .map(|t| find_nodes(doc.tree(), t).len())
            .sum(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_coded_nodes_of_every_kind_and_nothing_else() {
        let plain = Document::new(
            "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { } }\nPositionInterpolator { }\n",
            3,
        );
        assert_eq!(
            document_state(&plain),
            DocumentState {
                version: 3,
                coded_nodes: 0
            }
        );
        // Only the node types count: the PROTO declarations and a comment naming one do not.
        let coded = format!(
            "#VRML V2.0 utf8\n{}# CodedIndexedFaceSet\nShape {{ geometry CodedIndexedFaceSet {{ }} }}\nDEF P CodedPositionInterpolator {{ }}\nCodedOrientationInterpolator {{ }}\n",
            wrl_scene::coded::protos::all_declarations()
        );
        assert_eq!(document_state(&Document::new(&coded, 1)).coded_nodes, 3);
    }
}
