//! Diagnostics of a document: what `wrlc check` reports (computed once per version by
//! [`Document::diagnostics`]), and the decode check run on save, whose problems join them.

use wrl_scene::decode::Decoded;
use wrl_scene::Diagnostic;

use crate::document::Document;

/// An error per coded node that does not decode (the check run on save): code
/// `coded-decode`, on the problem's range.
pub fn decode_problems(doc: &Document) -> Vec<Diagnostic> {
    problems_of(&doc.decoded())
}

/// [`decode_problems`] of a decoding already made.
pub fn problems_of(decoded: &Decoded) -> Vec<Diagnostic> {
    decoded
        .nodes
        .iter()
        .filter_map(|n| n.result.as_ref().err())
        .map(|p| Diagnostic::error("coded-decode", p.start, p.end, p.message.clone()))
        .collect()
}
