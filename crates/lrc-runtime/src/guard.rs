//! The guard: a move fires only where the window proves that the rest of the
//! robot stays connected.
//!
//! Connectivity is global, so no window can prove that a move disconnects
//! the robot, but a window can prove the opposite. Every path of modules
//! through the mover enters and leaves it by its edge neighbours; when those
//! neighbours are joined to each other by modules inside the window without
//! the mover, any such path can go round it, so the other modules stay one
//! group whatever lies outside the window. [`proves_connected`] decides
//! exactly that, and [`guard`] turns a move into STAY where it fails.
//!
//! A key design decision is to guard in the runtime rather than only in the
//! patterns: every table lrc writes, interprets or emits then keeps the
//! robot connected in every world, windows no episode ever reached
//! included, at the cost of one table bit for each decided move (STAY
//! costs nothing), and a flood fill over 24 bits where the mover's ring
//! does not settle it. A table opts out only by saying so in its header
//! (`meta unguarded`).
//!
//! The flood is written for a processor that guesses branches: it takes
//! several steps between tests, since a test per step is a branch that
//! follows the window and is mispredicted as often as windows differ,
//! which costs more than the steps it saves.
//!
//! This is the criterion of `lrc check`'s hazards (a petgraph search there);
//! the two are compared on random windows by the `lrc` tests.

use crate::{Controller, Label, WindowKey, CENTRE};

/// The 25 cells' robot bits, one bit per cell k = 5c + r.
#[inline]
const fn modules(key: WindowKey) -> u32 {
    // Gather the even bits of the 50-bit key into the low 25 bits.
    let mut x = key.bits() & 0x5555_5555_5555_5555;
    x = (x | (x >> 1)) & 0x3333_3333_3333_3333;
    x = (x | (x >> 2)) & 0x0f0f_0f0f_0f0f_0f0f;
    x = (x | (x >> 4)) & 0x00ff_00ff_00ff_00ff;
    x = (x | (x >> 8)) & 0x0000_ffff_0000_ffff;
    x = (x | (x >> 16)) & 0x0000_0000_ffff_ffff;
    x as u32
}

/// Cells of row 0 (north) and row 4 (south), and all 25 cells.
const ROW0: u32 = 0b00001_00001_00001_00001_00001;
const ROW4: u32 = ROW0 << 4;
const ALL: u32 = (1 << 25) - 1;
/// The mover's four edge neighbours: N (k = 11), S (13), W (7), E (17).
const EDGE: u32 = 1 << (CENTRE - 1) | 1 << (CENTRE + 1) | 1 << (CENTRE - 5) | 1 << (CENTRE + 5);

/// The cells 4-adjacent to `x`'s, inside the window.
#[inline]
const fn spread(x: u32) -> u32 {
    // k - 1 is north and k + 1 south within a column; a shift that crosses
    // a column's end lands on the other end's row and is dropped.
    (x | ((x >> 1) & !ROW4) | ((x << 1) & !ROW0) | (x >> 5) | (x << 5)) & ALL
}

/// The ring's cells clockwise from north, as cell indices k = 5c + r: N,
/// NE, E, SE, S, SW, W, NW. Consecutive ones (and NW, N) share an edge.
#[cfg(test)]
const RING: [usize; 8] = [11, 16, 17, 18, 13, 8, 7, 6];

/// For each ring of 8 bits: whether its edge neighbours (bits 0, 2, 4, 6)
/// all lie in one run of present cells around the cycle (trivially, when
/// there are at most one).
const RING_JOINS: [u32; 8] = ring_table();

/// Whether the occupied edge neighbours of a ring (bit i: `RING[i]`, in
/// the order N, NE, E, SE, S, SW, W, NW, holds a module) lie in one run of
/// occupied ring cells, so that the ring alone joins them: the shortcut of
/// [`proves_connected`], and of the simulator's connectivity test.
#[inline]
pub const fn ring_joins(ring: u8) -> bool {
    RING_JOINS[(ring >> 5) as usize] & (1 << (ring & 31)) != 0
}

