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
//! Two more things ride in the words' free bits, so that a decision costs
//! no branch that follows the window but where the guard must flood: a
//! rule after the table's that matches every key and says STAY (no test
//! for no match), and, for a one-word table with a rule that needs the
//! guard, the robot bits of the 3×3 block around the centre
//! ([`carries_block`]), so that the guard's first test is one table bit.
//!
//! A key design decision is that the tables are built by a `const fn`
//! ([`Lookup::new`]) from the same (mask, value) rules the chain tests, in
//! the generated code's `static`, so the generated text stays a list of
//! rules and the compiler writes the tables; the emitted C, which has no
//! constant evaluation, carries them as literal data instead.

use crate::guard::{block_joins, guard, BLOCK_CELLS};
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

/// Where a lookup that carries the 3×3 block around the centre keeps it:
/// bits 54..62 of its one word, bit j the robot bit of
/// [`BLOCK_CELLS`]`[j]`.
const BLOCK_SHIFT: u32 = 54;

/// Whether a lookup of `rules` rules in `words` words, some of whose moves
/// pass the guard (`guarded`), carries the 3×3 block around the centre in
/// its tables: when it has one word with the 10 high bits free. The chunk
/// tables then hold, beside the rules each value admits, the robot bits of
/// the block's cells that the chunk covers (and ones for the others), so
/// that the AND of the chunks' words is also the block, and the ring's
/// answer to the guard costs one bit of a table and no gathering.
pub const fn carries_block(rules: usize, words: usize, guarded: bool) -> bool {
    guarded && words == 1 && rules <= BLOCK_SHIFT as usize
}

/// The key bits the chunks cover: those any of `rules` constrains, and the
/// robot bits of the block's cells when the lookup carries the block
/// ([`carries_block`]).
pub const fn covered_bits(rules: &[CompiledRule], carries_block: bool) -> u64 {
    let mut bits = constrained_bits(rules);
    if carries_block {
        let mut j = 0;
        while j < BLOCK_CELLS.len() {
            bits |= 1 << (2 * BLOCK_CELLS[j]);
            j += 1;
        }
    }
    bits
}

/// How many chunks [`chunk_shifts`] needs for `rules`, with or without the
/// block ([`carries_block`]).
pub const fn chunk_count(rules: &[CompiledRule], carries_block: bool) -> usize {
    let mut left = covered_bits(rules, carries_block);
    let mut count = 0;
    while left != 0 {
        let start = left.trailing_zeros();
        left &= !(0xff << start);
        count += 1;
    }
    count
}

/// The shifts of the chunks that cover [`covered_bits`], lowest first:
/// chunk c is `(key >> shifts[c]) & 0xff`, and no two overlap. Panics (at
/// compile time in a `static`) unless `C` is [`chunk_count`].
pub const fn chunk_shifts<const C: usize>(rules: &[CompiledRule], carries_block: bool) -> [u32; C] {
    let mut shifts = [0; C];
    let mut left = covered_bits(rules, carries_block);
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
    /// Bit 63 when the last word has it free (fewer than 64·`W` rules): a
    /// rule that matches every key and says STAY, after the table's, so
    /// that `decide` finds a match on every key and never branches on
    /// there being none.
    last_stay: u64,
    /// Whether the tables carry the block ([`carries_block`]).
    carries_block: bool,
}

impl<const W: usize, const C: usize> Lookup<W, C> {
    /// The lookup of `rules` (table order, at most 64·`W`); bit i of
    /// `guarded[w]` says rule 64w + i's move passes the runtime's guard.
    /// Panics (at compile time in a `static`) when the rules do not fit or
    /// `C` is not [`chunk_count`] (of `rules` and [`carries_block`]).
    pub const fn new(rules: &[CompiledRule], guarded: [u64; W]) -> Lookup<W, C> {
        assert!(rules.len() <= 64 * W, "more rules than the lookup's words");
        let mut any_guarded = false;
        let mut w = 0;
        while w < W {
            any_guarded |= guarded[w] != 0;
            w += 1;
        }
        let carries_block = carries_block(rules.len(), W, any_guarded);
        let shifts = chunk_shifts::<C>(rules, carries_block);
        let mut admits = [[[0u64; W]; 256]; C];
        if carries_block {
            // Bit j of the block: the chunk's bit for the cell's robot bit
            // where the chunk covers it, else one.
            let mut c = 0;
            while c < C {
                let mut v = 0;
                while v < 256 {
                    let mut j = 0;
                    while j < BLOCK_CELLS.len() {
                        let at = 2 * BLOCK_CELLS[j] as u32;
                        let covered = at >= shifts[c] && at < shifts[c] + 8;
                        if !covered || (v >> (at - shifts[c])) & 1 != 0 {
                            admits[c][v][0] |= 1 << (BLOCK_SHIFT as usize + j);
                        }
                        j += 1;
                    }
                    v += 1;
                }
                c += 1;
            }
        }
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
        // actions[W - 1][63] is STAY already.
        let last_stay = if rules.len() < 64 * W { 1 << 63 } else { 0 };
        Lookup {
            shifts,
            admits,
            present,
            actions,
            guarded,
            last_stay,
            carries_block,
        }
    }

    /// The index of the first rule that matches `key`, `None` when none
    /// does.
    #[inline]
    pub fn first_match(&self, key: WindowKey) -> Option<usize> {
        let k = key.bits();
        let mut w = 0;
        while w < W {
            let alive = self.alive(k, w) & self.present[w];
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
            let all = self.alive(k, w);
            let stay = if w + 1 == W { self.last_stay } else { 0 };
            let alive = all & self.present[w] | stay;
            if alive != 0 {
                let bit = alive.trailing_zeros() as usize;
                let label = self.actions[w][bit];
                // With the block carried, the guard runs only where the
                // ring does not settle it; the two tests are combined
                // without a branch, which would be mispredicted as often
                // as guarded and unguarded rules alternate.
                let joins = self.carries_block & block_joins((all >> BLOCK_SHIFT) as u32);
                if (self.guarded[w] >> bit & 1 != 0) & !joins {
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
    /// With the block carried, its bits ride along (see [`carries_block`]).
    fn alive(&self, k: u64, w: usize) -> u64 {
        let block = if self.carries_block {
            0x1ff << BLOCK_SHIFT
        } else {
            0
        };
        let mut alive = self.present[w] | block;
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
    static LOOKUP: Lookup<1, 5> = Lookup::new(&RULES, [0b1011]);

    /// Valid keys, every cell uniform, from a fixed seed.
    fn keys() -> impl Iterator<Item = WindowKey> {
        crate::test_keys(7, &[Cell::Empty, Cell::Module, Cell::Obstacle]).take(20_000)
    }

    #[test]
    fn chunks_cover_the_constrained_bits_greedily() {
        assert_eq!(chunk_count(&RULES, false), 4);
        assert_eq!(chunk_shifts::<4>(&RULES, false), [2, 22, 34, 48]);
        assert_eq!(chunk_count(&[], false), 0);
        assert_eq!(chunk_count(&RULES[3..], false), 0);
        // The block's robot bits (12, 14, 16, 22, 24, 26, 32, 34, 36) need
        // one chunk more, at 12; 22 and 32 already start chunks.
        assert_eq!(chunk_shifts::<5>(&RULES, true), [2, 12, 22, 32, 48]);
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
