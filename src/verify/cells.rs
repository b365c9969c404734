//! The fixed-width bit sets a configuration's cells and its stored key are
//! made of: `u128` for robots of at most [`NARROW_MODULES`] modules, the
//! 256-bit [`U256`] for robots of at most [`WIDE_MODULES`].
//!
//! A key design decision is that the width is chosen per start, not once
//! for every search: the search is generic over [`Cells`], so a small robot
//! keeps 16-byte keys and 128-bit operations, and only a robot that needs
//! them pays for 32-byte keys.

use std::fmt::Debug;
use std::hash::Hash;
use std::ops::{BitAnd, BitOr, Not, Shl, Shr};

/// The most modules a start may have for 128-bit cells and keys: a
/// connected robot of n modules has width + height ≤ n + 1, so its box of
/// w · h ≤ 90 cells plus the key's 37 header bits fits 128 bits for n = 18
/// (and the box with its guard column, (w + 1) · h ≤ 100, too).
pub const NARROW_MODULES: usize = 18;

/// The most modules a start may have for 256-bit cells and keys: w · h ≤
/// 15 · 14 = 210 cells plus 37 header bits fit 256 bits for n = 28 (with
/// the guard column, 225); 29 modules may need 15 · 15 = 225 cells, 262
/// bits with the header.
pub const WIDE_MODULES: usize = 28;

/// A fixed-width bit set: what a configuration's cells and its key are.
pub trait Cells:
    Copy
    + Eq
    + Ord
    + Hash
    + Debug
    + Send
    + Sync
    + 'static
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
    + Not<Output = Self>
    + Shl<u32, Output = Self>
    + Shr<u32, Output = Self>
{
    /// The width in bits.
    const BITS: u32;
    const ZERO: Self;
    const ONE: Self;
    /// The most modules a start may have for this width.
    const MODULES: usize;
    /// How a configuration holds the bits (8-byte aligned words, so that a
    /// narrow configuration is 24 bytes, not a `u128`'s 16-aligned 32).
    type Stored: Copy + Eq + Ord + Hash + Debug + Send + Sync;
    fn store(self) -> Self::Stored;
    fn load(stored: Self::Stored) -> Self;
    fn count_ones(self) -> u32;
    fn trailing_zeros(self) -> u32;
    /// The low 64 bits.
    fn low_u64(self) -> u64;
    fn from_u64(v: u64) -> Self;
    /// Bit 0 of every row of `stride` bits (1 ≤ stride ≤ 129).
    fn west_column(stride: u32) -> Self;
    /// The 64-bit words it is made of (what crosses a process boundary).
    const WORDS: usize;
    /// Word `i`, the lowest first.
    fn word(self, i: usize) -> u64;
    /// The value of [`Cells::WORDS`] words, the lowest first.
    fn from_words(words: &[u64]) -> Self;
}

impl Cells for u128 {
    const BITS: u32 = 128;
    const ZERO: Self = 0;
    const ONE: Self = 1;
    const MODULES: usize = NARROW_MODULES;
    type Stored = [u64; 2];
    fn store(self) -> [u64; 2] {
        [self as u64, (self >> 64) as u64]
    }
    fn load(s: [u64; 2]) -> u128 {
        s[0] as u128 | (s[1] as u128) << 64
    }
    fn count_ones(self) -> u32 {
        u128::count_ones(self)
    }
    fn trailing_zeros(self) -> u32 {
        u128::trailing_zeros(self)
    }
    fn low_u64(self) -> u64 {
        self as u64
    }
    fn from_u64(v: u64) -> u128 {
        v as u128
    }
    fn west_column(stride: u32) -> u128 {
        COLUMNS[stride as usize]
    }
    const WORDS: usize = 2;
    fn word(self, i: usize) -> u64 {
        self.store()[i]
    }
    fn from_words(words: &[u64]) -> u128 {
        u128::load([words[0], words[1]])
    }
}

/// `COLUMNS[stride]`: the bits of a 128-bit box's west column.
const COLUMNS: [u128; 130] = {
    let mut t = [0u128; 130];
    let mut stride = 1;
    while stride < 130 {
        let mut b = 0;
        while b < 128 {
            t[stride] |= 1 << b;
            b += stride;
        }
        stride += 1;
    }
    t
};

/// 256 bits as two `u128` halves (`hi` first, so the derived order is the
/// number's).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct U256 {
    hi: u128,
    lo: u128,
}

impl BitAnd for U256 {
    type Output = U256;
    fn bitand(self, o: U256) -> U256 {
        U256 {
            hi: self.hi & o.hi,
            lo: self.lo & o.lo,
        }
    }
}

