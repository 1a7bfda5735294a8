//! Inlay hints: after a coded node's type name, what it decodes to (the summary its folded
//! arrays show, for clients that do not show a fold's collapsed text). Only nodes whose type
//! name lies in the requested range are decoded.

use wrl_scene::syntax_view::NodeView;
use wrl_syntax::{NodeKind, SyntaxNode};

use crate::document::Document;
use crate::document_cache::DocumentCache;
use crate::folding::coded_summary;

/// A hint: the byte offset it goes at and its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Hint {
    pub offset: u32,
    pub label: String,
}

/// The hints whose place is inside `range` (byte offsets, ends included), summarized afresh.
pub fn inlay_hints(doc: &Document, range: (u32, u32)) -> Vec<Hint> {
    inlay_hints_with(doc, range, &DocumentCache::default())
}

/// The hints whose place is inside `range`, with the summaries the folds keep in `cache`.
pub fn inlay_hints_with(doc: &Document, range: (u32, u32), cache: &DocumentCache) -> Vec<Hint> {
    let mut out = Vec::new();
    walk(doc.tree().root(), range, cache, &mut out);
    out
}

fn walk(n: SyntaxNode<'_>, range: (u32, u32), cache: &DocumentCache, out: &mut Vec<Hint>) {
    // Nothing after the range's end or before its start can hold a hint in it.
    if n.end() < range.0 || n.start() > range.1 {
        return;
    }
    if n.kind() == NodeKind::Node {
        let view = NodeView(n);
        if let Some(t) = view
            .type_name()
            .filter(|t| t.end() >= range.0 && t.end() <= range.1)
        {
            if let Some(label) = coded_summary(view, cache) {
                out.push(Hint {
                    offset: t.end(),
                    label,
                });
                // A coded node holds no other coded node.
                return;
            }
        }
    }
    for c in n.child_nodes() {
        walk(c, range, cache, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hints_after_coded_type_names_in_the_range_only() {
        let cube = "CodedIndexedFaceSet { coord Coordinate { point [0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0] } coordIndex [2 1 1 4 1 1 4 1 4 1 4 4 4] pos 1.0 }";
        let text = format!("#VRML V2.0 utf8\nShape {{ geometry {cube} }}\nShape {{ geometry {cube} }}\nShape {{ geometry IndexedFaceSet {{ }} }}\n");
        let doc = Document::new(&text, 1);
        let ends: Vec<u32> = text
            .match_indices("CodedIndexedFaceSet")
            .map(|(i, s)| (i + s.len()) as u32)
            .collect();
        let all = inlay_hints(&doc, (0, text.len() as u32));
        assert_eq!(
            all,
            ends.iter()
                .map(|&offset| Hint {
                    offset,
                    label: "⟨6 polygons · 8 points · 1 bit⟩".to_string()
                })
                .collect::<Vec<_>>()
        );
        let second = inlay_hints(&doc, (ends[0] + 1, text.len() as u32));
        assert_eq!(
            second.iter().map(|h| h.offset).collect::<Vec<_>>(),
            [ends[1]]
        );
        assert!(inlay_hints(&doc, (0, ends[0] - 1)).is_empty());
    }
}
