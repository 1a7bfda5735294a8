//! A map that holds at most a fixed number of entries and bytes, letting go of the least
//! recently used entries first.

use std::collections::{BTreeMap, HashMap};
use std::hash::Hash;

#[derive(Debug)]
pub struct BoundedCache<K, V> {
    entries: HashMap<K, Entry<V>>,
    /// The keys by when they were last used, oldest first.
    by_use: BTreeMap<u64, K>,
    clock: u64,
    bytes: usize,
    max_entries: usize,
    max_bytes: usize,
}

#[derive(Debug)]
struct Entry<V> {
    value: V,
    used: u64,
    bytes: usize,
}

impl<K: Hash + Eq + Clone, V> BoundedCache<K, V> {
    pub fn new(max_entries: usize, max_bytes: usize) -> BoundedCache<K, V> {
        BoundedCache {
            entries: HashMap::new(),
            by_use: BTreeMap::new(),
            clock: 0,
            bytes: 0,
            max_entries,
            max_bytes,
        }
    }

    /// The value of `key`, which counts as used now.
    pub fn get(&mut self, key: &K) -> Option<&V> {
        let tick = self.tick();
        let entry = self.entries.get_mut(key)?;
        self.by_use.remove(&entry.used);
        entry.used = tick;
        self.by_use.insert(tick, key.clone());
        Some(&entry.value)
    }

    /// Keeps `value`, which weighs `bytes`, under `key`, dropping the least recently used
    /// entries until both caps hold. A value heavier than the byte cap alone is not kept.
    pub fn insert(&mut self, key: K, value: V, bytes: usize) {
        self.remove(&key);
        if bytes > self.max_bytes || self.max_entries == 0 {
            return;
        }
        while self.entries.len() >= self.max_entries || self.bytes + bytes > self.max_bytes {
            let Some((_, oldest)) = self.by_use.pop_first() else {
                break;
            };
            if let Some(gone) = self.entries.remove(&oldest) {
                self.bytes -= gone.bytes;
            }
        }
        let used = self.tick();
        self.by_use.insert(used, key.clone());
        self.bytes += bytes;
        self.entries.insert(key, Entry { value, used, bytes });
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// What the kept values weigh together.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    fn remove(&mut self, key: &K) {
        if let Some(gone) = self.entries.remove(key) {
            self.by_use.remove(&gone.used);
            self.bytes -= gone.bytes;
        }
    }

    fn tick(&mut self) -> u64 {
        self.clock += 1;
        self.clock
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_entry_cap_lets_go_of_the_least_recently_used() {
        let mut cache = BoundedCache::new(2, 100);
        cache.insert("a", 1, 1);
        cache.insert("b", 2, 1);
        assert_eq!(cache.get(&"a"), Some(&1));
        cache.insert("c", 3, 1);
        assert_eq!(cache.len(), 2);
        assert_eq!(cache.get(&"b"), None, "b was used least recently");
        assert_eq!(cache.get(&"a"), Some(&1));
        assert_eq!(cache.get(&"c"), Some(&3));
    }

    #[test]
    fn the_byte_cap_holds() {
        let mut cache = BoundedCache::new(100, 10);
        for i in 0..20 {
            cache.insert(i, i, 3);
            assert!(cache.bytes() <= 10, "{} bytes", cache.bytes());
        }
        assert_eq!(cache.len(), 3);
        assert_eq!(cache.get(&19), Some(&19));
        cache.insert(99, 99, 11);
        assert_eq!(cache.get(&99), None, "heavier than the cap alone");
        cache.insert(19, 0, 1);
        assert_eq!(cache.get(&19), Some(&0));
        assert_eq!(cache.bytes(), 7, "replaced, not added");
    }
}