impl BitOr for U256 {
    type Output = U256;
    fn bitor(self, o: U256) -> U256 {
        U256 {
            hi: self.hi | o.hi,
            lo: self.lo | o.lo,
        }
    }
}

impl Not for U256 {
    type Output = U256;
    fn not(self) -> U256 {
        U256 {
            hi: !self.hi,
            lo: !self.lo,
        }
    }
}

impl Shl<u32> for U256 {
    type Output = U256;
    /// Bits shifted past 255 are lost; a shift of 256 or more gives 0.
    fn shl(self, n: u32) -> U256 {
        match n {
            0 => self,
            1..=127 => U256 {
                hi: self.hi << n | self.lo >> (128 - n),
                lo: self.lo << n,
            },
            128..=255 => U256 {
                hi: self.lo << (n - 128),
                lo: 0,
            },
            _ => U256::default(),
        }
    }
}

impl Shr<u32> for U256 {
    type Output = U256;
    fn shr(self, n: u32) -> U256 {
        match n {
            0 => self,
            1..=127 => U256 {
                hi: self.hi >> n,
                lo: self.lo >> n | self.hi << (128 - n),
            },
            128..=255 => U256 {
                hi: 0,
                lo: self.hi >> (n - 128),
            },
            _ => U256::default(),
        }
    }
}

impl Cells for U256 {
    const BITS: u32 = 256;
    const ZERO: Self = U256 { hi: 0, lo: 0 };
    const ONE: Self = U256 { hi: 0, lo: 1 };
    const MODULES: usize = WIDE_MODULES;
    type Stored = [u64; 4];
    fn store(self) -> [u64; 4] {
        let [a, b] = self.lo.store();
        let [c, d] = self.hi.store();
        [a, b, c, d]
    }
    fn load(s: [u64; 4]) -> U256 {
        U256 {
            lo: u128::load([s[0], s[1]]),
            hi: u128::load([s[2], s[3]]),
        }
    }
    fn count_ones(self) -> u32 {
        self.lo.count_ones() + self.hi.count_ones()
    }
    fn trailing_zeros(self) -> u32 {
        if self.lo != 0 {
            self.lo.trailing_zeros()
        } else {
            128 + self.hi.trailing_zeros()
        }
    }
    fn low_u64(self) -> u64 {
        self.lo as u64
    }
    fn from_u64(v: u64) -> U256 {
        U256 {
            hi: 0,
            lo: v as u128,
        }
    }
    fn west_column(stride: u32) -> U256 {
        // Doubling: the bits at multiples of `stride` below 2^k · stride.
        let mut m = U256::ONE;
        let mut span = stride;
        while span < 256 {
            m = m | m << span;
            span *= 2;
        }
        m
    }
    const WORDS: usize = 4;
    fn word(self, i: usize) -> u64 {
        self.store()[i]
    }
    fn from_words(words: &[u64]) -> U256 {
        U256::load([words[0], words[1], words[2], words[3]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn wide(hi: u128, lo: u128) -> U256 {
        U256 { hi, lo }
    }

    proptest! {
        /// Shifts and masks of the halves agree with shifts of a number
        /// written bit by bit.
        #[test]
        fn shifts_agree_with_bit_lists(hi: u128, lo: u128, n in 0u32..300) {
            let x = wide(hi, lo);
            let bit = |v: U256, i: u32| (v >> i).lo & 1 == 1;
            let l = x << n;
            let r = x >> n;
            for i in 0..256 {
                prop_assert_eq!(bit(l, i), i >= n && bit(x, i - n));
                prop_assert_eq!(bit(r, i), i + n < 256 && bit(x, i + n));
            }
            prop_assert_eq!(x.count_ones(), hi.count_ones() + lo.count_ones());
            prop_assert_eq!(U256::load(x.store()), x);
            if x != U256::ZERO {
                prop_assert!(bit(x, x.trailing_zeros()));
                prop_assert!((0..x.trailing_zeros()).all(|i| !bit(x, i)));
            }
        }
    }

    #[test]
    fn west_columns_are_every_strideth_bit() {
        for stride in 1..=129u32 {
            let narrow = u128::west_column(stride);
            let w = U256::west_column(stride);
            for i in 0..256 {
                let expected = i % stride == 0;
                if i < 128 {
                    assert_eq!(narrow >> i & 1 == 1, expected, "{stride} {i}");
                }
                assert_eq!((w >> i).lo & 1 == 1, expected, "{stride} {i}");
            }
        }
    }
}