const fn ring_table() -> [u32; 8] {
    let mut table = [0u32; 8];
    let mut ring = 0u32;
    while ring < 256 {
        let edges = ring & 0b0101_0101;
        let joined = if edges.count_ones() <= 1 {
            true
        } else {
            // Walk the cycle from each present edge neighbour to collect its
            // run; the edges are joined when one run holds them all.
            let start = edges.trailing_zeros();
            let mut run = 1u32 << start;
            let mut i = (start + 1) % 8;
            while ring & (1 << i) != 0 && run & (1 << i) == 0 {
                run |= 1 << i;
                i = (i + 1) % 8;
            }
            let mut i = (start + 7) % 8;
            while ring & (1 << i) != 0 && run & (1 << i) == 0 {
                run |= 1 << i;
                i = (i + 7) % 8;
            }
            run & edges == edges
        };
        if joined {
            table[(ring >> 5) as usize] |= 1 << (ring & 31);
        }
        ring += 1;
    }
    table
}

/// The 3×3 block around the centre as 9 bits, bit 3c + r for the cell of
/// column c + 1 and row r + 1 (the centre, bit 4, is clear in `others`):
/// three shifts of `others`' consecutive column bits, no per-cell work.
#[inline]
const fn block(others: u32) -> u32 {
    (others >> 6) & 0o7 | (others >> 8) & 0o70 | (others >> 10) & 0o700
}

/// The block bit (see [`block`]) of each ring cell, clockwise from north:
/// N, NE, E, SE, S, SW, W, NW.
const BLOCK_OF_RING: [u32; 8] = [3, 6, 7, 8, 5, 2, 1, 0];

/// The cell index k = 5c + r of each bit of a block (the centre's, bit 4,
/// included): what a lookup that carries the block reads.
pub const BLOCK_CELLS: [usize; 9] = [6, 7, 8, 11, 12, 13, 16, 17, 18];

/// Whether the ring of a 9-bit block (bit 3c + r: the cell of column
/// c + 1 and row r + 1 of the window, bit 4 the centre and ignored) joins
/// the mover's edge neighbours, so that [`proves_connected`] holds: at
/// most one of them is a module, or one run of ring cells holds them all.
/// The lookup shape reads the block off its tables and calls this first.
#[inline]
pub const fn block_joins(block: u32) -> bool {
    let b = block & 0o777;
    BLOCK_JOINS[(b >> 5) as usize] & (1 << (b & 31)) != 0
}

/// [`ring_joins`] for every 9-bit block: bit b of the table is whether
/// block b's ring joins its edge neighbours (zero or one of them included).
const BLOCK_JOINS: [u32; 16] = block_table();

const fn block_table() -> [u32; 16] {
    let mut table = [0u32; 16];
    let mut b = 0u32;
    while b < 512 {
        let mut ring = 0u32;
        let mut i = 0;
        while i < 8 {
            ring |= ((b >> BLOCK_OF_RING[i]) & 1) << i;
            i += 1;
        }
        if ring_joins(ring as u8) {
            table[(b >> 5) as usize] |= 1 << (b & 31);
        }
        b += 1;
    }
    table
}

/// Whether the window proves that the modules other than the centre stay
/// one group when the centre leaves: its edge neighbours (those that are
/// modules) are joined by a path of modules inside the window that avoids
/// the centre. A window with at most one edge neighbour always proves it.
#[inline]
pub const fn proves_connected(key: WindowKey) -> bool {
    let others = modules(key) & !(1 << CENTRE);
    // Most windows are decided by the mover's 8-cell ring alone (at most
    // one edge neighbour, or one run of ring cells holding them all): one
    // bit of a 64-byte table indexed by the 3×3 block.
    if block_joins(block(others)) {
        return true;
    }
    floods_join(others)
}

