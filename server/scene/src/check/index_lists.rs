//! Index lists (`coordIndex` and its kin) summarized once: what the index checks need, kept
//! across checks of successive versions of a document.
//!
//! Parsing the integers of the index lists is almost all the time a check takes on a
//! mesh-heavy scene. An incremental reparse shares every unchanged field's syntax subtree
//! between versions, so a summary keyed by that subtree stays valid until the field is edited.
//! The key holds the subtree, so its address cannot be reused while the entry lives.
//!
//! A list's summary is kept in chunks of whole faces (about 8 KB of text each). When an edit
//! falls inside a list, [`CheckCache::carry_over`] re-reads only the chunk it touched and shifts
//! the others, so typing inside a 10 MB `coordIndex` costs a chunk, not the list.

use std::sync::{Arc, Mutex};

use wrl_syntax::{numbers, Edit, GreenNode, NodeKind, SyntaxNode, Tree};

use crate::syntax_view::{FieldView, Value};

/// Text per chunk before it ends at the next `-1`.
const CHUNK_TEXT: u32 = 8 * 1024;

/// The base of the face-length fingerprint (odd, so powers never vanish mod 2^64).
const PRINT_BASE: u64 = 0x9e37_79b9_7f4a_7c15;

/// A run of whole faces of a list. Offsets are relative to the field's start, which moves when
/// text before it changes while the subtree stays the same.
#[derive(Clone, Debug, PartialEq)]
struct Chunk {
    start: u32,
    end: u32,
    entries: u32,
    min: i64,
    max: i64,
    faces: u32,
    /// Fingerprint of the face lengths in order, and `PRINT_BASE^faces`, so that chunks combine.
    print: u64,
    power: u64,
    degenerate: u32,
    first_degenerate: Option<u32>,
}

impl Chunk {
    fn shifted(&self, by: i64) -> Chunk {
        let at = |x: u32| (x as i64 + by) as u32;
        Chunk {
            start: at(self.start),
            end: at(self.end),
            first_degenerate: self.first_degenerate.map(at),
            ..self.clone()
        }
    }
}

/// What the index checks need from one list.
#[derive(Debug, PartialEq)]
pub struct IndexList {
    chunks: Vec<Chunk>,
    /// Number of entries, `-1` included.
    pub len: usize,
    pub min: i64,
    pub max: i64,
    /// Faces: the runs between `-1`s (and after the last one, when not empty).
    pub faces: usize,
    /// Fingerprint of the face lengths: two lists with the same face structure have the same.
    pub face_print: u64,
    /// Faces with fewer than 3 distinct entries, and the first entry of the first of them
    /// (relative to the field's start).
    pub degenerate: usize,
    pub first_degenerate: Option<u32>,
}

impl IndexList {
    fn from_chunks(chunks: Vec<Chunk>) -> IndexList {
        let mut list = IndexList {
            len: 0,
            min: i64::MAX,
            max: i64::MIN,
            faces: 0,
            face_print: 0,
            degenerate: 0,
            first_degenerate: None,
            chunks: Vec::new(),
        };
        for c in &chunks {
            list.len += c.entries as usize;
            list.min = list.min.min(c.min);
            list.max = list.max.max(c.max);
            list.faces += c.faces as usize;
            list.face_print = list.face_print.wrapping_mul(c.power).wrapping_add(c.print);
            list.degenerate += c.degenerate as usize;
            if list.first_degenerate.is_none() {
                list.first_degenerate = c.first_degenerate;
            }
        }
        list.chunks = chunks;
        list
    }

    /// The list a field holds, or `None` when its value is not all integers (a type error
    /// reported elsewhere).
    fn read(field: &FieldView<'_>) -> Option<IndexList> {
        let (value_start, text) = value_text(field)?;
        let base = field.0.start();
        let chunks = read_chunks(text, value_start - base, true)?;
        Some(IndexList::from_chunks(chunks))
    }

