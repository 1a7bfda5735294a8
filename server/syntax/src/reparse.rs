//! Incremental reparse: apply an edit by re-parsing the smallest balanced region around it.
//!
//! An edit strictly inside a number array re-counts only the words around the edit; an edit
//! strictly inside a `{...}` or `[...]` re-lexes and re-parses that region alone. When neither
//! works (the edit touches a bracket, or the region no longer balances) the next enclosing
//! region is tried, then the top-level statements around the edit
//! ([`crate::reparse_statements`]), and finally the whole file. The result always equals a full parse.

use std::sync::Arc;

use crate::array_scan::{is_number_byte, scan_number_array, scan_words};
use crate::lexer::Lexed;
use crate::parser::{Entry, Parser};
use crate::text_buffer::TextBuffer;
use crate::token::{ArrayInfo, TokenKind};
use crate::tree::{GreenChild, GreenNode, GreenToken, NodeKind, Tree};

/// A change of bytes: `old[start..old_end]` was replaced, and is `new[start..new_end]` now.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Edit {
    pub start: usize,
    pub old_end: usize,
    pub new_end: usize,
}

impl Edit {
    /// Replaces `old[start..end]` with `insert`, returning the edit and the new text.
    pub fn apply(old: &[u8], start: usize, end: usize, insert: &[u8]) -> (Edit, Vec<u8>) {
        Edit::apply_into(old, start, end, insert, Vec::new())
    }

    /// [`Edit::apply`], writing the new text into `buffer` (cleared first): a caller that keeps
    /// an old version's buffer (see [`crate::Tree::into_text_buffer`]) saves an allocation.
    pub fn apply_into(
        old: &[u8],
        start: usize,
        end: usize,
        insert: &[u8],
        mut buffer: Vec<u8>,
    ) -> (Edit, Vec<u8>) {
        buffer.clear();
        buffer.reserve(old.len() - (end - start) + insert.len());
        buffer.extend_from_slice(&old[..start]);
        buffer.extend_from_slice(insert);
        buffer.extend_from_slice(&old[end..]);
        (
            Edit {
                start,
                old_end: end,
                new_end: start + insert.len(),
            },
            buffer,
        )
    }

    fn delta(&self) -> i64 {
        self.new_end as i64 - self.old_end as i64
    }
}

/// What the reparse had to redo.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum ReparseOutcome {
    /// Only the words of one number array around the edit were re-counted.
    ArrayWords,
    /// One number array was re-scanned whole.
    Array,
    /// One balanced region of this kind was re-parsed.
    Region(NodeKind),
    /// The top-level statements around the edit were re-parsed.
    Statements,
    /// The whole file was parsed again.
    Full,
}

/// Reparses `old` after `edit`; `new_text` is the whole text after the edit.
pub fn reparse(old: &Tree, edit: &Edit, new_text: Vec<u8>) -> (Tree, ReparseOutcome) {
    reparse_buffer(old, edit, TextBuffer::from(new_text))
}

/// [`reparse`] of a new text that may have headroom in front (see [`TextBuffer`]).
pub fn reparse_buffer(old: &Tree, edit: &Edit, new_text: TextBuffer) -> (Tree, ReparseOutcome) {
    // An unclosed string anywhere may take a quote added or removed by this edit as its end.
    let quote = |b: &[u8]| b.contains(&b'"');
    let text = new_text.text();
    let moves_quotes =
        quote(&old.text()[edit.start..edit.old_end]) || quote(&text[edit.start..edit.new_end]);
    if !(old.has_unterminated_string() && moves_quotes) {
        if let Some((root, outcome)) = try_regions(old, edit, text) {
            // A re-parsed region never holds an unclosed string, so the flag carries over.
            return (
                Tree::from_parts(Arc::new(new_text), root, old.has_unterminated_string()),
                outcome,
            );
        }
        if let Some((root, unterminated)) =
            crate::reparse_statements::reparse_statements(old, edit, text)
        {
            return (
                Tree::from_parts(Arc::new(new_text), root, unterminated),
                ReparseOutcome::Statements,
            );
        }
    }
    (crate::parse_buffer(new_text), ReparseOutcome::Full)
}

/// One step of the path from the root down to the edit.
struct Step<'a> {
    node: &'a Arc<GreenNode>,
    offset: usize,
    /// Index of the next step's element among this node's children.
    child: usize,
}

