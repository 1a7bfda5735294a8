//! What the names and the check of a top-level statement depend on besides its own text.
//!
//! VRML names are lexical: a USE, a ROUTE or a node type names what a DEF or a PROTO before it
//! declared. So a plain top-level statement (a node or a USE) reads only the header, the
//! statements before it that are not plain (PROTOs, EXTERNPROTOs, ROUTEs, ...), and the DEFs of
//! the plain ones. [`StatementEnv`] folds those, in order, into one key: the identity of each
//! statement that is not plain, and the names and types of the DEFs of each plain one. A plain
//! statement whose own subtree and key are unchanged since the last version has the same
//! names and the same diagnostics, shifted by where it now starts.
//!
//! A statement's identity is its green node's address. Reparsing keeps the green node of a
//! statement outside the edit (`wrl_syntax::reparse`), so an unchanged address means
//! unchanged text; the addresses folded in are pinned ([`StatementEnv::into_pinned`]) so
//! that none can be reused by another node while a key made from it is kept.

use std::hash::Hasher;
use std::sync::Arc;

use wrl_syntax::{GreenNode, NodeKind, SyntaxNode};

/// The hasher of every key kept from one version to the next: foldhash's, since an edit to an
/// avatar folds the names and types of hundreds of DEFs into keys, where SipHash took a tenth
/// of the edit. Keys are 64 bits either way, and only ever compared with this process's own.
pub type KeyHasher = foldhash::quality::FoldHasher<'static>;

/// A fresh [`KeyHasher`], the same in every build.
pub fn key_hasher() -> KeyHasher {
    use std::hash::BuildHasher;
    foldhash::quality::FixedState::default().build_hasher()
}

/// The key of the statements before a point in the file.
pub struct StatementEnv {
    hasher: KeyHasher,
    pinned: Vec<Arc<GreenNode>>,
}

impl StatementEnv {
    /// Before the first statement: nothing is declared yet. `header`: what the header says
    /// that the statements depend on (the dialect and version).
    pub fn new(header: &str) -> StatementEnv {
        let mut env = StatementEnv {
            hasher: key_hasher(),
            pinned: Vec::new(),
        };
        env.exports(std::iter::once(header.to_string()));
        env
    }

    /// Before the first statement of `tree`.
    pub fn for_tree(tree: &wrl_syntax::Tree) -> StatementEnv {
        let (dialect, _) = crate::header::read_header(tree);
        StatementEnv::new(&format!("{dialect:?} {:?}", crate::header::version(tree)))
    }

    /// The key of everything declared so far.
    pub fn key(&self) -> u64 {
        self.hasher.finish()
    }

    /// `stmt` declares something later statements may see.
    pub fn declares(&mut self, stmt: &Arc<GreenNode>) {
        self.hasher.write_usize(address(stmt));
        self.pinned.push(stmt.clone());
    }

    /// A plain statement's DEFs, as later statements see them (a name and a type each): a
    /// statement whose DEFs keep their names and types can change without the statements
    /// after it being walked again. (What of a DEF'd node's content a later check reads
    /// through a USE, that check verifies itself.)
    pub fn exports(&mut self, defs: impl Iterator<Item = impl AsRef<str>>) {
        for d in defs {
            self.hasher.write(d.as_ref().as_bytes());
            self.hasher.write_u8(0xff);
        }
    }

    /// Plain statements' DEFs as [`shown_digest`] folded them: the same key as
    /// [`StatementEnv::exports`] of the words would give for the same words.
    pub fn exports_digests(&mut self, digests: impl Iterator<Item = u64>) {
        for d in digests {
            self.hasher.write_u64(d);
        }
    }

    /// The statements folded in: kept alive as long as keys made from them are.
    pub fn into_pinned(self) -> Vec<Arc<GreenNode>> {
        self.pinned
    }
}

/// What a plain statement shows the statements after it (its DEFs' names and types), folded
/// into one number as `write` writes it, item after item, without a String for each: on an
/// avatar of 554 DEFs, formatting them took a tenth of every edit. Kept with the statement and
/// given to [`StatementEnv::exports_digests`].
pub fn shown_digest(write: impl FnOnce(&mut ShownWriter)) -> u64 {
    let mut w = ShownWriter(key_hasher());
    write(&mut w);
    w.0.finish()
}

/// Writes the items of a [`shown_digest`]: [`ShownWriter::item`] each, or an item in
/// [`ShownWriter::part`]s and then [`ShownWriter::end_item`].
pub struct ShownWriter(KeyHasher);

impl ShownWriter {
    /// One whole item.
    pub fn item(&mut self, args: std::fmt::Arguments<'_>) {
        self.part(args);
        self.end_item();
    }

