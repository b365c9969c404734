//! The lookup shape of generated code: a table's rules evaluated 64 at a
//! time as bit sets, one table lookup per chunk of the key.
//!
//! The bits the rules constrain are covered by the fewest chunks of
//! [`CHUNK_BITS`] consecutive key bits ([`chunk_shifts`], a greedy cover
//! from the lowest constrained bit, which is optimal for intervals). For
//! each chunk and each of its 256 values a word holds bit i when rule i
//! admits that value (its constrained bits inside the chunk agree). The
//! rules a window matches are then the AND of one word per chunk, and the
//! first of them is the lowest set bit: first match wins, no match STAY,
//! in a fixed number of loads and no branch on the rules.
//!
//! A key design decision is that the tables are built by a `const fn`
//! ([`Lookup::new`]) from the same (mask, value) rules the chain tests, in
//! the generated code's `static`, so the generated text stays a list of
//! rules and the compiler writes the tables; the emitted C, which has no
//! constant evaluation, carries them as literal data instead.

use crate::guard::guard;
use crate::{CompiledRule, Label, WindowKey, KEY_BITS};

/// The width of a chunk: 256 words per chunk table.
pub const CHUNK_BITS: u32 = 8;

/// The key bits any of `rules` constrains.
pub const fn constrained_bits(rules: &[CompiledRule]) -> u64 {
    let mut union = 0;
    let mut i = 0;
    while i < rules.len() {
        union |= rules[i].mask;
        i += 1;
    }
    union & ((1 << KEY_BITS) - 1)
}

/// How many chunks [`chunk_shifts`] needs for `rules`.
pub const fn chunk_count(rules: &[CompiledRule]) -> usize {
    let mut left = constrained_bits(rules);
    let mut count = 0;
    while left != 0 {
        let start = left.trailing_zeros();
        left &= !(0xff << start);
        count += 1;
    }
    count
}

/// The shifts of the chunks that cover the bits `rules` constrain, lowest
/// first: chunk c is `(key >> shifts[c]) & 0xff`. Panics (at compile time
/// in a `static`) unless `C` is [`chunk_count`].
pub const fn chunk_shifts<const C: usize>(rules: &[CompiledRule]) -> [u32; C] {
    let mut shifts = [0; C];
    let mut left = constrained_bits(rules);
    let mut c = 0;
    while left != 0 {
        let start = left.trailing_zeros();
        assert!(c < C, "more chunks than the lookup was declared with");
        shifts[c] = start;
        left &= !(0xff << start);
        c += 1;
    }
    assert!(c == C, "fewer chunks than the lookup was declared with");
    shifts
}

/// A rule table as chunk tables of rule sets: `W` words of 64 rules,
/// `C` chunks (see the module doc). Built by [`Lookup::new`].
#[derive(Clone, Debug)]
pub struct Lookup<const W: usize, const C: usize> {
    shifts: [u32; C],
    /// `admits[c][v][w]` bit i: rule 64w + i admits value v of chunk c.
    admits: [[[u64; W]; 256]; C],
    /// The rules that exist (a table's last word is partly empty).
    present: [u64; W],
    actions: [[Label; 64]; W],
    /// The rules whose answer passes the guard.
    guarded: [u64; W],
}

impl<const W: usize, const C: usize> Lookup<W, C> {
    /// The lookup of `rules` (table order, at most 64·`W`); bit i of
    /// `guarded[w]` says rule 64w + i's move passes the runtime's guard.
    /// Panics (at compile time in a `static`) when the rules do not fit or
    /// `C` is not [`chunk_count`].
    pub const fn new(rules: &[CompiledRule], guarded: [u64; W]) -> Lookup<W, C> {
        assert!(rules.len() <= 64 * W, "more rules than the lookup's words");
        let shifts = chunk_shifts::<C>(rules);
        let mut admits = [[[0u64; W]; 256]; C];
        let mut present = [0u64; W];
        let mut actions = [[Label::Stay; 64]; W];
        let mut i = 0;
        while i < rules.len() {
            let (w, bit) = (i / 64, i % 64);
            present[w] |= 1 << bit;
            actions[w][bit] = rules[i].action;
            let mut c = 0;
            while c < C {
                let mask = (rules[i].mask >> shifts[c]) & 0xff;
                let value = (rules[i].value >> shifts[c]) & 0xff;
                let mut v = 0;
                while v < 256 {
                    if (v as u64) & mask == value {
                        admits[c][v][w] |= 1 << bit;
                    }
                    v += 1;
                }
                c += 1;
            }
            i += 1;
        }
        let mut w = 0;
        while w < W {
            assert!(guarded[w] & !present[w] == 0, "a guard flag for no rule");
            w += 1;
        }
        Lookup {
            shifts,
            admits,
            present,
            actions,
            guarded,
        }
    }

