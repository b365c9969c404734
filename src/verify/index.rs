//! The index of a search's stored states (which number a key has), and
//! the hashing of keys and windows.
//!
//! A key design decision is one `u64` a slot, the state's number and the
//! high 32 bits of its key's hash (the tag), in buckets of eight slots (one
//! cache line) probed bucket after bucket, the first bucket chosen by the
//! tag's high bits. A key that is not stored is told from the slots of its
//! bucket by the tag alone, so its lookup reads one cache line; a stored
//! key reads that line and the key itself (from the caller's list, where
//! the key is stored once). The bucket a hash probes is known before
//! anything is compared, so the search looks keys up in batches
//! ([`StateIndex::touch`], then [`StateIndex::candidate`], then
//! [`StateIndex::find`]): the loads of a batch are independent and overlap,
//! and the search waits on memory about once a batch rather than once a
//! key. And since a slot's bucket follows from its tag, the table grows
//! without reading a key: the old slots are walked in order and land in
//! the new table in nearly the same order, a streaming copy. hashbrown's
//! table, which this replaces, keeps control bytes and slots in two places
//! (two misses a lookup, three for a stored key), cannot be asked where a
//! hash will probe, and rehashes every key when it grows.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hash, Hasher};

/// A multiply-rotate hasher with splitmix64's finaliser: the keys are
/// fixed-size bit patterns (configurations, window keys) that no adversary
/// chooses, so SipHash's strength buys nothing here, but their low bits
/// (a window's north-west corner, a box's first row) are nearly constant,
/// so every bit is mixed into every other before the table picks a bucket.
#[derive(Default, Clone, Copy)]
pub struct QuickHasher(u64);

impl Hasher for QuickHasher {
    fn finish(&self) -> u64 {
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut v = [0u8; 8];
            v[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(v));
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    fn write_u128(&mut self, v: u128) {
        self.write_u64(v as u64);
        self.write_u64((v >> 64) as u64);
    }
    fn write_i16(&mut self, v: i16) {
        self.write_u64(v as u64);
    }
    fn write_u8(&mut self, v: u8) {
        self.write_u64(v as u64);
    }
}

pub type QuickMap<K, V> = HashMap<K, V, BuildHasherDefault<QuickHasher>>;

/// The hash of a key: splitmix64's finaliser over both halves (see
/// [`QuickHasher`]).
pub(super) fn hash_key<B: Hash>(key: B) -> u64 {
    let mut h = QuickHasher::default();
    key.hash(&mut h);
    h.finish()
}

/// A slot: `number + 1` in the low 32 bits (0 is free), the tag above.
const FREE: u64 = 0;

/// Slots per bucket: a 64-byte cache line.
const BUCKET: usize = 8;

/// At most this share of the slots is used (3/4) before the table doubles:
/// with buckets of eight, a lookup then seldom needs a second line.
const LOAD_NUMERATOR: usize = 3;
const LOAD_DENOMINATOR: usize = 4;

const TAG: u64 = !0xffff_ffff;

#[derive(Clone, Debug)]
pub struct StateIndex {
    /// A power of two of slots, at least two buckets.
    slots: Vec<u64>,
    /// log2 of the slot count.
    bits: u32,
    len: usize,
}

impl Default for StateIndex {
    fn default() -> Self {
        StateIndex::new()
    }
}

impl StateIndex {
    pub fn new() -> StateIndex {
        StateIndex::with_slots(2 * BUCKET)
    }

    fn with_slots(slots: usize) -> StateIndex {
        StateIndex {
            slots: vec![FREE; slots],
            bits: slots.trailing_zeros(),
            len: 0,
        }
    }

    /// States it holds before it has to grow.
    pub fn capacity(&self) -> usize {
        self.slots.len() / LOAD_DENOMINATOR * LOAD_NUMERATOR
    }

    /// The bytes of its slots.
    pub fn allocation_size(&self) -> usize {
        self.slots.len() * 8
    }

    /// The bytes it may hold, counted high, once `add` more states are
    /// inserted: while it grows, the old slots and the new at once.
    pub fn bytes_after(&self, add: usize) -> u64 {
        let bytes = self.allocation_size() as u64;
        if self.len + add > self.capacity() {
            bytes + 8 * Self::slots_for(self.len + add) as u64
        } else {
            bytes
        }
    }

    fn slots_for(states: usize) -> usize {
        (states * LOAD_DENOMINATOR)
            .div_ceil(LOAD_NUMERATOR)
            .next_power_of_two()
            .max(2 * BUCKET)
    }

    /// The first slot of the bucket a tag (the hash's high 32 bits, in
    /// place) probes first: the tag's high bits (all of them and zeros
    /// below, past 2^32 slots), so that it follows from a slot alone.
    #[inline]
    fn start(&self, tagged: u64) -> usize {
        let home = if self.bits <= 32 {
            tagged >> (64 - self.bits)
        } else {
            (tagged >> 32) << (self.bits - 32)
        };
        home as usize & !(BUCKET - 1)
    }

    /// The first slot of `hash`'s bucket, loaded: called over a batch of
    /// hashes before any of them is looked up, so the batch's cache misses
    /// overlap (the value itself is of no use; the line it brings is).
    #[inline]
    pub fn touch(&self, hash: u64) -> u64 {
        self.slots[self.start(hash & TAG)]
    }

