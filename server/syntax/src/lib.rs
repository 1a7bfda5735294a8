//! wrl-syntax: a lossless, error-tolerant, incremental parser for VRML97 and the X3D classic
//! encoding.
//!
//! * [`parse`] turns bytes into a [`Tree`] that prints back to exactly those bytes.
//! * Numeric `[ ... ]` arrays are single tokens; [`numbers`] parses them on demand.
//! * [`reparse`] applies an edit by re-parsing only the smallest balanced region around it.
//! * [`LineIndex`] maps byte offsets to lines and columns for any mix of line ends.

mod array_scan;
mod lexer;
pub mod line_index;
pub mod numbers;
mod parser;
mod relex;
mod reparse;
mod reparse_statements;
pub mod strings;
mod text_buffer;
mod token;
mod tree;

use std::sync::Arc;

pub use array_scan::scan_number_array;
pub use lexer::{is_ident_first, is_ident_rest, number_len};
pub use line_index::LineIndex;
pub use reparse::{reparse, reparse_buffer, Edit, ReparseOutcome};
pub use text_buffer::TextBuffer;
pub use token::{ArrayInfo, TokenKind};
pub use tree::{
    GreenChild, GreenNode, GreenToken, NodeKind, SyntaxElement, SyntaxError, SyntaxNode,
    SyntaxToken, Tree,
};

/// Parses a whole file. A `Vec` is taken over without a copy.
pub fn parse(text: impl Into<Vec<u8>>) -> Tree {
    parse_buffer(TextBuffer::from(text.into()))
}

/// [`parse`] of a text that may have headroom in front (see [`TextBuffer`]).
pub fn parse_buffer(text: TextBuffer) -> Tree {
    let text = Arc::new(text);
    let lexed = lexer::lex(text.text());
    let (children, done) =
        parser::Parser::new(text.text(), &lexed, Vec::new()).run(parser::Entry::Root);
    debug_assert!(done);
    let root = GreenNode::new(NodeKind::Root, children, None);
    let unterminated = lexed
        .tokens
        .iter()
        .any(|t| t.kind == TokenKind::UnterminatedString);
    Tree::from_parts(text, Arc::new(root), unterminated)
}
