//! Lexing a region again after an edit without reading its unchanged tokens: a node body
//! that holds a list of millions of numbers is one token for that list, and re-scanning it
//! for a keystroke elsewhere in the body would cost more than everything else the edit needs.
//!
//! Tokens are lexed afresh from the last token before the edit whose lexing cannot depend on
//! the edited text, up to the first token boundary after the edit that is also an old one.
//! Lexing a token reads only the text from its start on, so from that boundary on the old
//! tokens are what lexing the new text gives; before the edit, only a `[` looks ahead (a list
//! of numbers only is one token), past numbers, separators and comments, so the fresh lexing
//! starts before any such run that reaches the edit.

use crate::array_scan::is_number_byte;
use crate::lexer::{lex_one, Lexed};
use crate::reparse::Edit;
use crate::token::TokenKind;
use crate::tree::{GreenChild, GreenNode, GreenToken};

/// The tokens of the region `start..new_end` of `new_text` (whose old version is `old`,
/// starting at the same offset, the edit inside it), or `None` when the tokens do not end at
/// the region's end (the edit merged its closing bracket into something else).
pub(crate) fn relex_region(
    old: &GreenNode,
    start: usize,
    old_text: &[u8],
    edit: &Edit,
    new_text: &[u8],
    new_end: usize,
) -> Option<Lexed> {
    let mut old_tokens = Vec::new();
    collect_tokens(old, &mut old_tokens);
    let mut old_starts = Vec::with_capacity(old_tokens.len() + 1);
    let mut at = start;
    for t in &old_tokens {
        old_starts.push(at);
        at += t.len as usize;
    }
    old_starts.push(at);

    // Tokens that end before the edit starts keep their length; walk back over those whose
    // bytes a `[` before them scans across.
    let mut keep = old_starts[1..].partition_point(|&end| end < edit.start);
    while keep > 0
        && !stops_a_scan(
            &old_tokens[keep - 1],
            &old_text[old_starts[keep - 1]..old_starts[keep]],
        )
    {
        keep -= 1;
    }
    let delta = edit.new_end as i64 - edit.old_end as i64;
    let mut lexed = Lexed::default();
    for t in &old_tokens[..keep] {
        lexed.push(t.kind, t.len as usize, t.info);
    }
    let mut i = old_starts[keep];
    let mut old_next = keep;
    loop {
        if i >= edit.new_end {
            let old_at = (i as i64 - delta) as usize;
            while old_next < old_tokens.len() && old_starts[old_next] < old_at {
                old_next += 1;
            }
            if old_starts[old_next] == old_at && old_at >= edit.old_end {
                for t in &old_tokens[old_next..] {
                    lexed.push(t.kind, t.len as usize, t.info);
                }
                return Some(lexed);
            }
        }
        if i >= new_end {
            return None;
        }
        let (kind, len, info) = lex_one(new_text, i);
        lexed.push(kind, len, info);
        i += len;
    }
}

fn collect_tokens(node: &GreenNode, out: &mut Vec<GreenToken>) {
    for child in node.children.iter() {
        match child {
            GreenChild::Token(t) => out.push(t.clone()),
            GreenChild::Node(n) => collect_tokens(n, out),
        }
    }
}

/// Whether a `[` scanning for a list of numbers stops inside this token: it holds a byte that
/// is neither part of a number nor a separator, and it is not a `[` itself (whose own kind
/// depends on what follows it). Comments do not stop a scan.
fn stops_a_scan(token: &GreenToken, bytes: &[u8]) -> bool {
    match token.kind {
        TokenKind::Whitespace | TokenKind::Comment | TokenKind::LBracket => false,
        _ => bytes
            .iter()
            .any(|&b| !is_number_byte(b) && !matches!(b, b' ' | b'\t' | b'\r' | b'\n' | b',')),
    }
}
