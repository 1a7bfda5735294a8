//! Incremental reparse at the top level: an edit between or across top-level statements
//! (typing a ROUTE at the end of a file, a space at column 0, the header line) re-parses the
//! statements around it instead of the whole file.
//!
//! The parse starts at a statement boundary before the edit where the old parse did not look
//! ahead (the statement before it ended with its own closing token), runs over a window of
//! the new text, and stops at the first boundary after the edit where the new statements meet
//! the old ones. From a top-level boundary the parser's state is only its position, so from
//! there on the old statements are the full parse's; what the statements before it looked at
//! beyond it (at most [`LOOKAHEAD`] significant tokens) is checked against the old tokens, since
//! the window may have cut a token short.

use std::sync::Arc;

use crate::lexer::{lex, Lexed};
use crate::parser::{Entry, Parser};
use crate::reparse::Edit;
use crate::token::TokenKind;
use crate::tree::{GreenChild, GreenNode, GreenToken, NodeKind, Tree};

/// Significant tokens the parser may examine past its position (`nth(2)`).
const LOOKAHEAD: usize = 3;

/// Bytes of new text parsed past the edit at first; doubled while the parses do not meet.
const FIRST_WINDOW: usize = 4096;

/// The new root, or `None` when the statements around the edit cannot be re-parsed alone
/// (the edit changes the structure past a few times the window, or an unclosed string runs
/// on): then only a full parse is right.
pub(crate) fn reparse_statements(
    old: &Tree,
    edit: &Edit,
    new_text: &[u8],
) -> Option<(Arc<GreenNode>, bool)> {
    let root = old.green();
    let children = &root.children;
    let starts = child_starts(children);
    let delta = edit.new_end as i64 - edit.old_end as i64;
    // The first statement the edit may change: one that ends where the edit starts can grow.
    let touched = children
        .iter()
        .zip(&starts)
        .position(|(c, &s)| s + c.len() as usize >= edit.start)
        .unwrap_or(children.len());
    let mut first = restart_point(children, touched);
    let (from, entry) = if first <= header_end(children) {
        first = 0;
        (0, Entry::Root)
    } else {
        (starts[first], Entry::Statements)
    };
    let mut window = FIRST_WINDOW;
    loop {
        let to = (edit.new_end + window).min(new_text.len());
        let at_end = to == new_text.len();
        let lexed = lex(&new_text[from..to]);
        let (new_children, _) = Parser::new(&new_text[from..to], &lexed, Vec::new()).run(entry);
        if let Some((kept_new, kept_old, unterminated)) = meeting_point(
            &new_children,
            &lexed,
            from,
            at_end,
            children,
            &starts,
            first,
            edit,
            delta,
        ) {
            let mut root_children =
                Vec::with_capacity(first + kept_new + children.len() - kept_old);
            root_children.extend_from_slice(&children[..first]);
            root_children.extend(new_children.into_iter().take(kept_new));
            root_children.extend_from_slice(&children[kept_old..]);
            let root = GreenNode::new(NodeKind::Root, root_children, None);
            return Some((
                Arc::new(root),
                old.has_unterminated_string() || unterminated,
            ));
        }
        // A window past half the file costs what a full parse does.
        if at_end || (to - from) * 2 > new_text.len() {
            return None;
        }
        window *= 4;
    }
}

fn child_starts(children: &[GreenChild]) -> Vec<usize> {
    let mut at = 0;
    children
        .iter()
        .map(|c| {
            let start = at;
            at += c.len() as usize;
            start
        })
        .collect()
}

/// The children before the first statement: a byte order mark and the header line.
fn header_end(children: &[GreenChild]) -> usize {
    let mut i = 0;
    if matches!(children.first(), Some(GreenChild::Token(t)) if t.kind == TokenKind::Bom) {
        i += 1;
    }
    if matches!(children.get(i), Some(GreenChild::Node(n)) if n.kind == NodeKind::Header) {
        i += 1;
    }
    i
}

/// The child index at or before `touched` where a parse can start: the last statement before
/// it (trivia aside) ended with its own closing token, so its parse never looked past it.
fn restart_point(children: &[GreenChild], touched: usize) -> usize {
    let mut i = touched.min(children.len());
    loop {
        match children[..i].iter().rposition(|c| !is_trivia(c)) {
            None => return 0,
            Some(prev) if ends_without_lookahead(&children[prev]) => return i,
            Some(prev) => i = prev,
        }
    }
}

fn is_trivia(child: &GreenChild) -> bool {
    matches!(child, GreenChild::Token(t) if t.kind.is_trivia())
}