/// How many steps the flood takes with no test between them: nearly every
/// flood of a window whose ring does not join its edge neighbours reaches
/// them all or stops growing by then (the longest, round the window's
/// border, take more).
const FLOOD_STEPS: usize = 6;

/// Whether a flood from the lowest edge neighbour through `others` (the
/// modules but the centre) reaches every edge neighbour. It takes
/// [`FLOOD_STEPS`] steps before it tests anything, so that the window
/// decides the one branch that follows in all but a few cases: a branch
/// on the number of steps would be mispredicted as often as windows
/// differ, and costs more than the steps it saves.
#[inline]
const fn floods_join(others: u32) -> bool {
    let edge = others & EDGE;
    let mut reach = edge & edge.wrapping_neg();
    loop {
        let mut before = reach;
        let mut step = 0;
        while step < FLOOD_STEPS {
            before = reach;
            reach = spread(reach) & others;
            step += 1;
        }
        let joined = reach & edge == edge;
        if joined | (reach == before) {
            return joined;
        }
    }
}

/// `label`, or STAY when it is a move the window cannot prove safe
/// ([`proves_connected`]). What every guarded table returns.
#[inline]
pub const fn guard(key: WindowKey, label: Label) -> Label {
    match label {
        Label::Stay => Label::Stay,
        _ if proves_connected(key) => label,
        _ => Label::Stay,
    }
}

/// Any controller behind the guard: its decision, or STAY for a move the
/// window cannot prove safe. What `lrc compile` distils a model through, so
/// that the table reproduces the gait the guarded table will walk.
#[derive(Clone, Copy, Debug, Default)]
pub struct Guarded<C>(pub C);