    /// Whether every entry is `-1` or a valid index below `limit`.
    pub fn in_range(&self, limit: usize) -> bool {
        self.len == 0 || (self.min >= -1 && self.max < limit as i64)
    }
}

/// The numbers of a field's value: where they start in the file, and their text.
fn value_text<'a>(field: &FieldView<'a>) -> Option<(u32, &'a [u8])> {
    match field.value()? {
        Value::NumArray(t) => Some((t.start(), t.text())),
        Value::Sf(n) | Value::Mf(n) => Some((n.start(), n.text())),
        _ => None,
    }
}

/// Reads `text` (which starts at `offset` relative to the field) into chunks of whole faces.
/// With `to_end`, a last face without `-1` is kept; without it, the text must end at a face
/// boundary (`None` otherwise), as a re-read stretch inside a list does.
fn read_chunks(text: &[u8], offset: u32, to_end: bool) -> Option<Vec<Chunk>> {
    let new_chunk = |start: u32| Chunk {
        start,
        end: start,
        entries: 0,
        min: i64::MAX,
        max: i64::MIN,
        faces: 0,
        print: 0,
        power: 1,
        degenerate: 0,
        first_degenerate: None,
    };
    let mut chunks = Vec::new();
    let mut chunk = new_chunk(offset);
    let mut face: Vec<i64> = Vec::new();
    // The first entry of the current face; for an empty face, its `-1`.
    let mut face_start: Option<u32> = None;
    let close = |chunk: &mut Chunk, face: &mut Vec<i64>, at: u32| {
        chunk.faces += 1;
        chunk.print = chunk
            .print
            .wrapping_mul(PRINT_BASE)
            .wrapping_add(face.len() as u64 + 1);
        chunk.power = chunk.power.wrapping_mul(PRINT_BASE);
        if !distinct_at_least_3(face) {
            chunk.degenerate += 1;
            chunk.first_degenerate.get_or_insert(at);
        }
        face.clear();
    };
    for (at, word, v) in numbers::int_words(text) {
        let v = v?;
        let at = offset + at as u32;
        chunk.entries += 1;
        chunk.min = chunk.min.min(v);
        chunk.max = chunk.max.max(v);
        let start = *face_start.get_or_insert(at);
        if v == -1 {
            close(&mut chunk, &mut face, start);
            face_start = None;
            chunk.end = at + word.len() as u32;
            if chunk.end - chunk.start >= CHUNK_TEXT {
                let next = new_chunk(chunk.end);
                chunks.push(std::mem::replace(&mut chunk, next));
            }
        } else {
            face.push(v);
        }
    }
    if let Some(start) = face_start {
        if !to_end {
            return None;
        }
        close(&mut chunk, &mut face, start);
    }
    if to_end {
        chunk.end = offset + text.len() as u32;
    }
    if chunk.entries > 0 || chunks.is_empty() {
        chunks.push(chunk);
    }
    Some(chunks)
}

/// Whether a face has at least 3 distinct entries (triangles and quads without sorting).
fn distinct_at_least_3(face: &mut [i64]) -> bool {
    match *face {
        [] | [_] | [_, _] => false,
        [a, b, c] => a != b && b != c && a != c,
        _ => {
            face.sort_unstable();
            face.windows(2).filter(|w| w[0] != w[1]).count() >= 2
        }
    }
}

/// Calls `f(offset, value)` for every number of a field's value; `None` when one is not an
/// integer or the value is not numbers.
pub fn for_each_int(field: &FieldView<'_>, mut f: impl FnMut(u32, i64)) -> Option<()> {
    let (start, text) = value_text(field)?;
    for (at, word) in numbers::words(text) {
        f(start + at as u32, numbers::parse_int(word)?);
    }
    Some(())
}

