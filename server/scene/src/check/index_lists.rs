//! Index lists (`coordIndex` and its kin) summarized once: what the index checks need, kept
//! across checks of successive versions of a document.
//!
//! Parsing the integers of the index lists is almost all the time a check takes on a
//! mesh-heavy scene. An incremental reparse shares every unchanged field's syntax subtree
//! between versions, so a summary keyed by that subtree stays valid until the field is edited.
//! The key holds the subtree, so its address cannot be reused while the entry lives.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use wrl_syntax::{numbers, GreenNode};

use crate::syntax_view::{FieldView, Value};

/// What the index checks need from one list. Offsets are relative to the field's start, which
/// moves when text before it changes while the subtree stays the same.
#[derive(Debug)]
pub struct IndexList {
    /// Number of entries, `-1` included.
    pub len: usize,
    pub min: i64,
    pub max: i64,
    /// Entries per face: the runs between `-1`s (and after the last one, when not empty).
    pub face_lens: Vec<u32>,
    /// Faces with fewer than 3 distinct entries, and the first entry of the first of them.
    pub degenerate: usize,
    pub first_degenerate: Option<u32>,
}

impl IndexList {
    /// The list a field holds, or `None` when its value is not all integers (a type error
    /// reported elsewhere).
    fn read(field: &FieldView<'_>) -> Option<IndexList> {
        let base = field.0.start();
        let mut list = IndexList { len: 0, min: i64::MAX, max: i64::MIN, face_lens: Vec::new(), degenerate: 0, first_degenerate: None };
        let mut face: Vec<i64> = Vec::new();
        // The first entry of the current face; for an empty face, its `-1`.
        let mut face_start: Option<u32> = None;
        let close = |list: &mut IndexList, face: &mut Vec<i64>, at: u32| {
            list.face_lens.push(face.len() as u32);
            face.sort_unstable();
            face.dedup();
            if face.len() < 3 {
                list.degenerate += 1;
                list.first_degenerate.get_or_insert(at);
            }
            face.clear();
        };
        for_each_int(field, |at, v| {
            list.len += 1;
            list.min = list.min.min(v);
            list.max = list.max.max(v);
            let start = *face_start.get_or_insert(at - base);
            if v == -1 {
                close(&mut list, &mut face, start);
                face_start = None;
            } else {
                face.push(v);
            }
        })?;
        if let Some(start) = face_start {
            close(&mut list, &mut face, start);
        }
        Some(list)
    }

    /// Whether every entry is `-1` or a valid index below `limit`.
    pub fn in_range(&self, limit: usize) -> bool {
        self.len == 0 || (self.min >= -1 && self.max < limit as i64)
    }
}

/// Calls `f(offset, value)` for every number of a field's value; `None` when one is not an
/// integer or the value is not numbers.
pub fn for_each_int(field: &FieldView<'_>, mut f: impl FnMut(u32, i64)) -> Option<()> {
    let value = field.value()?;
    let (start, text) = match &value {
        Value::NumArray(t) => (t.start(), t.text()),
        Value::Sf(n) | Value::Mf(n) => (n.start(), n.text()),
        _ => return None,
    };
    for (at, word) in numbers::words(text) {
        f(start + at as u32, numbers::parse_int(word)?);
    }
    Some(())
}

struct Entry {
    _pinned: Arc<GreenNode>,
    list: Option<Arc<IndexList>>,
    last_used: u64,
}

#[derive(Default)]
struct Lists {
    generation: u64,
    entries: HashMap<usize, Entry>,
}

/// Summaries of index lists kept from one check to the next. Entries not used by a check are
/// dropped at its end, so the cache holds only the current version's lists.
#[derive(Default)]
pub struct CheckCache {
    lists: Mutex<Lists>,
}

impl std::fmt::Debug for CheckCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.lists.lock().map(|l| l.entries.len()).unwrap_or(0);
        write!(f, "CheckCache({n} index lists)")
    }
}

impl CheckCache {
    pub(super) fn begin(&self) {
        let mut lists = self.lists.lock().unwrap_or_else(|e| e.into_inner());
        lists.generation += 1;
    }

    pub(super) fn end(&self) {
        let mut lists = self.lists.lock().unwrap_or_else(|e| e.into_inner());
        let now = lists.generation;
        lists.entries.retain(|_, e| e.last_used == now);
    }

    fn get(&self, field: &FieldView<'_>) -> Option<Arc<IndexList>> {
        let green = field.0.green();
        let key = Arc::as_ptr(green) as usize;
        {
            let mut lists = self.lists.lock().unwrap_or_else(|e| e.into_inner());
            let now = lists.generation;
            if let Some(e) = lists.entries.get_mut(&key) {
                e.last_used = now;
                return e.list.clone();
            }
        }
        let list = IndexList::read(field).map(Arc::new);
        let mut lists = self.lists.lock().unwrap_or_else(|e| e.into_inner());
        let now = lists.generation;
        lists.entries.insert(key, Entry { _pinned: green.clone(), list: list.clone(), last_used: now });
        list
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