    /// Part of an item.
    pub fn part(&mut self, args: std::fmt::Arguments<'_>) {
        // Hashing cannot fail (`write_str` below always returns Ok).
        let _ = std::fmt::Write::write_fmt(self, args);
    }

    /// Ends one item, so that `ab` `c` and `a` `bc` differ.
    pub fn end_item(&mut self) {
        self.0.write_u8(0xff);
    }
}

impl std::fmt::Write for ShownWriter {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.0.write(s.as_bytes());
        Ok(())
    }
}

/// What a top-level statement that is not plain shows the statements after it, in words, or
/// `None` when only its identity will do:
/// - a ROUTE, a syntax error or the header: nothing (the header's dialect and version are in
///   the key from the start);
/// - a PROTO or EXTERNPROTO: the names of the PROTOs it declares, and how many DEFs, name
///   spaces and PROTOs its body holds (they take up indices that later ones follow). What an
///   instance reads of a declaration, its check verifies itself;
/// - an X3D statement of tokens only (PROFILE, COMPONENT, META, UNIT, IMPORT, EXPORT): its
///   tokens, whatever the whitespace and comments between and after them. (By identity, a
///   space typed at the start of the line after a META, which becomes that statement's
///   trailing whitespace, made every statement after it checked again: 27 ms an edit on
///   animated/Horten_index.wrl.)
///
/// The counts come from the caller's `protos`, `defs` and `scopes` (the PROTOs, DEFs and name
/// spaces inside the statement).
pub fn shown<'p>(
    stmt: &SyntaxNode<'_>,
    protos: impl FnOnce() -> Vec<(&'p str, bool)>,
    defs: impl FnOnce() -> usize,
    scopes: impl FnOnce() -> usize,
) -> Option<Vec<String>> {
    match stmt.kind() {
        NodeKind::Route | NodeKind::Error | NodeKind::Header => Some(Vec::new()),
        NodeKind::X3dStatement if stmt.child_nodes().next().is_none() => {
            let tokens: Vec<String> = stmt
                .significant_tokens()
                .map(|t| t.text_lossy().into_owned())
                .collect();
            Some(vec![format!("X3D {}", tokens.join(" "))])
        }
        NodeKind::Proto | NodeKind::ExternProto => {
            let mut shown: Vec<String> = protos()
                .into_iter()
                .map(|(name, external)| format!("PROTO {name} {external}"))
                .collect();
            shown.push(format!("{} DEFs, {} scopes", defs(), scopes()));
            Some(shown)
        }
        _ => None,
    }
}

/// `span` moved `by` bytes (a kept result's spans are relative to its statement's start).
pub fn moved(span: (u32, u32), by: i64) -> (u32, u32) {
    ((span.0 as i64 + by) as u32, (span.1 as i64 + by) as u32)
}

/// The top-level statements declaring the PROTOs `read` (indices into `protos`), each once,
/// with their green nodes: what a kept result that met their instances depends on.
pub fn declarations_read(
    root: &SyntaxNode<'_>,
    protos: &[crate::names::ProtoEntry],
    read: &[usize],
) -> Vec<(usize, Arc<GreenNode>)> {
    let mut read = read.to_vec();
    read.sort_unstable();
    read.dedup();
    read.into_iter()
        .filter_map(|p| Some((p, statement_at(root, protos.get(p)?.span)?.green().clone())))
        .collect()
}

/// Whether the declarations [`declarations_read`] gave are the very same nodes now.
pub fn declarations_unchanged(
    root: &SyntaxNode<'_>,
    protos: &[crate::names::ProtoEntry],
    reads: &[(usize, Arc<GreenNode>)],
) -> bool {
    reads.iter().all(|(p, green)| {
        protos
            .get(*p)
            .and_then(|d| statement_at(root, d.span))
            .is_some_and(|n| Arc::ptr_eq(n.green(), green))
    })
}

/// The top-level statement spanning `span` exactly.
fn statement_at<'a>(root: &SyntaxNode<'a>, span: (u32, u32)) -> Option<SyntaxNode<'a>> {
    root.ancestors_at(span.0)
        .into_iter()
        .nth(1)
        .filter(|n| (n.start(), n.end()) == span)
}

/// A node or a USE at the top level: the statements whose results are kept from one version
/// to the next. The rest (the header, PROTOs, ROUTEs, X3D statements, errors) are read anew.
pub fn is_plain(stmt: &SyntaxNode<'_>) -> bool {
    matches!(stmt.kind(), NodeKind::Node | NodeKind::Use)
}