/// The face lengths of a list, read afresh (for reporting where two lists differ).
pub fn face_lengths(field: &FieldView<'_>) -> Vec<u32> {
    let mut out = Vec::new();
    let mut n = 0u32;
    let mut any = false;
    for_each_int(field, |_, v| {
        any = true;
        if v == -1 {
            out.push(n);
            n = 0;
        } else {
            n += 1;
        }
    });
    if any && n > 0 {
        out.push(n);
    }
    out
}

struct Entry {
    _pinned: Arc<GreenNode>,
    list: Option<Arc<IndexList>>,
    last_used: u64,
}

#[derive(Default)]
struct Lists {
    generation: u64,
    entries: foldhash::HashMap<usize, Entry>,
}

/// Summaries of index lists kept from one check to the next. Entries that neither the check
/// used nor a live tree holds are dropped at its end.
#[derive(Default)]
pub struct CheckCache {
    lists: Mutex<Lists>,
    pub(super) statements: Mutex<super::statement_cache::Statements>,
    /// Held for a whole check: two checks at once would each drop what the other keeps.
    pub(super) checking: Mutex<()>,
    /// The scene index's statements, kept the same way ([`CheckCache::index`]).
    names: crate::names::IndexCache,
}

impl std::fmt::Debug for CheckCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "CheckCache({} index lists)", self.lock().entries.len())
    }
}

fn key(green: &Arc<GreenNode>) -> usize {
    Arc::as_ptr(green) as usize
}

/// The innermost field whose value holds `offset`.
fn field_at(tree: &Tree, offset: u32) -> Option<SyntaxNode<'_>> {
    tree.root()
        .ancestors_at(offset)
        .into_iter()
        .rev()
        .find(|n| n.kind() == NodeKind::Field)
}

impl CheckCache {
    fn lock(&self) -> std::sync::MutexGuard<'_, Lists> {
        self.lists.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// A cache that keeps the checks and index fragments of nodes from `bytes` long inside
    /// statements (2 KB otherwise), and of runs of about `statements` top-level statements (32
    /// otherwise): for tests, which exercise them on small files.
    pub fn keeping(bytes: usize, statements: usize) -> CheckCache {
        let cache = CheckCache {
            names: crate::names::IndexCache::keeping(bytes as u32, statements),
            ..CheckCache::default()
        };
        cache.statements().node_min = bytes;
        cache.statements().checks = crate::statement_runs::Runs::with_target(statements);
        cache
    }

    /// The scene index of `tree`, built from what the last version's kept.
    pub fn index(&self, tree: &Tree) -> crate::names::Index {
        crate::names::Index::build_kept(tree, &self.names)
    }

    pub(super) fn begin(&self) {
        self.lock().generation += 1;
        self.statements().begin();
    }

    /// `pinned`: the statements the kept statement checks' keys were made from.
    pub(super) fn end(&self, pinned: Vec<Arc<GreenNode>>) {
        // First: the statements' kept checks hold their old subtrees, lists and all.
        self.statements().end(pinned);
        let mut lists = self.lock();
        let now = lists.generation;
        // A list in a statement whose kept check was used is not read, but its tree still
        // holds it (and an edit in it will want its summary): only what no tree holds goes.
        lists
            .entries
            .retain(|_, e| e.last_used == now || Arc::strong_count(&e._pinned) > 1);
    }

    pub(super) fn statements(
        &self,
    ) -> std::sync::MutexGuard<'_, super::statement_cache::Statements> {
        self.statements.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn get(&self, field: &FieldView<'_>) -> Option<Arc<IndexList>> {
        let green = field.0.green();
        {
            let mut lists = self.lock();
            let now = lists.generation;
            if let Some(e) = lists.entries.get_mut(&key(green)) {
                e.last_used = now;
                return e.list.clone();
            }
        }
        let list = IndexList::read(field).map(Arc::new);
        self.insert(green, list.clone());
        list
    }