impl<C: Controller> Controller for Guarded<C> {
    #[inline]
    fn decide(&self, key: WindowKey) -> Label {
        guard(key, self.0.decide(key))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Cell;

    fn key(rows: [&str; 5]) -> WindowKey {
        WindowKey::from_fn(|c, r| match rows[r].as_bytes()[c] {
            b'o' | b'@' => Cell::Module,
            b'#' => Cell::Obstacle,
            _ => Cell::Empty,
        })
    }

    #[test]
    fn the_modules_bits_are_the_cells_robot_bits() {
        let k = key(["o....", ".....", "..@..", ".....", "....o"]);
        assert_eq!(modules(k), 1 | 1 << 12 | 1 << 24);
        // Obstacles are not modules.
        let k = key(["#####", "#####", "##@##", "#####", "#####"]);
        assert_eq!(modules(k), 1 << 12);
    }

    #[test]
    fn a_bridge_is_unproved_and_a_tread_is_proved() {
        // The mover alone joins its west and east halves (inside the window).
        let bridge = key([".....", ".....", "oo@o.", "oo.oo", "#####"]);
        assert!(!proves_connected(bridge));
        assert_eq!(guard(bridge, Label::NE), Label::Stay);
        // A module on top of a row: W and S joined through the SW cell.
        let tread = key([".....", ".....", ".o@..", "oooo.", "#####"]);
        assert!(proves_connected(tread));
        assert_eq!(guard(tread, Label::E), Label::E);
        // A lone tip always proves it.
        let tip = key([".....", ".....", "..@o.", ".....", "....."]);
        assert!(proves_connected(tip));
        // STAY is never touched.
        assert_eq!(guard(bridge, Label::Stay), Label::Stay);
    }

    /// The guard as it was before the block table (kept as the reference
    /// the new one must equal): at most one edge neighbour, else the ring
    /// gathered cell by cell, else the flood fill.
    fn reference(key: WindowKey) -> bool {
        let others = modules(key) & !(1 << CENTRE);
        let edge = others & EDGE;
        if edge & edge.wrapping_sub(1) == 0 {
            return true;
        }
        let mut ring = 0u32;
        for (i, &k) in RING.iter().enumerate() {
            ring |= ((others >> k) & 1) << i;
        }
        if ring_joins(ring as u8) {
            return true;
        }
        let mut reach = edge & edge.wrapping_neg();
        loop {
            if reach & edge == edge {
                return true;
            }
            let next = spread(reach) & others;
            if next == reach {
                return false;
            }
            reach = next;
        }
    }

    /// The key whose robot bits are `robots` (bit k: cell k, the centre
    /// set whatever bit 12 says) and whose other cells are empty.
    fn robots_key(robots: u32) -> WindowKey {
        let mut bits = 0u64;
        for k in 0..25 {
            if (robots >> k) & 1 != 0 || k == CENTRE {
                bits |= 1 << (2 * k);
            }
        }
        WindowKey::from_bits(bits).expect("a valid key")
    }

    #[test]
    fn the_guard_equals_the_reference_on_every_arrangement_of_modules() {
        // The guard reads the robot bits alone (obstacles are not modules,
        // which `the_modules_bits_are_the_cells_robot_bits` pins), so the
        // 2^24 arrangements of the 24 cells around the centre are all its
        // inputs.
        let (mut differ, mut first) = (0u32, None);
        for robots in 0..1u32 << 24 {
            // Bits 0..11 are cells 0..11, bits 12..23 cells 13..24.
            let robots = (robots & 0xfff) | (robots >> 12) << 13;
            let key = robots_key(robots);
            if proves_connected(key) != reference(key) {
                differ += 1;
                first = first.or(Some(key));
            }
        }
        assert_eq!(differ, 0, "the guard differs, first on\n{}", first.unwrap());
    }

    /// The plain flood fill, without the ring's shortcut.
    fn flood(key: WindowKey) -> bool {
        let others = modules(key) & !(1 << CENTRE);
        let edge = others & EDGE;
        if edge.count_ones() <= 1 {
            return true;
        }
        let mut reach = edge & edge.wrapping_neg();
        loop {
            let next = spread(reach) & others;
            if next == reach {
                return reach & edge == edge;
            }
            reach = next;
        }
    }

    #[test]
    fn the_rings_shortcut_never_changes_the_answer() {
        // Every ring of 8 cells, alone and with the outer cells all modules
        // or a few of them: the shortcut agrees with the flood fill.
        let ring_cells = RING;
        for ring in 0..256u32 {
            for outer in [0u64, u64::MAX, 0x0123_4567_89ab_cdef, 0xfedc_ba98_7654_3210] {
                let key = WindowKey::from_fn(|c, r| {
                    let k = 5 * c + r;
                    if let Some(i) = ring_cells.iter().position(|&x| x == k) {
                        if ring & (1 << i) != 0 {
                            Cell::Module
                        } else {
                            Cell::Empty
                        }
                    } else if (outer >> (k % 64)) & 1 != 0 {
                        Cell::Module
                    } else {
                        Cell::Empty
                    }
                });
                assert_eq!(proves_connected(key), flood(key), "ring {ring:08b}\n{key}");
            }
        }
    }

    #[test]
    fn paths_go_round_the_window_but_not_through_obstacles_or_across_columns() {
        // N and S joined by a path round the west side, along the border.
        let round = key(["ooo..", "o.o..", "o.@..", "o.o..", "ooo.."]);
        assert!(proves_connected(round));
        // The same with one obstacle in the path.
        let cut = key(["ooo..", "o.o..", "#.@..", "o.o..", "ooo.."]);
        assert!(!proves_connected(cut));
        // Row 4 of one column and row 0 of the next are not adjacent: the
        // N neighbour's column (c = 2) ends at row 4, the E column starts at
        // row 0; nothing else joins N (k = 11) and E (k = 17).
        let wrap = key(["..o..", "..o..", "..@o.", "..o..", "....."]);
        // N, E and S: N-S only through the centre.
        assert!(!proves_connected(wrap));
    }
}