/// Whether the parser finished this top-level element without examining what follows it.
fn ends_without_lookahead(child: &GreenChild) -> bool {
    let GreenChild::Node(node) = child else {
        return false;
    };
    let last = node.children.last();
    let closed_by = |kind: NodeKind, closer: TokenKind| {
        matches!(last, Some(GreenChild::Node(n)) if n.kind == kind
            && matches!(n.children.last(), Some(GreenChild::Token(t)) if t.kind == closer))
    };
    let has_error = || {
        node.children
            .iter()
            .any(|c| matches!(c, GreenChild::Node(n) if n.kind == NodeKind::Error))
    };
    let ends_with_name =
        || matches!(last, Some(GreenChild::Token(t)) if t.kind == TokenKind::Ident);
    match node.kind {
        NodeKind::Header => true,
        NodeKind::Node => closed_by(NodeKind::Body, TokenKind::RBrace),
        NodeKind::Proto => closed_by(NodeKind::ProtoBody, TokenKind::RBrace),
        NodeKind::ExternProto => {
            closed_by(NodeKind::MfValue, TokenKind::RBracket)
                || matches!(last, Some(GreenChild::Token(t)) if t.kind == TokenKind::NumArray)
        }
        // Complete: every step was taken, the last one a name.
        NodeKind::Use | NodeKind::Route => ends_with_name() && !has_error(),
        _ => false,
    }
}

/// Where the new statements meet the old ones: the count of new children to keep, the index
/// of the first old child kept after them, and whether the kept new text holds an unclosed
/// string.
#[allow(clippy::too_many_arguments)]
fn meeting_point(
    new_children: &[GreenChild],
    lexed: &Lexed,
    from: usize,
    at_end: bool,
    old_children: &[GreenChild],
    old_starts: &[usize],
    first: usize,
    edit: &Edit,
    delta: i64,
) -> Option<(usize, usize, bool)> {
    let old_len = old_starts
        .last()
        .zip(old_children.last())
        .map_or(0, |(s, c)| s + c.len() as usize);
    let mut at = from;
    let mut old_i = first;
    // Before the first statement the parser is reading the header, not statements.
    let (new_first, old_first) = (header_end(new_children), header_end(old_children));
    for kept in 0..=new_children.len() {
        // A boundary after the whole fragment is one only when the fragment is the rest of the text.
        if kept == new_children.len() && !at_end {
            break;
        }
        if at >= edit.new_end && (from > 0 || kept >= new_first) {
            let old_at = (at as i64 - delta) as usize;
            while old_i < old_children.len() && old_starts[old_i] < old_at {
                old_i += 1;
            }
            let old_boundary = (old_i < old_children.len() && old_starts[old_i] == old_at)
                || (old_i == old_children.len() && old_at == old_len);
            if old_boundary && old_at >= edit.old_end && old_i >= old_first {
                let tokens = token_index_at(lexed, at - from)?;
                let unterminated = lexed.tokens[..tokens]
                    .iter()
                    .any(|t| t.kind == TokenKind::UnterminatedString);
                // A string left open in the window may close past it: only the whole rest of
                // the text tells.
                if unterminated && !at_end {
                    return None;
                }
                if lookahead_matches(lexed, tokens, at_end, &old_children[old_i..]) {
                    return Some((kept, old_i, unterminated));
                }
            }
        }
        if let Some(c) = new_children.get(kept) {
            at += c.len() as usize;
        }
    }
    None
}

/// The index of the token that starts at byte `offset` of the fragment.
fn token_index_at(lexed: &Lexed, offset: usize) -> Option<usize> {
    let mut at = 0;
    for (i, t) in lexed.tokens.iter().enumerate() {
        if at == offset {
            return Some(i);
        }
        if at > offset {
            return None;
        }
        at += t.len as usize;
    }
    (at == offset).then_some(lexed.tokens.len())
}

/// Whether the fragment's tokens from `index` on (up to the [`LOOKAHEAD`]-th significant one)
/// are the old tokens at the same place: the window may have cut one short.
fn lookahead_matches(lexed: &Lexed, index: usize, at_end: bool, old: &[GreenChild]) -> bool {
    let mut expected = Vec::new();
    let mut significant = 0;
    for child in old {
        if !first_tokens(child, &mut expected, &mut significant) {
            break;
        }
    }
    let fresh = &lexed.tokens[index..];
    if fresh.len() < expected.len() {
        return false;
    }
    // Fewer old tokens than the lookahead: the old text ends there, and so must the new.
    if significant < LOOKAHEAD && !(at_end && fresh.len() == expected.len()) {
        return false;
    }
    let arrays_before = lexed.tokens[..index]
        .iter()
        .filter(|t| t.kind == TokenKind::NumArray)
        .count();
    let mut array = arrays_before;
    expected.iter().zip(fresh).all(|(old, new)| {
        let same = old.kind == new.kind && old.len == new.len;
        let info_same = if new.kind == TokenKind::NumArray {
            array += 1;
            lexed.arrays.get(array - 1) == Some(&old.info)
        } else {
            true
        };
        same && info_same
    })
}

/// Collects tokens of `child` in text order until [`LOOKAHEAD`] significant ones are in; false
/// once they are.
fn first_tokens(child: &GreenChild, out: &mut Vec<GreenToken>, significant: &mut usize) -> bool {
    match child {
        GreenChild::Token(t) => {
            out.push(t.clone());
            if !t.kind.is_trivia() {
                *significant += 1;
            }
            *significant < LOOKAHEAD
        }
        GreenChild::Node(n) => n.children.iter().all(|c| first_tokens(c, out, significant)),
    }
}
