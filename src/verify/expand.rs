//! The successors of one stored state: the search's inner loop, shared by
//! the search in one process (`explore`) and the search in workers
//! (`workers`).
//!
//! A key design decision is that it works on the stored key itself, not on
//! a decoded [`Config`]. A key holds its box's cells row by row
//! ([`Config::key`]), so the rows come out as words by shifts, a module's
//! window is five shifts of those words (padded with two empty rows and
//! columns each side) spread to the key's bit order by two small tables,
//! connectivity is a flood fill on the key's cells with column masks, and a
//! move that keeps the box flips two bits of the key; only a move that
//! changes the box packs the rows again. The windows of a state are built
//! first and their memo slots loaded ([`Front::touch`]), then answered, so
//! the misses of one state overlap.
//!
//! [`turns`] is the reference it is tested against: the decisions, edges
//! and keys of a plain [`Config`], module by module; it also expands the
//! rare key whose box is too tall for the fast path's row words.

use crate::lattice::{legal_directions, Pos};
use crate::runtime::{Label, WindowKey};

use super::cells::Cells;
use super::config::{Config, Space, TooWide, KEY_HEADER_BITS, OBSTACLE_ROWS, ROBOT_ROWS};
use super::decisions::{Decided, Front};
use super::index::hash_key;

/// What one module's turn does in a stored state, as the search keeps it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Successor<B> {
    /// A legal move to the state `key` (hashed by [`hash_key`]); `success`:
    /// the state is a success (its sum of x reaches the goal's).
    Move { key: B, hash: u64, success: bool },
    /// A move legal but for connectivity.
    Disconnects { from: Pos, dir: Label },
    /// A legal move past the coordinate limit or the key's width.
    BeyondLimit { from: Pos, dir: Label },
}

/// Rows of a box the fast path holds in words (a connected robot of at
/// most [`super::MAX_MODULES`] modules is at most that high).
const ROWS: usize = 32;

/// Expands stored states of one start.
pub(super) struct Expander<'s> {
    space: &'s Space,
    goal_sum: i64,
}

/// A module of the state being expanded whose window has a locally legal
/// move: its place in the box, its window, and what
/// [`Front::touch`] loaded for it.
#[derive(Clone, Copy, Default)]
struct Candidate {
    x: u32,
    y: u32,
    window: u64,
    recent: u64,
}

