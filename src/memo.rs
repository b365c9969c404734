//! One memoising controller wrapper: the same decisions as the controller
//! it wraps, each asked of it once.
//!
//! A key design decision is that memoising is a wrapper any pass can put
//! around any [`Controller`] (a trained model costs a kernel sum over its
//! support vectors per decision; enumeration, `eval` and `diff` ask about
//! the same windows again and again), not a cache inside the model: the
//! wrapper holds no state that changes an answer, only a bounded map.

use std::collections::HashMap;
use std::sync::RwLock;

use crate::runtime::{Controller, Label, WindowKey};

/// Remembers the decisions of a costly controller (a trained model: a
/// kernel sum over its support vectors per decision). Controllers are pure
/// functions of the key, so a remembered answer is the answer; windows
/// repeat a lot in episodes (every inner module of a rectangle sees the
/// same one), so most decisions become one hash lookup.
///
/// At most `MEMO_LIMIT` keys are remembered; beyond that, new keys are
/// decided afresh each time, so memory stays bounded.
pub struct Memoized<C> {
    inner: C,
    memo: RwLock<HashMap<u64, Label>>,
}

/// The most keys a [`Memoized`] controller remembers.
pub const MEMO_LIMIT: usize = 1 << 20;

impl<C: Controller> Memoized<C> {
    pub fn new(inner: C) -> Memoized<C> {
        Memoized {
            inner,
            memo: RwLock::new(HashMap::new()),
        }
    }
}

impl<C: Controller> Controller for Memoized<C> {
    fn decide(&self, key: WindowKey) -> Label {
        // A poisoned lock only means another thread panicked mid-insert;
        // the map is still a valid cache, so its contents are used as is.
        let known = self
            .memo
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .get(&key.bits())
            .copied();
        if let Some(label) = known {
            return label;
        }
        let label = self.inner.decide(key);
        let mut memo = self.memo.write().unwrap_or_else(|e| e.into_inner());
        if memo.len() < MEMO_LIMIT {
            memo.insert(key.bits(), label);
        }
        label
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memoized_decisions_are_the_inner_ones_asked_once() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let calls = AtomicUsize::new(0);
        let inner = crate::runtime::FnController(|k: WindowKey| {
            calls.fetch_add(1, Ordering::Relaxed);
            Label::from_index((k.bits() % 9) as u8).unwrap()
        });
        let memo = Memoized::new(&inner);
        let keys = [
            WindowKey::LONE,
            WindowKey::LONE.with_cell(0, crate::runtime::Cell::Module),
        ];
        for _ in 0..3 {
            for k in keys {
                assert_eq!(
                    memo.decide(k),
                    Label::from_index((k.bits() % 9) as u8).unwrap()
                );
            }
        }
        assert_eq!(calls.load(Ordering::Relaxed), 2);
    }
}
