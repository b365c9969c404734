//! The bit form of a rule's pattern: a cube, the set of windows whose key
//! agrees with `value` on the bits of `mask`. The minimiser grows and
//! covers with cubes, `lrc check` reasons about their window sets, and a
//! `.lr` pattern compiles to one (`rules::Pattern::mask_value`).
//!
//! A key design decision is that a cube is kept in one canonical form,
//! stated here once: a cell whose robot bit is required set keeps only
//! that bit (a module is never an obstacle), likewise for a required
//! obstacle bit, and the centre's bits are never constrained (the centre
//! is always the module itself). Every cube then reads as exactly one
//! symbol per cell of the pattern alphabet (`o . # x + ?`), two cubes that
//! match the same windows have the same (mask, value), and the pair is the
//! one a `.lr` pattern compiles to. Reasoning about window sets (the
//! intersection, containment) needs every bit a set fixes, implied ones
//! included: [`Cube::fixed`] gives that closure, and [`Cube::meet`] and
//! [`Cube::within`] work on it, so they are exact over the windows that
//! can exist (each cell empty, a module or an obstacle).

use crate::runtime::{CompiledRule, Label, CENTRE, KEY_BITS, SIDE};

/// The key bits a rule may constrain: all but the centre's two.
pub const FREE_BITS: u64 = ((1u64 << KEY_BITS) - 1) & !(3u64 << (2 * CENTRE));

/// The robot bit of every cell (bit 2k).
const ROBOT: u64 = 0x5_5555_5555_5555 & ((1 << KEY_BITS) - 1);

/// A set of windows given by the bits it fixes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Cube {
    mask: u64,
    value: u64,
}

impl Cube {
    /// The cube of the windows that agree with `key` on the bits of `mask`,
    /// in canonical form (see the module documentation).
    pub fn new(mask: u64, key: u64) -> Cube {
        let mut mask = mask & FREE_BITS;
        let value = key & mask;
        for k in 0..SIDE * SIDE {
            let robot = 1u64 << (2 * k);
            let obstacle = robot << 1;
            if value & robot != 0 {
                mask &= !obstacle;
            } else if value & obstacle != 0 {
                mask &= !robot;
            }
        }
        Cube {
            mask,
            value: key & mask,
        }
    }

    /// The cube of the windows that agree with `value` on `mask`, or
    /// `None` when there is none (a cell required to be both a module and
    /// an obstacle).
    pub fn try_new(mask: u64, value: u64) -> Option<Cube> {
        let value = value & mask;
        if value & ROBOT & (value >> 1) != 0 {
            return None;
        }
        Some(Cube::new(mask, value))
    }

    /// Every bit this cube's windows agree on (bits of the centre aside):
    /// the mask with the bits it implies, a required module or obstacle
    /// fixing its cell's other bit to 0.
    pub fn fixed(self) -> u64 {
        self.mask | (self.value & ROBOT) << 1 | (self.value >> 1) & ROBOT
    }

    /// The windows in both cubes, `None` when there is none.
    pub fn meet(self, other: Cube) -> Option<Cube> {
        let (a, b) = (self.fixed(), other.fixed());
        if (self.value ^ other.value) & a & b != 0 {
            return None;
        }
        Cube::try_new(a | b, self.value | other.value)
    }

    /// Whether every window of `self` is in `other`.
    pub fn within(self, other: Cube) -> bool {
        let (a, b) = (self.fixed(), other.fixed());
        b & !a == 0 && self.value & b == other.value
    }

    /// The constrained bits.
    pub fn mask(self) -> u64 {
        self.mask
    }

    /// The values the constrained bits must have.
    pub fn value(self) -> u64 {
        self.value
    }

    /// Whether the window with these key bits lies in the cube.
    #[inline]
    pub fn contains(self, key: u64) -> bool {
        key & self.mask == self.value
    }

    /// The number of constrained bits (literals).
    pub fn literals(self) -> u32 {
        self.mask.count_ones()
    }

    /// The number of cells with at least one constrained bit.
    pub fn cells(self) -> u32 {
        cell_mask(self.mask).count_ones()
    }

    /// The pattern symbol of cell k: `o` module, `.` empty, `#` obstacle,
    /// `x` not a module, `+` not an obstacle, `?` any, `@` the centre.
    pub fn symbol(self, k: usize) -> char {
        if k == CENTRE {
            return '@';
        }
        let robot = 1u64 << (2 * k);
        let obstacle = robot << 1;
        match (
            self.mask & robot != 0,
            self.mask & obstacle != 0,
            self.value & robot != 0,
            self.value & obstacle != 0,
        ) {
            (false, false, _, _) => '?',
            (true, _, true, _) => 'o',
            (_, true, _, true) => '#',
            (true, true, false, false) => '.',
            (true, false, false, _) => 'x',
            (false, true, _, false) => '+',
        }
    }

    /// The pattern as five rows, north first, in the `.lr` alphabet.
    pub fn rows(self) -> [String; SIDE] {
        std::array::from_fn(|r| {
            (0..SIDE)
                .map(|c| self.symbol(crate::runtime::WindowKey::cell_index(c, r)))
                .collect()
        })
    }