impl<'s> Expander<'s> {
    /// `goal_sum`: the sum of x at which a state is a success.
    pub(super) fn new(space: &'s Space, goal_sum: i64) -> Expander<'s> {
        Expander { space, goal_sum }
    }

    /// Appends to `out` the turns of `key`'s modules that change something,
    /// in bit order (y, then x): nothing if `key` is a success state.
    pub(super) fn expand<B: Cells>(&self, front: &mut Front, key: B, out: &mut Vec<Successor<B>>) {
        let header = key.low_u64();
        let x0 = header as u16 as i16 as i32;
        let y0 = (header >> 16) as u16 as i16 as i32;
        let w = (header >> 32) as u32 & 31;
        if w == 0 {
            return;
        }
        let cells = key >> KEY_HEADER_BITS;
        let row_mask = (1u64 << w) - 1;
        // rows[y + 2]: row y shifted two columns east; two empty rows and
        // columns on every side, so a window never reads outside.
        let mut rows = [0u64; ROWS + 4];
        let mut h = 0usize;
        let mut rest = cells;
        while rest != B::ZERO {
            if h == ROWS {
                return self.expand_slowly(front, key, out);
            }
            rows[h + 2] = (rest.low_u64() & row_mask) << 2;
            rest = rest >> w;
            h += 1;
        }
        // Every module's window; those with a locally legal move are the
        // candidates, and their memo slots are loaded before any is read.
        let mut candidates = [Candidate::default(); ROWS];
        let mut n = 0;
        let mut sum = 0i64;
        for y in 0..h {
            let mut row = rows[y + 2] >> 2;
            while row != 0 {
                let x = row.trailing_zeros();
                row &= row - 1;
                sum += (x0 + x as i32) as i64;
                let window = self.window(&rows, x, y, x0, y0);
                let window_key = WindowKey::from_bits(window).expect("a window read off a key is a key");
                if legal_directions(window_key) != 0 {
                    if n == candidates.len() {
                        return self.expand_slowly(front, key, out);
                    }
                    candidates[n] = Candidate {
                        x,
                        y: y as u32,
                        window,
                        recent: 0,
                    };
                    n += 1;
                }
            }
        }
        if sum >= self.goal_sum {
            return;
        }
        // The loads back to back, so that they are in flight together;
        // then, for the windows the recent answers do not hold, the memo's
        // slots likewise.
        for c in &mut candidates[..n] {
            c.recent = front.touch(c.window);
        }
        let mut touched = 0;
        for c in &candidates[..n] {
            touched ^= front.touch_slot(c.window, c.recent);
        }
        std::hint::black_box(touched);
        let west = B::west_column(w);
        for c in &candidates[..n] {
            let Some(Decided {
                dir,
                proved_connected,
            }) = front.decided(c.window, c.recent)
            else {
                continue;
            };
            let from = Pos::new(x0 + c.x as i32, y0 + c.y as i32);
            let bit = c.y * w + c.x;
            if !proved_connected && !connected_without(cells, w, west, bit) {
                out.push(Successor::Disconnects { from, dir });
                continue;
            }
            let (dx, dy) = dir.delta();
            out.push(match moved(key, cells, &rows, Frame { h, w, x0, y0, west }, c.x, c.y, (dx, dy)) {
                Some(to) => Successor::Move {
                    key: to,
                    hash: hash_key(to),
                    success: sum + dx as i64 >= self.goal_sum,
                },
                None => Successor::BeyondLimit { from, dir },
            });
        }
    }

    /// The window bits ([`WindowKey`]'s order) of the module at (x, y) of
    /// the box whose padded rows are `rows` and corner (x0, y0).
    #[inline]
    fn window(&self, rows: &[u64; ROWS + 4], x: u32, y: usize, x0: i32, y0: i32) -> u64 {
        let mut bits = 0u64;
        for (r, (robot_rows, obstacle_rows)) in ROBOT_ROWS.iter().zip(&OBSTACLE_ROWS).enumerate() {
            let robots = (rows[y + 4 - r] >> x) as usize & 31;
            bits |= robot_rows[robots];
            let obstacles = self.space.obstacle_row(x0 + x as i32 - 2, y0 + y as i32 + 2 - r as i32);
            bits |= obstacle_rows[obstacles as usize & !robots];
        }
        bits
    }

    /// [`turns`] on the decoded configuration: the reference, and the way
    /// for a box too tall for the row words.
    pub(super) fn expand_slowly<B: Cells>(&self, front: &mut Front, key: B, out: &mut Vec<Successor<B>>) {
        let c = Config::<B>::from_key(key);
        let sum = c.sum_x();
        if sum >= self.goal_sum {
            return;
        }
        let mut found = Vec::new();
        turns(self.space, c, |k| front.decide(k), &mut found);
        out.extend(found.into_iter().map(|turn| match turn {
            Turn::Move { from, dir, to } => match to.key() {
                Some(key) => Successor::Move {
                    key,
                    hash: hash_key(key),
                    success: sum + (from.step(dir).x - from.x) as i64 >= self.goal_sum,
                },
                None => Successor::BeyondLimit { from, dir },
            },
            Turn::Disconnects { from, dir } => Successor::Disconnects { from, dir },
            Turn::BeyondLimit { from, dir } => Successor::BeyondLimit { from, dir },
        }));
    }
}

/// Whether the modules of `cells` (rows of `w` bits, no guard column) but
/// the one at `bit` form one 4-connected group: a flood fill by shifts,
/// masked so that a row's east end does not leak into the next row's west
/// end (`west`: bit 0 of every row).
fn connected_without<B: Cells>(cells: B, w: u32, west: B, bit: u32) -> bool {
    let rest = cells & !(B::ONE << bit);
    if rest == B::ZERO {
        return true;
    }
    let not_west = !west;
    let not_east = !(west << (w - 1));
    let mut seen = B::ONE << rest.trailing_zeros();
    loop {
        let grown = (seen | (seen << 1) & not_west | (seen >> 1) & not_east | seen << w | seen >> w) & rest;
        if grown == seen {
            return seen == rest;
        }
        seen = grown;
    }
}

/// The box a move leaves from.
#[derive(Clone, Copy)]
struct Frame<B> {
    h: usize,
    w: u32,
    x0: i32,
    y0: i32,
    /// Bit 0 of every row ([`Cells::west_column`] of `w`).
    west: B,
}

/// The key after the module at (x, y) of `key` moves by `delta`: two bits
/// flipped when the box stays the bounding one, else the rows packed
/// again; `None` past the coordinate limit or the key's width (what
/// [`Config::moved`] and [`Config::key`] refuse).
fn moved<B: Cells>(
    key: B,
    cells: B,
    rows: &[u64; ROWS + 4],
    at: Frame<B>,
    x: u32,
    y: u32,
    (dx, dy): (i32, i32),
) -> Option<B> {
    let Frame { h, w, x0, y0, west } = at;
    let (tx, ty) = (x as i32 + dx, y as i32 + dy);
    let from = B::ONE << (y * w + x);
    if tx >= 0 && (tx as u32) < w && ty >= 0 && (ty as usize) < h {
        let to = B::ONE << (ty as u32 * w + tx as u32);
        let after = cells & !from | to;
        let bottom = B::from_u64((1u64 << w) - 1);
        let top = bottom << ((h as u32 - 1) * w);
        if after & bottom != B::ZERO
            && after & top != B::ZERO
            && after & west != B::ZERO
            && after & west << (w - 1) != B::ZERO
        {
            return Some(key & !(from << KEY_HEADER_BITS) | to << KEY_HEADER_BITS);
        }
    }
    // The box changes: move the bit in a copy of the padded rows (the
    // target lies at most one row or column outside the box, inside the
    // padding) and pack the new bounding box.
    let mut r = *rows;
    r[y as usize + 2] &= !(1u64 << (x + 2));
    r[(ty + 2) as usize] |= 1u64 << (tx + 2);
    let used = &r[1..h + 3];
    let lo = used.iter().position(|&row| row != 0)? + 1;
    let hi = used.iter().rposition(|&row| row != 0)? + 1;
    let columns = r[lo..=hi].iter().fold(0u64, |acc, &row| acc | row);
    let west_col = columns.trailing_zeros();
    let w2 = 64 - columns.leading_zeros() - west_col;
    let h2 = (hi - lo + 1) as u32;
    let (nx0, ny0) = (x0 + west_col as i32 - 2, y0 + lo as i32 - 2);
    let fits = i16::try_from(nx0).is_ok()
        && i16::try_from(ny0).is_ok()
        && w2 <= 31
        && (w2 + 1) * h2 <= B::BITS
        && w2 * h2 <= B::BITS - KEY_HEADER_BITS;
    if !fits {
        return None;
    }
    let mut packed = B::ZERO;
    for (i, &row) in r[lo..=hi].iter().enumerate() {
        packed = packed | B::from_u64(row >> west_col) << (i as u32 * w2);
    }
    let header = (nx0 as u16 as u64) | (ny0 as u16 as u64) << 16 | (w2 as u64) << 32;
    Some(B::from_u64(header) | packed << KEY_HEADER_BITS)
}

/// What a module's turn does in a configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Turn<B: Cells = u128> {
    /// A legal move to the new configuration.
    Move { from: Pos, dir: Label, to: Config<B> },
    /// A move legal but for connectivity.
    Disconnects { from: Pos, dir: Label },
    /// A legal move whose configuration does not encode: the robot would
    /// pass lrc's 16-bit coordinates (x or y beyond −32768..=32767, which
    /// a robot without a floor can reach by walking away for ever).
    BeyondLimit { from: Pos, dir: Label },
}