/// Results kept per statement, by the statement's green node and [`StatementEnv`] key, from
/// one version of a document to the next: what a build did not use is dropped at its end.
///
/// A build asks for the statements in text order, and most are those of the last build in the
/// same order, so the entries are kept in that order and looked for just after the last one
/// found; only when that fails does a build index them by key (once).
pub struct Kept<T: ?Sized> {
    /// The last build's entries, in the order it used or made them; one this build used has
    /// been moved into `now` (a move, where a clone and a drop cost four atomic counts a
    /// statement: about a tenth of an edit's check on a file of 3,000 statements).
    last: Vec<Option<KeptEntry<T>>>,
    /// Where in `last` the next statement's entry most likely is.
    cursor: usize,
    /// `last` by address and key, made the first time a build's look-ahead misses.
    by_key: Option<foldhash::HashMap<(usize, u64), usize>>,
    /// This build's entries, in order.
    now: Vec<Option<KeptEntry<T>>>,
    /// The statements the kept keys were made from.
    pinned: Vec<Arc<GreenNode>>,
}

pub(crate) struct KeptEntry<T: ?Sized> {
    pub(crate) address: usize,
    pub(crate) key: u64,
    pub(crate) pinned: Arc<GreenNode>,
    pub(crate) value: Arc<T>,
}

impl<T: ?Sized> Clone for KeptEntry<T> {
    fn clone(&self) -> Self {
        KeptEntry {
            address: self.address,
            key: self.key,
            pinned: self.pinned.clone(),
            value: self.value.clone(),
        }
    }
}

impl<T: ?Sized> Default for Kept<T> {
    fn default() -> Self {
        Kept {
            last: Vec::new(),
            cursor: 0,
            by_key: None,
            now: Vec::new(),
            pinned: Vec::new(),
        }
    }
}

/// How far past the last entry found a build looks before it indexes the entries.
const LOOK_AHEAD: usize = 8;

impl<T: ?Sized> Kept<T> {
    pub fn begin(&mut self) {
        self.now.clear();
        self.cursor = 0;
        self.by_key = None;
    }

    /// Drops what this build did not use; `pinned`: the statements its keys were made from.
    pub fn end(&mut self, pinned: Vec<Arc<GreenNode>>) {
        self.last = std::mem::take(&mut self.now);
        self.by_key = None;
        self.pinned = pinned;
    }

    pub fn get(&mut self, stmt: &Arc<GreenNode>, key: u64) -> Option<Arc<T>> {
        self.get_if(stmt, key, |_| true)
    }

    /// The kept result of `stmt` under `key`, when `holds` says it still holds (a result
    /// that does not is dropped, as if it had not been found). A result serves one lookup a
    /// build: it moves into this build, so asking again in the same build finds nothing.
    pub fn get_if(
        &mut self,
        stmt: &Arc<GreenNode>,
        key: u64,
        holds: impl FnOnce(&T) -> bool,
    ) -> Option<Arc<T>> {
        let found = self.find(address(stmt), key)?;
        let entry = self.last[found].as_ref()?;
        if !holds(&entry.value) {
            return None;
        }
        let entry = self.last[found].take()?;
        let value = entry.value.clone();
        self.now.push(Some(entry));
        Some(value)
    }

    /// Carries the result kept under `address` and `key` into this build without using it
    /// (a result inside one that is used whole); whether there was one.
    pub fn carry(&mut self, address: usize, key: u64) -> bool {
        let Some(entry) = self.take(address, key) else {
            return false;
        };
        self.push(entry);
        true
    }

    /// Where in `last` the entry of `address` and `key` is: just after the last one found,
    /// most of the time.
    fn find(&mut self, address: usize, key: u64) -> Option<usize> {
        let ahead = self.cursor..self.last.len().min(self.cursor + LOOK_AHEAD);
        let found = ahead
            .into_iter()
            .find(|&i| {
                self.last[i]
                    .as_ref()
                    .is_some_and(|e| e.address == address && e.key == key)
            })
            .or_else(|| {
                let last = &self.last;
                let by_key = self.by_key.get_or_insert_with(|| {
                    last.iter()
                        .enumerate()
                        .filter_map(|(i, e)| Some(((e.as_ref()?.address, e.as_ref()?.key), i)))
                        .collect()
                });
                by_key.get(&(address, key)).copied()
            })?;
        self.cursor = found + 1;
        Some(found)
    }

    pub fn keep(&mut self, stmt: &Arc<GreenNode>, key: u64, value: Arc<T>) {
        self.now.push(Some(KeptEntry {
            address: address(stmt),
            key,
            pinned: stmt.clone(),
            value,
        }));
    }