    /// The index of the first rule that matches `key`, `None` when none
    /// does.
    #[inline]
    pub fn first_match(&self, key: WindowKey) -> Option<usize> {
        let k = key.bits();
        let mut w = 0;
        while w < W {
            let alive = self.alive(k, w);
            if alive != 0 {
                return Some(64 * w + alive.trailing_zeros() as usize);
            }
            w += 1;
        }
        None
    }

    /// The first matching rule's action, STAY when none matches, and STAY
    /// for a guarded rule's move the window cannot prove safe.
    #[inline]
    pub fn decide(&self, key: WindowKey) -> Label {
        let k = key.bits();
        let mut w = 0;
        while w < W {
            let alive = self.alive(k, w);
            if alive != 0 {
                let bit = alive.trailing_zeros() as usize;
                let label = self.actions[w][bit];
                if self.guarded[w] >> bit & 1 != 0 {
                    return guard(key, label);
                }
                return label;
            }
            w += 1;
        }
        Label::Stay
    }

    /// The rules of word `w` that admit every chunk of `k`.
    #[inline(always)]
    fn alive(&self, k: u64, w: usize) -> u64 {
        let mut alive = self.present[w];
        let mut c = 0;
        while c < C {
            alive &= self.admits[c][((k >> self.shifts[c]) & 0xff) as usize][w];
            c += 1;
        }
        alive
    }

    /// The bytes the tables take (what a `static` of this type holds).
    pub const fn table_bytes() -> usize {
        core::mem::size_of::<Self>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Cell, Controller, RuleSet};

    fn rule(cells: &[(usize, Cell)], action: Label) -> CompiledRule {
        let (mut mask, mut value) = (0, 0);
        for &(k, cell) in cells {
            let (m, v) = match cell {
                Cell::Empty => (3, 0),
                Cell::Module => (1, 1),
                Cell::Obstacle => (2, 2),
            };
            mask |= m << (2 * k);
            value |= v << (2 * k);
        }
        CompiledRule {
            mask,
            value,
            action,
        }
    }

    const RULES: [CompiledRule; 4] = [
        CompiledRule {
            mask: 0b11 << 34,
            value: 0,
            action: Label::E,
        },
        CompiledRule {
            mask: 0b01 << 22 | 0b11 << 48,
            value: 0b01 << 22 | 0b10 << 48,
            action: Label::N,
        },
        CompiledRule {
            mask: 0b01 << 2,
            value: 0b01 << 2,
            action: Label::Stay,
        },
        CompiledRule {
            mask: 0,
            value: 0,
            action: Label::S,
        },
    ];
    static LOOKUP: Lookup<1, 4> = Lookup::new(&RULES, [0b1011]);

    /// Valid keys, every cell uniform, from a fixed seed.
    fn keys() -> impl Iterator<Item = WindowKey> {
        let mut state = 7u64;
        let cells = [Cell::Empty, Cell::Module, Cell::Obstacle];
        (0..20_000).map(move |_| {
            WindowKey::from_fn(|_, _| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                cells[(state >> 33) as usize % 3]
            })
        })
    }

    #[test]
    fn chunks_cover_the_constrained_bits_greedily() {
        assert_eq!(chunk_count(&RULES), 4);
        assert_eq!(chunk_shifts::<4>(&RULES), [2, 22, 34, 48]);
        assert_eq!(chunk_count(&[]), 0);
        assert_eq!(chunk_count(&RULES[3..]), 0);
    }

    #[test]
    fn the_lookup_decides_as_the_rule_set() {
        let set = RuleSet::new(&RULES);
        for key in keys() {
            assert_eq!(LOOKUP.first_match(key), set.first_match(key), "{key}");
            assert_eq!(LOOKUP.decide(key), set.decide(key), "{key}");
        }
    }

    #[test]
    fn unguarded_rules_skip_the_guard_and_words_carry_on() {
        // 70 rules that never match, then the rule of the east move: its
        // answer lies in the second word.
        let mut rules = [rule(&[(0, Cell::Module), (0, Cell::Obstacle)], Label::N); 71];
        rules[70] = rule(&[(17, Cell::Empty)], Label::E);
        let lookup: Lookup<2, 2> = Lookup::new(&rules, [0, 0]);
        let guarded: Lookup<2, 2> = Lookup::new(&rules, [0, 1 << 6]);
        let unguarded = RuleSet::unguarded(&rules);
        let set = RuleSet::new(&rules);
        for key in keys() {
            assert_eq!(lookup.decide(key), unguarded.decide(key), "{key}");
            assert_eq!(guarded.decide(key), set.decide(key), "{key}");
        }
        let empty: Lookup<0, 0> = Lookup::new(&[], []);
        assert_eq!(empty.decide(keys().next().unwrap()), Label::Stay);
    }
}