    fn insert(&self, green: &Arc<GreenNode>, list: Option<Arc<IndexList>>) {
        let mut lists = self.lock();
        let now = lists.generation;
        lists.entries.insert(
            key(green),
            Entry {
                _pinned: green.clone(),
                list,
                last_used: now,
            },
        );
    }

    /// Tells the cache that `new` is `old` after `edit`. When the edit stayed inside a number
    /// list whose summary is cached, the new list's summary is made from the old one by
    /// re-reading only the chunks the edit touched. Returns how many bytes were read.
    pub fn carry_over(&self, old: &Tree, edit: &Edit, new: &Tree) -> Option<usize> {
        let (old_field, new_field) = (
            field_at(old, edit.start as u32)?,
            field_at(new, edit.start as u32)?,
        );
        let delta = edit.new_end as i64 - edit.old_end as i64;
        if old_field.start() != new_field.start()
            || old_field.end() as i64 + delta != new_field.end() as i64
        {
            return None;
        }
        let old_list = {
            let lists = self.lock();
            match lists.entries.get(&key(old_field.green())) {
                Some(Entry {
                    list: Some(list), ..
                }) => list.clone(),
                _ => return None,
            }
        };
        let new_view = FieldView(new_field);
        let (new_value_start, new_text) = value_text(&new_view)?;
        let base = new_field.start();
        // Relative to the field; the edit is inside it, so the field's start did not move.
        let (edit_start, edit_old_end) = (edit.start as u32 - base, edit.old_end as u32 - base);
        let chunks = &old_list.chunks;
        // The first chunk that can see the edit (one that ends where the edit starts can: the
        // edit may extend its last word), and the first one after it that the edit cannot
        // reach (a word boundary stands between).
        let first = chunks.iter().position(|c| c.end >= edit_start)?;
        if chunks[first].start > edit_start {
            // The edit is before the numbers.
            return Some(self.read_whole(&new_view, new_field.green()));
        }
        let value_offset = new_value_start - base;
        let last = chunks.iter().position(|c| c.end > edit_old_end + 1);
        let Some(last) = last.filter(|&l| l + 1 < chunks.len()) else {
            // The edit reaches the list's last chunk (whose end is the list's end): the list
            // is read again from the first chunk the edit touches to its end.
            let from = chunks[first].start;
            let tail = new_text.get(from.checked_sub(value_offset)? as usize..)?;
            let Some(read) = read_chunks(tail, from, true) else {
                return Some(self.read_whole(&new_view, new_field.green()));
            };
            let mut merged = chunks[..first].to_vec();
            merged.extend(read);
            self.insert(
                new_field.green(),
                Some(Arc::new(IndexList::from_chunks(merged))),
            );
            return Some(tail.len());
        };
        let from = chunks[first].start;
        let to = (chunks[last].end as i64 + delta) as u32;
        let stretch = new_text.get(
            from.checked_sub(value_offset)? as usize..to.checked_sub(value_offset)? as usize,
        )?;
        let Some(middle) = read_chunks(stretch, from, false) else {
            return Some(self.read_whole(&new_view, new_field.green()));
        };
        let mut merged = chunks[..first].to_vec();
        merged.extend(middle.into_iter().filter(|c| c.entries > 0));
        merged.extend(chunks[last + 1..].iter().map(|c| c.shifted(delta)));
        self.insert(
            new_field.green(),
            Some(Arc::new(IndexList::from_chunks(merged))),
        );
        Some(stretch.len())
    }

    fn read_whole(&self, field: &FieldView<'_>, green: &Arc<GreenNode>) -> usize {
        self.insert(green, IndexList::read(field).map(Arc::new));
        value_text(field).map_or(0, |(_, t)| t.len())
    }
}

/// Where a check gets its index lists: read afresh, or through a cache.
#[derive(Clone, Copy)]
pub enum ListSource<'c> {
    Fresh,
    Cached(&'c CheckCache),
}