    /// The smallest cube holding this one and the window `key`.
    pub fn supercube(self, key: u64) -> Cube {
        // Undo the canonical form first, or `o` ∪ `.` would lose its
        // "not an obstacle" and grow to `?`.
        let (mut mask, mut value) = (self.mask, self.value);
        for k in 0..SIDE * SIDE {
            let robot = 1u64 << (2 * k);
            let obstacle = robot << 1;
            if value & (robot | obstacle) != 0 {
                mask |= robot | obstacle;
            }
        }
        value &= mask;
        Cube::new(mask & !((key ^ value) & mask), key)
    }

    /// The rule that does `action` on this cube.
    pub fn rule(self, action: Label) -> CompiledRule {
        CompiledRule {
            mask: self.mask,
            value: self.value,
            action,
        }
    }
}

/// One bit per cell (bit k for cell k) with any constrained bit in `mask`.
pub fn cell_mask(mask: u64) -> u64 {
    let mut cells = 0u64;
    for k in 0..SIDE * SIDE {
        if mask & (3u64 << (2 * k)) != 0 {
            cells |= 1 << k;
        }
    }
    cells
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::{Cell, WindowKey};

    #[test]
    fn canonical_form_reads_as_one_symbol_per_cell() {
        let e = WindowKey::offset_index(1, 0).unwrap();
        let n = WindowKey::offset_index(0, 1).unwrap();
        let s = WindowKey::offset_index(0, -1).unwrap();
        let w = WindowKey::offset_index(-1, 0).unwrap();
        let key = WindowKey::LONE
            .with_cell(n, Cell::Module)
            .with_cell(s, Cell::Obstacle)
            .bits();
        // Constrain every bit of the four edge cells, and the centre.
        let all = [e, n, s, w]
            .iter()
            .fold(3u64 << (2 * CENTRE), |m, &k| m | 3 << (2 * k));
        let cube = Cube::new(all, key);
        assert_eq!(cube.symbol(n), 'o');
        assert_eq!(cube.symbol(s), '#');
        assert_eq!(cube.symbol(e), '.');
        assert_eq!(cube.symbol(CENTRE), '@');
        assert_eq!(cube.literals(), 1 + 1 + 2 + 2, "o and # need one bit each");
        assert_eq!(cube.cells(), 4);
        assert!(cube.contains(key));
        assert!(!cube.contains(WindowKey::LONE.bits()));
        // Only the robot bit of an empty cell: not a module.
        let x = Cube::new(1 << (2 * e), key);
        assert_eq!(x.symbol(e), 'x');
        assert!(x.contains(WindowKey::LONE.with_cell(e, Cell::Obstacle).bits()));
        let plus = Cube::new(2 << (2 * e), key);
        assert_eq!(plus.symbol(e), '+');
        // `o` ∪ `.` is `+`, `o` ∪ `#` is `?`.
        let o = Cube::new(
            3 << (2 * e),
            WindowKey::LONE.with_cell(e, Cell::Module).bits(),
        );
        assert_eq!(o.supercube(WindowKey::LONE.bits()).symbol(e), '+');
        let hash = WindowKey::LONE.with_cell(e, Cell::Obstacle).bits();
        assert_eq!(o.supercube(hash).symbol(e), '?');
        assert_eq!(
            o.supercube(hash).supercube(WindowKey::LONE.bits()).mask(),
            0
        );
        assert_eq!(
            plus.rows(),
            [".....", ".....", "..@+.", ".....", "....."].map(|r| r.replace('.', "?"))
        );
    }

    /// Every cube over two cells (each cell one of the six symbols), as
    /// the windows of those cells it holds (the other cells free).
    fn two_cell_cubes() -> Vec<(Cube, Vec<u64>)> {
        let (e, n) = (
            WindowKey::offset_index(1, 0).unwrap(),
            WindowKey::offset_index(0, 1).unwrap(),
        );
        // (mask, value) per symbol: o . # x + ?
        let symbols = [(1, 1), (3, 0), (2, 2), (1, 0), (2, 0), (0, 0)];
        let windows: Vec<u64> = (0..9u64)
            .map(|w| (w % 3) << (2 * e) | (w / 3) << (2 * n))
            .collect();
        let mut out = Vec::new();
        for &(me, ve) in &symbols {
            for &(mn, vn) in &symbols {
                let mask = me << (2 * e) | mn << (2 * n);
                let cube = Cube::new(mask, ve << (2 * e) | vn << (2 * n));
                let holds = windows.iter().copied().filter(|&w| cube.contains(w)).collect();
                out.push((cube, holds));
            }
        }
        out
    }

    #[test]
    fn meet_and_within_are_exact_on_the_windows_that_exist() {
        let cubes = two_cell_cubes();
        for (a, wa) in &cubes {
            for (b, wb) in &cubes {
                let both: Vec<u64> = wa.iter().copied().filter(|w| wb.contains(w)).collect();
                match a.meet(*b) {
                    None => assert!(both.is_empty(), "{a:?} {b:?}"),
                    Some(m) => {
                        let (_, wm) = cubes.iter().find(|(c, _)| *c == m).expect("canonical");
                        assert_eq!(*wm, both, "{a:?} {b:?}");
                    }
                }
                assert_eq!(a.within(*b), wa.iter().all(|w| wb.contains(w)), "{a:?} {b:?}");
            }
        }
        // A module and an obstacle in one cell: no window.
        assert_eq!(Cube::try_new(3, 3), None);
        assert_eq!(Cube::try_new(3, 1), Some(Cube::new(1, 1)));
    }
}