/// Every turn that changes something in `c`: for each module (in bit
/// order), its decision if it is a move that passes the local rules.
/// `decide` gives the locally legal move of a window, if any, and whether
/// the window proves it connected (then the global flood fill is skipped:
/// a path inside the window is a path in the robot). A move past
/// the coordinate limit is a turn of its own ([`Turn::BeyondLimit`]); the
/// other modules' turns are listed all the same.
pub(super) fn turns<B: Cells>(
    space: &Space,
    c: Config<B>,
    mut decide: impl FnMut(WindowKey) -> Option<Decided>,
    out: &mut Vec<Turn<B>>,
) {
    for p in c.positions() {
        let Some(Decided {
            dir,
            proved_connected,
        }) = decide(space.window(c, p))
        else {
            continue;
        };
        if !proved_connected && !c.connected_without(p) {
            out.push(Turn::Disconnects { from: p, dir });
            continue;
        }
        out.push(match c.moved(p, p.step(dir)) {
            Ok(to) => Turn::Move { from: p, dir, to },
            Err(TooWide) => Turn::BeyondLimit { from: p, dir },
        });
    }
}


#[cfg(test)]
mod tests {
    use super::super::cells::U256;
    use super::super::decisions::Decisions;
    use super::super::index::hash_key;
    use super::*;
    use crate::lattice::World;
    use crate::runtime::FnController;
    use proptest::prelude::*;

