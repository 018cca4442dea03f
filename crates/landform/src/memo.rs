//! A bounded memo of values made once: the first thread to ask for a key makes its value while
//! others asking for the same key wait for it, and the oldest keys go first when it is full.
//! What a memo holds never changes a result: it only saves making a value again.

use std::collections::{HashMap, VecDeque};
use std::hash::Hash;
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

/// The values, each made once, and the keys in the order they came.
type Slots<K, V> = (HashMap<K, Arc<OnceLock<V>>>, VecDeque<K>);

/// Values by key, at most `capacity` of them (first in, first out), each made once.
#[derive(Debug)]
pub struct Memo<K, V> {
    capacity: usize,
    slots: Mutex<Option<Slots<K, V>>>,
}

impl<K: Hash + Eq + Clone, V: Clone> Memo<K, V> {
    /// An empty memo of at most `capacity` values (usable in a `static`).
    #[must_use]
    pub const fn new(capacity: usize) -> Self {
        Self {
            capacity,
            slots: Mutex::new(None),
        }
    }

    /// The value of `key`, made by `make` if nobody has (`make` runs on the calling thread,
    /// outside the memo's lock; others asking for `key` meanwhile wait for it).
    pub fn get_or_make(&self, key: K, make: impl FnOnce() -> V) -> V {
        let slot = {
            let mut guard = self.slots.lock().unwrap_or_else(PoisonError::into_inner);
            let (map, order) = guard.get_or_insert_with(Default::default);
            if let Some(s) = map.get(&key) {
                s.clone()
            } else {
                if order.len() >= self.capacity {
                    if let Some(old) = order.pop_front() {
                        map.remove(&old);
                    }
                }
                let s: Arc<OnceLock<V>> = Arc::default();
                map.insert(key.clone(), s.clone());
                order.push_back(key);
                s
            }
        };
        slot.get_or_init(make).clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_is_made_once_and_the_oldest_goes_first() {
        let memo = Memo::new(2);
        let made = std::sync::atomic::AtomicUsize::new(0);
        let make = |v: u32| {
            made.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            v
        };
        assert_eq!(memo.get_or_make(1, || make(10)), 10);
        assert_eq!(memo.get_or_make(1, || make(99)), 10);
        assert_eq!(memo.get_or_make(2, || make(20)), 20);
        assert_eq!(made.load(std::sync::atomic::Ordering::Relaxed), 2);
        // A third key pushes the first out: it is made again.
        assert_eq!(memo.get_or_make(3, || make(30)), 30);
        assert_eq!(memo.get_or_make(1, || make(11)), 11);
        assert_eq!(memo.get_or_make(3, || make(0)), 30);
    }
}