fn try_regions(
    old: &Tree,
    edit: &Edit,
    new_text: &[u8],
) -> Option<(Arc<GreenNode>, ReparseOutcome)> {
    // Walk down to the innermost element containing the edit.
    let mut path: Vec<Step<'_>> = Vec::new();
    let mut node = old.green();
    let mut offset = 0usize;
    let mut token: Option<(&GreenToken, usize, usize)> = None;
    'down: loop {
        let mut at = offset;
        for (i, child) in node.children.iter().enumerate() {
            let end = at + child.len() as usize;
            if at < edit.start && edit.old_end < end {
                path.push(Step {
                    node,
                    offset,
                    child: i,
                });
                match child {
                    GreenChild::Node(n) => {
                        node = n;
                        offset = at;
                        continue 'down;
                    }
                    GreenChild::Token(t) => {
                        token = Some((t, at, i));
                        break 'down;
                    }
                }
            }
            at = end;
        }
        // No single child holds the whole edit: this node is the innermost that does.
        path.push(Step {
            node,
            offset,
            child: usize::MAX,
        });
        break;
    }

    if let Some((tok, at, _)) = token {
        // Only a field's value may hold any count; elsewhere (an empty PROTO interface, an
        // error) the count decides the tree's shape, so the region must be re-parsed.
        let is_value = path
            .last()
            .is_some_and(|s| matches!(s.node.kind, NodeKind::Field | NodeKind::InterfaceDecl));
        if tok.kind == TokenKind::NumArray && is_value {
            if let Some((new_tok, outcome)) = rescan_array(old.text(), tok, at, edit, new_text) {
                let depth = path.len() - 1;
                return Some((splice(&path, depth, GreenChild::Token(new_tok)), outcome));
            }
        }
    }

    // Region candidates are the nodes on the path, innermost first. `path[d].node` is a
    // node containing the edit; its parent is `path[d - 1]`.
    for depth in (1..path.len()).rev() {
        let step = &path[depth];
        let Some(entry) = region_entry(step.node, &path[depth - 1]) else {
            continue;
        };
        if !is_closed(step.node) {
            continue;
        }
        let start = step.offset;
        let end = (start as i64 + step.node.len as i64 + edit.delta()) as usize;
        if edit.start <= start || end > new_text.len() || edit.new_end >= end {
            continue;
        }
        let open = open_delimiters(&path[..depth]);
        let Some(lexed) =
            crate::relex::relex_region(step.node, start, old.text(), edit, new_text, end)
        else {
            continue;
        };
        if let Some(child) = parse_region(&new_text[start..end], &lexed, entry, open) {
            let child = match child {
                GreenChild::Node(n) => GreenChild::Node(reuse_unchanged(n, step.node, start, edit)),
                token => token,
            };
            return Some((
                splice(&path, depth - 1, child),
                ReparseOutcome::Region(step.node.kind),
            ));
        }
    }
    None
}

fn region_entry(node: &GreenNode, parent: &Step<'_>) -> Option<Entry> {
    Some(match node.kind {
        NodeKind::Body => Entry::Body,
        NodeKind::ProtoBody => Entry::ProtoBody,
        NodeKind::MfValue => Entry::MfValue,
        NodeKind::Interface => Entry::Interface {
            values: parent.node.kind != NodeKind::ExternProto,
        },
        _ => return None,
    })
}

/// Whether a region node ends with its own closing bracket (an unclosed one cannot be
/// re-parsed alone).
fn is_closed(node: &GreenNode) -> bool {
    let closer = match node.kind {
        NodeKind::Body | NodeKind::ProtoBody => TokenKind::RBrace,
        _ => TokenKind::RBracket,
    };
    matches!(node.children.last(), Some(GreenChild::Token(t)) if t.kind == closer)
}