    /// Decides every window by a hash of its bits: most windows with a
    /// legal move take one, in every direction, guarded or not.
    fn scrambled(k: WindowKey) -> Label {
        Label::from_index((hash_key(k.bits() as u128) % 9) as u8).expect("0..9 is a label")
    }

    /// The fast expansion and the reference agree on the modules at
    /// `cells` (bit i: column i % cols, row i / cols, from `origin`), with
    /// `obstacles` the same way, on keys of `B` bits.
    fn agree<B: Cells>(cols: i32, cells: u64, obstacle_cells: u64, origin: (i32, i32), floor: bool, goal: i64) {
        let at = |i: i32| Pos::new(origin.0 + i % cols, origin.1 + i / cols);
        let modules: Vec<Pos> = (0..64).filter(|i| cells >> i & 1 == 1).map(at).collect();
        let obstacles: Vec<Pos> = (0..64)
            .filter(|i| obstacle_cells >> i & 1 == 1 && cells >> i & 1 == 0)
            .map(at)
            .collect();
        let Ok(world) = World::new(floor, modules.iter().copied(), obstacles) else {
            return;
        };
        let Some(key) = Config::<B>::encode(&modules).ok().and_then(|c| c.key()) else {
            return;
        };
        let space = Space::of(&world);
        let controller = FnController(scrambled);
        let decisions = Decisions::new(&controller);
        let sum: i64 = modules.iter().map(|p| p.x as i64).sum();
        let expander = Expander::new(&space, sum + goal);
        let (mut fast, mut reference) = (Vec::new(), Vec::new());
        decisions.with_front(|front| {
            expander.expand(front, key, &mut fast);
            expander.expand_slowly(front, key, &mut reference);
        });
        assert_eq!(fast, reference, "{modules:?} floor {floor}");
    }

    proptest! {
        /// Small robots anywhere, on a floor or not, among obstacles.
        #[test]
        fn the_fast_expansion_is_the_reference(
            cells in 1u64..(1 << 30),
            obstacles in prop_oneof![Just(0u64), 0u64..(1 << 30)],
            x in -40i32..40,
            y in -3i32..4,
            floor: bool,
            goal in -2i64..3,
        ) {
            agree::<u128>(6, cells, obstacles, (x, y), floor, goal);
            agree::<U256>(6, cells, obstacles, (x, y), floor, goal);
        }

        /// Up to 28 modules in 256-bit keys, wide and tall boxes.
        #[test]
        fn wide_keys_agree(cells: u64, cols in 2i32..10, floor: bool) {
            let cells = cells & !(u64::MAX << 40);
            prop_assume!(cells != 0 && cells.count_ones() as usize <= super::super::MAX_MODULES);
            agree::<U256>(cols, cells, 0, (0, 0), floor, 1);
        }

        /// At the edge of lrc's 16-bit coordinates every way, where moves
        /// leave the encodable range.
        #[test]
        fn at_the_coordinate_limit(cells in 1u64..(1 << 20), corner in 0usize..4) {
            // The corner fits 16 bits; the modules may lie just past it.
            let origin = [(32767, 0), (-32768, 5), (0, 32767), (-32768, -32768)][corner];
            agree::<u128>(5, cells, 0, origin, false, 2);
            agree::<U256>(5, cells, 0, origin, false, 2);
        }
    }

    #[test]
    fn moves_past_the_limit_are_beyond_it() {
        // A column of two at x = −32768: the bottom module's NW swing
        // around the top one would put the box's corner at x = −32769.
        let swing = FnController(|k: WindowKey| {
            if k.at(0, 1) == Some(crate::runtime::Cell::Module) {
                Label::NW
            } else {
                Label::Stay
            }
        });
        let decisions = Decisions::new(&swing);
        let column = [Pos::new(-32768, 0), Pos::new(-32768, 1)];
        let world = World::new(true, column, []).unwrap();
        let space = Space::of(&world);
        let key = Config::<u128>::encode(&column).unwrap().key().unwrap();
        let mut out = Vec::new();
        decisions.with_front(|front| Expander::new(&space, i64::MAX).expand(front, key, &mut out));
        assert_eq!(
            out,
            [Successor::BeyondLimit {
                from: Pos::new(-32768, 0),
                dir: Label::NW
            }]
        );
    }
}