    /// The last build's entry of `address` and `key`, taken out of it (not kept by this build
    /// unless [`Kept::push`] gives it back).
    pub(crate) fn take(&mut self, address: usize, key: u64) -> Option<KeptEntry<T>> {
        let found = self.find(address, key)?;
        self.last[found].take()
    }

    /// Keeps `entry` in this build.
    pub(crate) fn push(&mut self, entry: KeptEntry<T>) {
        self.now.push(Some(entry));
    }

    /// Adds `entries` to those this build may look up, after the last build's.
    pub(crate) fn offer(&mut self, entries: impl IntoIterator<Item = KeptEntry<T>>) {
        self.last.extend(entries.into_iter().map(Some));
        self.by_key = None;
    }

    /// The first entry of the last build not used yet after the last one found, taken out.
    pub(crate) fn take_next(&mut self) -> Option<KeptEntry<T>> {
        let at = (self.cursor..self.last.len()).find(|&i| self.last[i].is_some())?;
        self.cursor = at + 1;
        self.last[at].take()
    }

    /// The first entry of the last build not used yet after the last one found.
    pub(crate) fn peek_next(&self) -> Option<&KeptEntry<T>> {
        self.last.get(self.cursor..)?.iter().flatten().next()
    }

    /// Forgets the last build's entries (none can be looked up any more).
    pub(crate) fn forget(&mut self) {
        self.last.clear();
        self.cursor = 0;
        self.by_key = None;
    }
}

/// What [`Kept`] knows a green node by.
pub fn address(green: &Arc<GreenNode>) -> usize {
    Arc::as_ptr(green) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Green nodes standing for statements (their addresses are what `Kept` keys by).
    fn statements(n: usize) -> Vec<Arc<GreenNode>> {
        (0..n)
            .map(|_| Arc::new(GreenNode::new(NodeKind::Node, Vec::new(), None)))
            .collect()
    }

    #[test]
    fn results_are_found_in_order_past_insertions_and_dropped_when_unused() {
        let old = statements(30);
        let mut kept: Kept<usize> = Kept::default();
        kept.begin();
        for (i, s) in old.iter().enumerate() {
            kept.keep(s, 7, Arc::new(i));
        }
        kept.end(Vec::new());
        // The next version: 20 new statements in front (more than the look-ahead), the old
        // ones after them, the 10th gone.
        kept.begin();
        for s in &statements(20) {
            assert_eq!(kept.get(s, 7), None);
        }
        for (i, s) in old.iter().enumerate().filter(|(i, _)| *i != 10) {
            assert_eq!(kept.get(s, 7).as_deref(), Some(&i), "statement {i}");
            assert_eq!(kept.get(s, 8), None, "another key");
        }
        kept.end(Vec::new());
        kept.begin();
        assert_eq!(
            kept.get(&old[10], 7),
            None,
            "not used by the last build: dropped"
        );
        assert_eq!(kept.get(&old[11], 7).as_deref(), Some(&11));
    }

    #[test]
    fn an_x3d_statement_shows_its_tokens_not_its_whitespace() {
        let shown_of = |text: &str| {
            let tree = wrl_syntax::parse(text.as_bytes().to_vec());
            let stmt = tree
                .root()
                .child_nodes()
                .find(|n| n.kind() == NodeKind::X3dStatement)
                .expect("an X3D statement");
            shown(&stmt, Vec::new, || 0, || 0)
        };
        let meta = shown_of("#X3D V3.0 utf8\nMETA \"title\" \"Horten\"\n\nShape { }\n");
        assert_eq!(meta, Some(vec![r#"X3D META "title" "Horten""#.to_string()]));
        assert_eq!(
            shown_of("#X3D V3.0 utf8\nMETA  \"title\" # why\n \"Horten\"\n \nShape { }\n"),
            meta
        );
        assert_ne!(
            shown_of("#X3D V3.0 utf8\nMETA \"title\" \"Horten 2\"\n\nShape { }\n"),
            meta
        );
    }

    #[test]
    fn a_result_that_no_longer_holds_gives_way_to_the_fresh_one() {
        let s = statements(1).remove(0);
        let mut kept: Kept<&str> = Kept::default();
        kept.begin();
        kept.keep(&s, 1, Arc::new("stale"));
        kept.end(Vec::new());
        kept.begin();
        assert_eq!(kept.get_if(&s, 1, |v| *v != "stale"), None);
        kept.keep(&s, 1, Arc::new("fresh"));
        kept.end(Vec::new());
        kept.begin();
        assert_eq!(kept.get(&s, 1).as_deref(), Some(&"fresh"));
    }
}