    /// The first number whose slot carries `hash`'s tag, if any: the one
    /// key a lookup of `hash` will most likely compare, which a batch loads
    /// before it compares any.
    #[inline]
    pub fn candidate(&self, hash: u64) -> Option<u32> {
        self.find(hash, |_| true)
    }

    /// The number of the key hashed to `hash` for which `is_key(number)`
    /// holds, if it is stored.
    #[inline]
    pub fn find(&self, hash: u64, is_key: impl FnMut(u32) -> bool) -> Option<u32> {
        self.probe(hash & TAG, is_key).ok()
    }

    /// The number `is_key` accepts among the slots carrying `tag` (`Ok`),
    /// else the free slot that ends the probe (`Err`).
    #[inline]
    fn probe(&self, tag: u64, mut is_key: impl FnMut(u32) -> bool) -> Result<u32, usize> {
        let mask = self.slots.len() - 1;
        let mut i = self.start(tag);
        loop {
            let s = self.slots[i];
            if s == FREE {
                return Err(i);
            }
            if s & TAG == tag {
                let number = (s as u32).wrapping_sub(1);
                if is_key(number) {
                    return Ok(number);
                }
            }
            i = (i + 1) & mask;
        }
    }

    /// The number of the key hashed to `hash` if `is_key` finds it stored
    /// (`Ok`), else stores it as the next number, the count stored so far
    /// (`Err` with that number). There must be room ([`StateIndex::reserve`]).
    #[inline]
    pub fn find_or_insert(&mut self, hash: u64, is_key: impl FnMut(u32) -> bool) -> Result<u32, u32> {
        debug_assert!(self.len < self.capacity(), "reserve before inserting");
        let tag = hash & TAG;
        let free = match self.probe(tag, is_key) {
            Ok(stored) => return Ok(stored),
            Err(free) => free,
        };
        let number = self.len as u32;
        self.slots[free] = tag | (number as u64 + 1);
        self.len += 1;
        Err(number)
    }

    /// Stores a key known not to be stored as the next number, growing if
    /// needed.
    pub fn insert_new(&mut self, hash: u64) -> u32 {
        self.reserve(1);
        match self.find_or_insert(hash, |_| false) {
            Err(n) => n,
            Ok(_) => unreachable!("no key compares equal"),
        }
    }

    /// Room for `add` more states without growing in between. Growing
    /// walks the old slots in order and puts each where its tag says in
    /// the new table: no key is read.
    pub fn reserve(&mut self, add: usize) {
        if self.len + add <= self.capacity() {
            return;
        }
        let mut grown = StateIndex::with_slots(Self::slots_for(self.len + add));
        for &s in self.slots.iter().filter(|&&s| s != FREE) {
            let free = grown.probe(s & TAG, |_| false).unwrap_err();
            grown.slots[free] = s;
        }
        grown.len = self.len;
        *self = grown;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn hash(k: u64) -> u64 {
        hash_key(k as u128)
    }

    #[test]
    fn grows_and_finds_every_key() {
        let keys: Vec<u64> = (0..10_000u64).map(|k| k * 7919 % 100_003).collect();
        let mut index = StateIndex::new();
        for (n, &k) in keys.iter().enumerate() {
            assert_eq!(index.find(hash(k), |m| keys[m as usize] == k), None);
            let stored = index.insert_new(hash(k));
            assert_eq!(stored, n as u32);
        }
        assert_eq!(index.len, keys.len());
        assert!(index.capacity() >= keys.len() && index.allocation_size() <= 8 * 4 * keys.len());
        for (n, &k) in keys.iter().enumerate() {
            assert_eq!(index.find(hash(k), |m| keys[m as usize] == k), Some(n as u32));
            let c = index.candidate(hash(k)).expect("a stored key has a candidate");
            assert!((c as usize) < keys.len());
        }
        assert_eq!(index.find(hash(100_004), |m| keys[m as usize] == 100_004), None);
    }

    #[test]
    fn bytes_after_counts_both_tables_while_growing() {
        let mut index = StateIndex::new();
        let room = index.capacity();
        assert_eq!(index.bytes_after(room), index.allocation_size() as u64);
        let before = index.allocation_size() as u64;
        let counted = index.bytes_after(room + 1);
        index.reserve(room + 1);
        assert_eq!(counted, before + index.allocation_size() as u64);
    }

    proptest! {
        /// Whatever the hashes (colliding ones included), each key is found
        /// under its own number, and only stored keys are found.
        #[test]
        fn agrees_with_a_map(keys in proptest::collection::vec(0u64..500, 0..400), narrow: bool) {
            // Narrow hashes collide in their tags and buckets on purpose.
            let h = |k: u64| if narrow { ((k % 7) << 61) | (k % 3) } else { hash(k) };
            let mut index = StateIndex::new();
            let mut stored: Vec<u64> = Vec::new();
            let mut map = std::collections::HashMap::new();
            for &k in &keys {
                index.reserve(1);
                let got = index.find_or_insert(h(k), |m| stored[m as usize] == k);
                match map.get(&k) {
                    Some(&n) => prop_assert_eq!(got, Ok(n)),
                    None => {
                        prop_assert_eq!(got, Err(stored.len() as u32));
                        map.insert(k, stored.len() as u32);
                        stored.push(k);
                    }
                }
            }
            for k in 0..500u64 {
                prop_assert_eq!(index.find(h(k), |m| stored[m as usize] == k), map.get(&k).copied());
            }
        }
    }
}
