//! [`SharedCache`]: the one process-wide cache of the simulator's precomputed tables (FFT plans,
//! fractional-delay kernels, tail-noise banks, tail decay models).
//!
//! Each is a pure function of its key, so sharing it across threads and calls changes no
//! output, only time. Every cache is bounded: a process that sweeps many lengths or rates (a
//! fuzzer, a parameter study) keeps the last `capacity` entries, never an unbounded list.

use std::sync::{Arc, Mutex};

/// A small, bounded, thread-safe map from `K` to shared `V`, for use in a `static`.
///
/// Lookups are linear (capacities are ≤ 32); on a miss the value is built *outside* the lock,
/// so different keys build in parallel (two threads missing the same key may both build it:
/// the values are equal, one is kept). When full, the oldest entry is dropped.
#[derive(Debug)]
pub struct SharedCache<K, V> {
    capacity: usize,
    entries: Mutex<Vec<(K, Arc<V>)>>,
}

impl<K: PartialEq, V> SharedCache<K, V> {
    /// An empty cache that keeps at most `capacity` entries (≥ 1).
    pub const fn new(capacity: usize) -> Self {
        SharedCache {
            capacity: if capacity == 0 { 1 } else { capacity },
            entries: Mutex::new(Vec::new()),
        }
    }

    /// The value for `key`, built by `build` on a miss.
    pub fn get_or_build(&self, key: K, build: impl FnOnce() -> V) -> Arc<V> {
        if let Some(v) = self.get(&key) {
            return v;
        }
        let v = Arc::new(build());
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, old)) = entries.iter().find(|(k, _)| *k == key) {
            return old.clone();
        }
        if entries.len() >= self.capacity {
            entries.remove(0);
        }
        entries.push((key, v.clone()));
        v
    }

    fn get(&self, key: &K) -> Option<Arc<V>> {
        let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        entries
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.clone())
    }

    /// Entries held now.
    pub fn len(&self) -> usize {
        self.entries.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    /// Whether no entry is held.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_share_one_value_and_the_oldest_entry_goes_first() {
        let c: SharedCache<u32, String> = SharedCache::new(2);
        let a = c.get_or_build(1, || "one".into());
        assert!(Arc::ptr_eq(&a, &c.get_or_build(1, || unreachable!())));
        c.get_or_build(2, || "two".into());
        c.get_or_build(3, || "three".into());
        assert_eq!(c.len(), 2);
        // 1 was dropped: built again.
        let mut built = false;
        c.get_or_build(1, || {
            built = true;
            "one".into()
        });
        assert!(built);
        assert_eq!(c.len(), 2);
    }
}