/// The brackets the parser has open at a region inside `ancestors`.
fn open_delimiters(ancestors: &[Step<'_>]) -> Vec<TokenKind> {
    ancestors
        .iter()
        .filter_map(|s| match s.node.kind {
            NodeKind::Body | NodeKind::ProtoBody => Some(TokenKind::LBrace),
            NodeKind::MfValue | NodeKind::Interface => Some(TokenKind::LBracket),
            _ => None,
        })
        .collect()
}

fn parse_region(
    text: &[u8],
    lexed: &Lexed,
    entry: Entry,
    open: Vec<TokenKind>,
) -> Option<GreenChild> {
    let toks = &lexed.tokens;
    let last = toks.last()?;
    // The region must still be one closed group, lexed the same way a full lex would.
    if toks.iter().any(|t| t.kind == TokenKind::UnterminatedString) {
        return None;
    }
    if toks.len() == 1 && toks[0].kind == TokenKind::NumArray {
        // `[...]` turned into plain numbers: fine where a value list stood, and where an
        // interface stood only when it is empty.
        let (t, info) = (toks[0], lexed.arrays[0]);
        let ok = match entry {
            Entry::MfValue => true,
            Entry::Interface { .. } => info.count == 0,
            _ => false,
        };
        return ok.then_some(GreenChild::Token(GreenToken {
            kind: t.kind,
            len: t.len,
            info,
        }));
    }
    let closer = match entry {
        Entry::Body | Entry::ProtoBody => TokenKind::RBrace,
        _ => TokenKind::RBracket,
    };
    let opener = if closer == TokenKind::RBrace {
        TokenKind::LBrace
    } else {
        TokenKind::LBracket
    };
    if last.kind != closer || toks[0].kind != opener {
        return None;
    }
    let (mut children, done) = Parser::new(text, lexed, open).run(entry);
    if !done || children.len() != 1 || children[0].len() as usize != text.len() {
        return None;
    }
    // The group must close with its own bracket: one that ran out of region text would have
    // gone on past the region in a full parse.
    match children.pop()? {
        GreenChild::Node(n) if is_closed(&n) => Some(GreenChild::Node(n)),
        _ => None,
    }
}

fn rescan_array(
    old_text: &[u8],
    tok: &GreenToken,
    at: usize,
    edit: &Edit,
    new_text: &[u8],
) -> Option<(GreenToken, ReparseOutcome)> {
    let new_len = (tok.len as i64 + edit.delta()) as usize;
    if let Some(info) = rescan_words(old_text, tok, at, edit, new_text) {
        return Some((
            GreenToken {
                kind: TokenKind::NumArray,
                len: new_len as u32,
                info,
            },
            ReparseOutcome::ArrayWords,
        ));
    }
    let (len, info) = scan_number_array(&new_text[at..])?;
    (len == new_len).then_some((
        GreenToken {
            kind: TokenKind::NumArray,
            len: len as u32,
            info,
        },
        ReparseOutcome::Array,
    ))
}

/// Re-counts only the words that touch the edit. Gives up (for a whole rescan) when comments
/// or brackets make the local view unsafe, or when the array's fraction or bad-word flag may
/// have come from the words replaced alone.
fn rescan_words(
    old_text: &[u8],
    tok: &GreenToken,
    at: usize,
    edit: &Edit,
    new_text: &[u8],
) -> Option<ArrayInfo> {
    if tok.info.has_comment {
        return None;
    }
    let removed = &old_text[edit.start..edit.old_end];
    let inserted = &new_text[edit.start..edit.new_end];
    if inserted
        .iter()
        .chain(removed)
        .any(|&b| matches!(b, b'#' | b'[' | b']'))
    {
        return None;
    }
    let mut ws = edit.start;
    while ws > at + 1 && is_number_byte(old_text[ws - 1]) {
        ws -= 1;
    }
    let token_end = at + tok.len as usize - 1; // the closing bracket
    let mut we = edit.old_end;
    while we < token_end && is_number_byte(old_text[we]) {
        we += 1;
    }
    let (old_count, old_fraction, old_bad) = scan_words(&old_text[ws..we])?;
    let new_we = (we as i64 + edit.delta()) as usize;
    let (new_count, new_fraction, new_bad) = scan_words(&new_text[ws..new_we])?;
    // A flag the old words set may have come from them alone: only when the new words set it
    // again is the array's flag known without the rest (a space typed before a fraction).
    if (old_fraction && !new_fraction) || (old_bad && !new_bad) {
        return None;
    }
    Some(ArrayInfo {
        count: tok.info.count - old_count + new_count,
        has_fraction: tok.info.has_fraction || new_fraction,
        has_comment: false,
        has_bad: tok.info.has_bad || new_bad,
    })
}

/// `new` (re-parsed at `start`) with each child that equals the old one at the same place
/// (before the edit, or after it shifted) taken from `old`: what is keyed by a subtree (the
/// check's summaries of index lists) stays valid for what the edit did not touch.
fn reuse_unchanged(
    new: Arc<GreenNode>,
    old: &GreenNode,
    start: usize,
    edit: &Edit,
) -> Arc<GreenNode> {
    let mut old_at = Vec::with_capacity(old.children.len());
    let mut at = start;
    for c in old.children.iter() {
        old_at.push(at);
        at += c.len() as usize;
    }
    let mut children = new.children.to_vec();
    let mut reused = 0;
    let mut at = start;
    for child in children.iter_mut() {
        let len = child.len() as usize;
        let same_place = if at + len <= edit.start {
            Some(at)
        } else if at >= edit.new_end {
            Some((at as i64 - edit.delta()) as usize)
        } else {
            None
        };
        at += len;
        let Some(place) = same_place else { continue };
        let Ok(i) = old_at.binary_search(&place) else {
            continue;
        };
        if let (GreenChild::Node(o), GreenChild::Node(n)) = (&old.children[i], &*child) {
            if !Arc::ptr_eq(o, n) && o == n {
                *child = GreenChild::Node(o.clone());
                reused += 1;
            }
        }
    }
    if reused == 0 {
        return new;
    }
    Arc::new(GreenNode::new(new.kind, children, new.message.clone()))
}

/// Rebuilds the path from `path[depth]` up to the root with `replacement` in place of the
/// element `path[depth].child`.
fn splice(path: &[Step<'_>], depth: usize, replacement: GreenChild) -> Arc<GreenNode> {
    let mut element = replacement;
    for step in path[..=depth].iter().rev() {
        let mut children: Vec<GreenChild> = step.node.children.to_vec();
        children[step.child] = element;
        let node = GreenNode::new(step.node.kind, children, step.node.message.clone());
        element = GreenChild::Node(Arc::new(node));
    }
    match element {
        GreenChild::Node(n) => n,
        GreenChild::Token(_) => unreachable!("the path starts at the root node"),
    }
}