impl ListSource<'_> {
    pub fn list(&self, field: &FieldView<'_>) -> Option<Arc<IndexList>> {
        match self {
            ListSource::Fresh => IndexList::read(field).map(Arc::new),
            ListSource::Cached(cache) => cache.get(field),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The summary of the only coordIndex of `text`.
    fn summary(tree: &Tree) -> IndexList {
        let at = tree
            .text()
            .windows(10)
            .position(|w| w == b"coordIndex")
            .unwrap() as u32;
        let field = field_at(tree, at + 12).unwrap();
        IndexList::read(&FieldView(field)).unwrap()
    }

    fn big_scene() -> Vec<u8> {
        // Face 17,000 (in a late chunk) is degenerate: edits before it must move its position.
        let faces: Vec<String> = (0..20_000)
            .map(|i| {
                if i == 17_000 {
                    "1 1 2 -1".to_string()
                } else {
                    format!("{} {} {} -1", i % 7, (i + 1) % 7, (i + 2) % 7)
                }
            })
            .collect();
        format!(
            "#VRML V2.0 utf8\nShape {{ geometry IndexedFaceSet {{ coordIndex [ {} ] }} }}\n",
            faces.join(" ")
        )
        .into_bytes()
    }

    #[test]
    fn a_carried_over_summary_equals_a_fresh_read() {
        let text = big_scene();
        let tree = wrl_syntax::parse(text.clone());
        assert!(
            summary(&tree).chunks.len() > 5,
            "the list spans several chunks"
        );
        // Edits in the first, a middle and the last chunk, that add and remove faces and
        // indices, make faces degenerate, and touch a chunk boundary.
        let list_start = text.windows(12).position(|w| w == b"coordIndex [").unwrap() + 13;
        let cases: [(usize, usize, &[u8]); 9] = [
            (list_start, list_start, b"9 "),
            (170_000, 170_001, b""),
            (150_000, 150_000, b" -1 "),
            (100_000, 100_010, b" 1 1 1 -1 "),
            (
                list_start + 32 * 1024 - 40,
                list_start + 32 * 1024 + 40,
                b" -1 5 ",
            ),
            (list_start + 64 * 1024 - 3, list_start + 64 * 1024 + 3, b"-"),
            (text.len() - 30, text.len() - 30, b" 8 "),
            (list_start + 5, list_start + 40_000, b" "),
            (120_000, 120_000, b"x"),
        ];
        for (start, end, insert) in cases {
            let cache = CheckCache::default();
            cache.begin();
            let field = field_at(&tree, start as u32).unwrap();
            assert!(cache.get(&FieldView(field)).is_some());
            let (edit, new_text) = Edit::apply(&text, start, end, insert);
            let (new_tree, _) = wrl_syntax::reparse(&tree, &edit, new_text.clone());
            let read = cache
                .carry_over(&tree, &edit, &new_tree)
                .expect("carried over");
            let new_field = field_at(&new_tree, start as u32).unwrap();
            let carried = cache
                .lock()
                .entries
                .get(&key(new_field.green()))
                .map(|e| e.list.clone())
                .expect("an entry for the new list");
            let fresh = IndexList::read(&FieldView(new_field)).map(Arc::new);
            // Inside the list, the last chunk included, a valid edit costs a chunk or two; one
            // that makes a word that is not a number is read whole (it is a type error).
            let in_the_middle = start > list_start + 1000;
            assert!(
                !in_the_middle || fresh.is_none() || read < 70_000,
                "{read} bytes read for {edit:?}"
            );
            let aggregates = |l: &Option<Arc<IndexList>>| {
                l.as_deref().map(|l| {
                    (
                        l.len,
                        l.faces,
                        l.face_print,
                        l.degenerate,
                        l.first_degenerate,
                        l.min,
                        l.max,
                    )
                })
            };
            assert_eq!(aggregates(&carried), aggregates(&fresh), "edit {edit:?}");
        }
    }
}
