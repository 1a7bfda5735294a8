//! What the features of one open document keep between requests: mesh and interpolator hovers
//! and coded-node summaries, each of which can take most of a second to make for a big node.
//! The server owns one per open document and lets it go when the document is closed; each
//! part is bounded ([`HOVER_CAP`], [`SUMMARY_CAP`]).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Duration;

use crate::bounded_cache::BoundedCache;

/// At most this many hovers and bytes of them (a mesh hover may carry a thumbnail).
pub const HOVER_CAP: (usize, usize) = (64, 8 << 20);

/// At most this many coded-node summaries and bytes of them.
pub const SUMMARY_CAP: (usize, usize) = (4096, 1 << 20);

/// A hash of a node's text, and its length.
pub type TextKey = (u64, usize);

#[derive(Debug)]
pub struct DocumentCache {
    /// By a hash of what the hover depends on (see `crate::hover`).
    hovers: Mutex<BoundedCache<u64, String>>,
    /// By the coded node's text, on which alone a summary depends (`None`: it does not decode).
    summaries: Mutex<BoundedCache<TextKey, Option<String>>>,
    /// How long the last diagnostics took to make, in nanoseconds (`u64::MAX`: not yet made).
    last_diagnostics: AtomicU64,
}

impl Default for DocumentCache {
    fn default() -> DocumentCache {
        DocumentCache {
            hovers: Mutex::new(BoundedCache::new(HOVER_CAP.0, HOVER_CAP.1)),
            summaries: Mutex::new(BoundedCache::new(SUMMARY_CAP.0, SUMMARY_CAP.1)),
            last_diagnostics: AtomicU64::new(u64::MAX),
        }
    }
}

impl DocumentCache {
    /// The hover kept under `key`, or the one `make` makes (kept unless it is `None`). The
    /// lock is not held while `make` runs, so other requests are not kept waiting.
    pub fn hover(&self, key: u64, make: impl FnOnce() -> Option<String>) -> Option<String> {
        if let Some(hit) = lock(&self.hovers).get(&key) {
            return Some(hit.clone());
        }
        let made = make()?;
        lock(&self.hovers).insert(key, made.clone(), made.len());
        Some(made)
    }

    /// The summary kept under `key`, or the one `make` makes (kept even when `None`).
    pub fn summary(&self, key: TextKey, make: impl FnOnce() -> Option<String>) -> Option<String> {
        if let Some(hit) = lock(&self.summaries).get(&key) {
            return hit.clone();
        }
        let made = make();
        let bytes = std::mem::size_of::<TextKey>() + made.as_ref().map_or(0, String::len);
        lock(&self.summaries).insert(key, made.clone(), bytes);
        made
    }

    /// How long the last diagnostics of this document took to make (`None` before the first).
    pub fn last_diagnostics(&self) -> Option<Duration> {
        match self.last_diagnostics.load(Ordering::Relaxed) {
            u64::MAX => None,
            nanos => Some(Duration::from_nanos(nanos)),
        }
    }

    /// Notes how long diagnostics just took to make.
    pub fn made_diagnostics(&self, took: Duration) {
        // u64::MAX stays "not yet made".
        let nanos = u64::try_from(took.as_nanos()).map_or(u64::MAX - 1, |n| n.min(u64::MAX - 1));
        self.last_diagnostics.store(nanos, Ordering::Relaxed);
    }

    /// How many hovers and summaries are kept.
    pub fn len(&self) -> (usize, usize) {
        (lock(&self.hovers).len(), lock(&self.summaries).len())
    }

    /// What the kept hovers and summaries weigh.
    pub fn bytes(&self) -> (usize, usize) {
        (lock(&self.hovers).bytes(), lock(&self.summaries).bytes())
    }
}

/// Poisoned only by a panic inside the map's own bookkeeping: the cache is still usable.
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_caps_hold_and_failed_hovers_are_not_kept() {
        let cache = DocumentCache::default();
        for key in 0..HOVER_CAP.0 as u64 * 2 {
            cache.hover(key, || Some("x".repeat(100)));
        }
        for n in 0..SUMMARY_CAP.0 * 2 {
            cache.summary((n as u64, n), || Some("⟨1 key⟩".to_string()));
        }
        assert_eq!(cache.len(), (HOVER_CAP.0, SUMMARY_CAP.0));
        assert_eq!(cache.hover(u64::MAX, || None), None);
        assert_eq!(cache.len().0, HOVER_CAP.0);
        // One hover of nearly the byte cap leaves room for little else.
        let big = HOVER_CAP.1 - 10;
        cache.hover(u64::MAX, || Some("x".repeat(big)));
        assert!(cache.bytes().0 <= HOVER_CAP.1);
        assert_eq!(cache.len().0, 1);
        assert_eq!(cache.hover(u64::MAX, || None).map(|h| h.len()), Some(big));
    }
}
