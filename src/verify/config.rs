//! Configurations of the robot as compact values, and the successors of a
//! configuration under the interleaving semantics.
//!
//! A key design decision is the encoding: a configuration is the robot's
//! bounding box (its south-west corner and width) and one bit per cell of
//! that box, row by row with one always-empty guard column, in a fixed-width
//! bit set ([`Cells`]: `u128`, or 256 bits for a robot of more than
//! [`NARROW_MODULES`]). Reached configurations are connected (every legal
//! move keeps them so), and a connected robot of n modules has width +
//! height ≤ n + 1, so with the guard column the box holds at most 100 bits
//! for n ≤ 18 and 225 for n ≤ [`MAX_MODULES`]. The value is canonical
//! (equal robots, equal values), hashes in a few instructions, and the
//! connectivity rule is a flood fill by shifts and masks on the same bits.

use crate::lattice::{Pos, World};
use crate::runtime::{Cell, WindowKey};

use super::cells::{Cells, NARROW_MODULES, WIDE_MODULES};

/// The most modules a start world may have: the largest robot whose every
/// connected configuration fits the widest encoding (256 bits).
pub const MAX_MODULES: usize = WIDE_MODULES;

/// A configuration: where the modules are, absolutely. `B` is the width of
/// its cells and key ([`Cells`]); `Config` alone is the 128-bit one, what
/// robots of at most [`NARROW_MODULES`] modules use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Config<B: Cells = u128> {
    /// Bit `(y − y0) · (w + 1) + (x − x0)` for a module at (x, y), as
    /// 8-byte words (so the 128-bit value is 24 bytes, not 32).
    cells: B::Stored,
    x0: i16,
    y0: i16,
    /// Width of the bounding box.
    w: u8,
}

/// A configuration as stored by the search: [`Config::key`], 16 bytes (a
/// wide configuration's key is its 256-bit [`Cells`], 32).
pub type Key = u128;

/// Bits of a key before its cells: x0, y0 (16 each) and the width (5).
pub(super) const KEY_HEADER_BITS: u32 = 37;

/// Why a set of positions is not an encodable configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TooWide;

impl<B: Cells> Config<B> {
    /// Encodes positions (in any order, no duplicates).
    pub fn encode(modules: &[Pos]) -> Result<Config<B>, TooWide> {
        let (mut lo_x, mut lo_y, mut hi_x, mut hi_y) = (i32::MAX, i32::MAX, i32::MIN, i32::MIN);
        for p in modules {
            lo_x = lo_x.min(p.x);
            lo_y = lo_y.min(p.y);
            hi_x = hi_x.max(p.x);
            hi_y = hi_y.max(p.y);
        }
        if modules.is_empty() {
            return Ok(Config::from_cells(B::ZERO, 0, 0, 0));
        }
        let w = hi_x as i64 - lo_x as i64 + 1;
        let h = hi_y as i64 - lo_y as i64 + 1;
        let fits_box = w < 64 && (w + 1) * h <= B::BITS as i64;
        let fits_origin = i16::try_from(lo_x).is_ok() && i16::try_from(lo_y).is_ok();
        if !fits_box || !fits_origin {
            return Err(TooWide);
        }
        let stride = w as i32 + 1;
        let mut cells = B::ZERO;
        for p in modules {
            cells = cells | B::ONE << ((p.y - lo_y) * stride + (p.x - lo_x)) as u32;
        }
        Ok(Config::from_cells(cells, lo_x as i16, lo_y as i16, w as u8))
    }

    fn from_cells(cells: B, x0: i16, y0: i16, w: u8) -> Config<B> {
        Config {
            cells: cells.store(),
            x0,
            y0,
            w,
        }
    }

    fn cells(self) -> B {
        B::load(self.cells)
    }

    fn stride(self) -> i32 {
        self.w as i32 + 1
    }

    /// The number of modules.
    pub fn len(self) -> usize {
        self.cells().count_ones() as usize
    }

    pub fn is_empty(self) -> bool {
        self.cells() == B::ZERO
    }

    /// The bit of `p`, if it lies in the box.
    fn bit(self, p: Pos) -> Option<u32> {
        let (dx, dy) = (p.x - self.x0 as i32, p.y - self.y0 as i32);
        let rows = B::BITS as i32 / self.stride();
        if dx < 0 || dx >= self.w as i32 || dy < 0 || dy >= rows {
            return None;
        }
        Some((dy * self.stride() + dx) as u32)
    }

    /// Whether a module stands at `p`.
    pub fn has(self, p: Pos) -> bool {
        self.bit(p)
            .is_some_and(|b| self.cells() >> b & B::ONE == B::ONE)
    }

    /// The modules, sorted by y then x (bit order).
    pub fn positions(self) -> impl Iterator<Item = Pos> {
        let stride = self.stride();
        let mut rest = self.cells();
        std::iter::from_fn(move || {
            if rest == B::ZERO {
                return None;
            }
            let b = rest.trailing_zeros();
            rest = rest & !(B::ONE << b);
            let b = b as i32;
            Some(Pos::new(
                self.x0 as i32 + b % stride,
                self.y0 as i32 + b / stride,
            ))
        })
    }

    /// The sum of the modules' x-coordinates.
    pub fn sum_x(self) -> i64 {
        self.positions().map(|p| p.x as i64).sum()
    }

    /// The sum of x at which a start's modules are at the goal: their sum
    /// now plus `goal_dx` a module (the centre of mass `goal_dx` east).
    pub fn goal_sum(self, goal_dx: u32) -> i64 {
        self.sum_x() + goal_dx as i64 * self.positions().count() as i64
    }

    /// Whether the modules other than the one at `without` form one
    /// 4-connected group: a flood fill by shifts inside the box (the guard
    /// column stops a row's east end from leaking into the next row).
    pub fn connected_without(self, without: Pos) -> bool {
        let rest = match self.bit(without) {
            Some(b) => self.cells() & !(B::ONE << b),
            None => self.cells(),
        };
        if rest == B::ZERO {
            return true;
        }
        let stride = self.stride() as u32;
        let mut seen = B::ONE << rest.trailing_zeros();
        loop {
            let grown = (seen | seen << 1 | seen >> 1 | seen << stride | seen >> stride) & rest;
            if grown == seen {
                return seen == rest;
            }
            seen = grown;
        }
    }

    /// The configuration with the module at `from` moved to `to`: two bits
    /// flipped when `to` lies in the box and the box stays the bounding
    /// one (its bottom row, west and east columns keep a module), else
    /// encoded afresh.
    pub fn moved(self, from: Pos, to: Pos) -> Result<Config<B>, TooWide> {
        if let (Some(f), Some(t)) = (self.bit(from), self.bit(to)) {
            let cells = self.cells() & !(B::ONE << f) | B::ONE << t;
            let w = self.w as u32;
            let west = B::west_column(self.stride() as u32);
            let bottom = !(!B::ZERO << w);
            if cells & bottom != B::ZERO
                && cells & west != B::ZERO
                && cells & west << (w - 1) != B::ZERO
            {
                return Ok(Config::from_cells(cells, self.x0, self.y0, self.w));
            }
        }
        let mut modules = [Pos::new(0, 0); 64];
        if self.len() > modules.len() {
            let all: Vec<Pos> = self
                .positions()
                .map(|p| if p == from { to } else { p })
                .collect();
            return Config::encode(&all);
        }
        let mut n = 0;
        for p in self.positions() {
            modules[n] = if p == from { to } else { p };
            n += 1;
        }
        Config::encode(&modules[..n])
    }

    /// The five cells of row `y`, columns `x..x + 5`, as module bits
    /// (bit c for column x + c).
    fn row_bits(self, x: i32, y: i32) -> u64 {
        let dy = y - self.y0 as i32;
        let stride = self.stride();
        if dy < 0 || (dy + 1) * stride > B::BITS as i32 {
            return 0;
        }
        let row = (self.cells() >> (dy * stride) as u32).low_u64() & ((1u64 << self.w) - 1);
        let dx = x - self.x0 as i32;
        let bits = if dx >= 0 {
            if dx >= 64 {
                0
            } else {
                row >> dx
            }
        } else if -dx >= 64 {
            0
        } else {
            row << -dx
        };
        bits & 31
    }

    /// The configuration as a fixed-width key of its own width: the corner
    /// (16 bits each), the width (5 bits), then the cells row by row
    /// *without* the guard column, so that the widest connected robot of
    /// `B::MODULES` (w·h ≤ 90 cells for 18, 210 for 28) fits. `None` for a
    /// configuration whose box does not fit (never a connected one).
    pub fn key(self) -> Option<B> {
        let (w, stride) = (self.w as u32, self.stride() as u32);
        if w > 31 {
            return None;
        }
        let mut rest = self.cells();
        let mut packed = B::ZERO;
        let mut at = 0u32;
        let row_mask = !(!B::ZERO << w);
        while rest != B::ZERO {
            let row = rest & row_mask;
            if row != B::ZERO {
                if at + w > B::BITS - KEY_HEADER_BITS {
                    return None;
                }
                packed = packed | row << at;
            }
            at += w;
            rest = rest >> stride;
        }
        let header = (self.x0 as u16 as u64) | (self.y0 as u16 as u64) << 16 | (w as u64) << 32;
        Some(B::from_u64(header) | packed << KEY_HEADER_BITS)
    }

    /// The configuration a [`Config::key`] stands for.
    pub fn from_key(key: B) -> Config<B> {
        let header = key.low_u64();
        let x0 = header as u16 as i16;
        let y0 = (header >> 16) as u16 as i16;
        let w = (header >> 32) as u32 & 31;
        let mut packed = key >> KEY_HEADER_BITS;
        let mut cells = B::ZERO;
        let mut at = 0u32;
        if w > 0 {
            let row_mask = !(!B::ZERO << w);
            while packed != B::ZERO {
                cells = cells | (packed & row_mask) << at;
                packed = packed >> w;
                at += w + 1;
            }
        }
        Config::from_cells(cells, x0, y0, w as u8)
    }

    /// The configuration as a world over `space`'s floor and obstacles.
    pub fn world(self, space: &Space) -> World {
        World::new(
            space.floor,
            self.positions(),
            space.obstacles.iter().copied(),
        )
        .expect("a reached configuration stands on no obstacle")
    }
}

/// The 128-bit configurations' limit, named where only they are used (the
/// planner).
pub const MAX_NARROW_MODULES: usize = NARROW_MODULES;

/// The fixed part of a world (floor, listed obstacles) that every
/// configuration of one start shares.
#[derive(Clone, Debug)]
pub struct Space {
    floor: bool,
    obstacles: Vec<Pos>,
    /// The obstacles' bounding box and a dense map over it.
    lo: Pos,
    w: i32,
    h: i32,
    dense: Vec<bool>,
}

impl Space {
    pub fn of(world: &World) -> Space {
        let obstacles: Vec<Pos> = world.obstacles().iter().copied().collect();
        let lo = Pos::new(
            obstacles.iter().map(|p| p.x).min().unwrap_or(0),
            obstacles.iter().map(|p| p.y).min().unwrap_or(0),
        );
        let hi = Pos::new(
            obstacles.iter().map(|p| p.x).max().unwrap_or(-1),
            obstacles.iter().map(|p| p.y).max().unwrap_or(-1),
        );
        let (w, h) = ((hi.x - lo.x + 1).max(0), (hi.y - lo.y + 1).max(0));
        let mut dense = vec![false; (w * h) as usize];
        for p in &obstacles {
            dense[((p.y - lo.y) * w + (p.x - lo.x)) as usize] = true;
        }
        Space {
            floor: world.has_floor(),
            obstacles,
            lo,
            w,
            h,
            dense,
        }
    }

    fn obstacle(&self, p: Pos) -> bool {
        if self.floor && p.y < 0 {
            return true;
        }
        let (dx, dy) = (p.x - self.lo.x, p.y - self.lo.y);
        dx >= 0 && dy >= 0 && dx < self.w && dy < self.h && self.dense[(dy * self.w + dx) as usize]
    }

    /// What the cell at `p` holds in configuration `c`.
    pub fn cell<B: Cells>(&self, c: Config<B>, p: Pos) -> Cell {
        if c.has(p) {
            Cell::Module
        } else if self.obstacle(p) {
            Cell::Obstacle
        } else {
            Cell::Empty
        }
    }

    /// The obstacle cells of row `y`, columns `x..x + 5` (bit c for column
    /// x + c): the floor's rows below 0 are full.
    #[inline]
    pub(super) fn obstacle_row(&self, x: i32, y: i32) -> u64 {
        if self.floor && y < 0 {
            31
        } else if self.dense.is_empty() {
            0
        } else {
            (0..5)
                .filter(|&k| self.obstacle(Pos::new(x + k, y)))
                .fold(0, |acc, k| acc | 1 << k)
        }
    }

    /// The window of the module at `p` in `c`, packed as `MODEL.md` says:
    /// five rows of five cells each, every row's module and obstacle bits
    /// spread to their key positions by a table.
    pub fn window<B: Cells>(&self, c: Config<B>, p: Pos) -> WindowKey {
        let mut bits = 0u64;
        for r in 0..5 {
            let y = p.y + 2 - r as i32;
            let robots = c.row_bits(p.x - 2, y) as usize;
            bits |= ROBOT_ROWS[r][robots];
            bits |= OBSTACLE_ROWS[r][self.obstacle_row(p.x - 2, y) as usize & !robots];
        }
        WindowKey::from_bits(bits).expect("a window read off a configuration is a key")
    }
}

/// `ROBOT_ROWS[r][m]`: the key bits of row r (north to south) whose module
/// cells are the set bits of m (bit c for column c, west to east): cell
/// k = 5c + r, robot bit 2k.
pub(super) const ROBOT_ROWS: [[u64; 32]; 5] = row_tables(0);
/// The same for obstacle cells (bit 2k + 1).
pub(super) const OBSTACLE_ROWS: [[u64; 32]; 5] = row_tables(1);

const fn row_tables(offset: u32) -> [[u64; 32]; 5] {
    let mut t = [[0u64; 32]; 5];
    let mut r = 0;
    while r < 5 {
        let mut m = 0;
        while m < 32 {
            let mut c = 0;
            while c < 5 {
                if m >> c & 1 == 1 {
                    t[r][m] |= 1 << (2 * (5 * c + r) as u32 + offset);
                }
                c += 1;
            }
            m += 1;
        }
        r += 1;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::super::cells::U256;
    use super::*;
    use proptest::prelude::*;

    fn world_of(cells: &[(i32, i32)], floor: bool) -> World {
        World::new(floor, cells.iter().map(|&(x, y)| Pos::new(x, y)), []).unwrap()
    }

    #[test]
    fn encoding_is_canonical_and_round_trips() {
        let a = Config::<u128>::encode(&[Pos::new(3, 0), Pos::new(4, 0), Pos::new(4, 1)]).unwrap();
        let b = Config::<u128>::encode(&[Pos::new(4, 1), Pos::new(3, 0), Pos::new(4, 0)]).unwrap();
        assert_eq!(a, b);
        let back: Vec<Pos> = a.positions().collect();
        assert_eq!(back, [Pos::new(3, 0), Pos::new(4, 0), Pos::new(4, 1)]);
        assert_eq!(a.sum_x(), 11);
        assert!(a.has(Pos::new(4, 1)) && !a.has(Pos::new(3, 1)) && !a.has(Pos::new(9, 9)));
        // Translates differ: configurations are absolute.
        let shifted = Config::<u128>::encode(&[Pos::new(4, 0), Pos::new(5, 0), Pos::new(5, 1)]).unwrap();
        assert_ne!(a, shifted);
    }

    /// An L of `n` modules with the worst box: `w` wide, n + 1 − w high.
    fn ell(n: i32, w: i32) -> Vec<Pos> {
        let mut l: Vec<Pos> = (0..w).map(|x| Pos::new(x, 0)).collect();
        l.extend((1..=n - w).map(|y| Pos::new(0, y)));
        l
    }

    #[test]
    fn the_widest_connected_robots_fit() {
        // An L of 18 modules: 10 wide, 9 high, the worst box.
        let l = ell(18, 10);
        assert_eq!(l.len(), MAX_NARROW_MODULES);
        assert!(Config::<u128>::encode(&l).is_ok());
        let row: Vec<Pos> = (0..18).map(|x| Pos::new(x, 0)).collect();
        assert!(Config::<u128>::encode(&row).is_ok());
        let scattered = [Pos::new(0, 0), Pos::new(40, 40)];
        assert_eq!(Config::<u128>::encode(&scattered), Err(TooWide));
        // 28 modules in 256 bits, every width; 29 may not fit.
        for w in 1..=28 {
            let c = Config::<U256>::encode(&ell(MAX_MODULES as i32, w)).unwrap();
            assert_eq!(Config::from_key(c.key().expect("fits")), c, "width {w}");
        }
        assert!(Config::<U256>::encode(&ell(29, 15)).ok().and_then(|c| c.key()).is_none());
    }

    #[test]
    fn windows_match_the_plain_world() {
        let w = World::new(
            true,
            [
                Pos::new(0, 0),
                Pos::new(1, 0),
                Pos::new(1, 1),
                Pos::new(2, 0),
            ],
            [Pos::new(3, 1), Pos::new(-1, 0)],
        )
        .unwrap();
        let space = Space::of(&w);
        let c = Config::<u128>::encode(&w.modules().iter().copied().collect::<Vec<_>>()).unwrap();
        for &p in w.modules() {
            assert_eq!(space.window(c, p), w.window(p), "{p}");
        }
        assert_eq!(c.world(&space), w);
    }

    #[test]
    fn keys_round_trip_up_to_the_widest_robots() {
        let mut l: Vec<Pos> = (0..10).map(|x| Pos::new(x, 0)).collect();
        l.extend((1..9).map(|y| Pos::new(0, y)));
        let row: Vec<Pos> = (-3..15).map(|x| Pos::new(x, -7)).collect();
        let column: Vec<Pos> = (0..18).map(|y| Pos::new(5, y)).collect();
        for modules in [l, row, column, vec![Pos::new(-32768, 32767)]] {
            let c = Config::<u128>::encode(&modules).unwrap();
            let key = c.key().expect("a connected robot of at most 18 modules has a key");
            assert_eq!(Config::from_key(key), c);
            let wide = Config::<U256>::encode(&modules).unwrap();
            assert_eq!(Config::from_key(wide.key().unwrap()), wide);
            assert!(wide.positions().eq(c.positions()));
        }
    }

    proptest! {
        /// The flood fill by shifts agrees with the plain world's, for every
        /// module left out.
        #[test]
        fn connectivity_agrees_with_the_world(bits in 0u32..(1 << 20), floor: bool) {
            let cells: Vec<(i32, i32)> = (0..20)
                .filter(|i| bits >> i & 1 == 1)
                .map(|i| (i % 5 - 2, i / 5))
                .collect();
            prop_assume!(!cells.is_empty() && cells.len() <= MAX_NARROW_MODULES);
            let world = world_of(&cells, floor);
            let c = Config::<u128>::encode(&world.modules().iter().copied().collect::<Vec<_>>()).unwrap();
            for &p in world.modules() {
                prop_assert_eq!(c.connected_without(p), world.connected_without(Some(p)));
                let wide = Config::<U256>::encode(&world.modules().iter().copied().collect::<Vec<_>>()).unwrap();
                prop_assert_eq!(wide.connected_without(p), world.connected_without(Some(p)));
            }
            prop_assert_eq!(c.connected_without(Pos::new(99, 99)), world.is_connected());
        }

        /// Windows read by rows and tables agree with the plain world's,
        /// obstacles and floor included.
        #[test]
        fn windows_agree_with_the_world(bits in 0u32..(1 << 20), obstacle in 0i32..42, floor: bool) {
            let cells: Vec<(i32, i32)> = (0..20)
                .filter(|i| bits >> i & 1 == 1)
                .map(|i| (i % 5 - 2, i / 5))
                .collect();
            let o = Pos::new(obstacle % 7 - 3, obstacle / 7 - 1);
            prop_assume!(!cells.is_empty() && !cells.contains(&(o.x, o.y)));
            let world = World::new(floor, cells.iter().map(|&(x, y)| Pos::new(x, y)), [o]).unwrap();
            let space = Space::of(&world);
            let c = Config::<u128>::encode(&world.modules().iter().copied().collect::<Vec<_>>()).unwrap();
            let wide = Config::<U256>::encode(&world.modules().iter().copied().collect::<Vec<_>>()).unwrap();
            for &p in world.modules() {
                prop_assert_eq!(space.window(c, p), world.window(p));
                prop_assert_eq!(space.window(wide, p), world.window(p));
            }
        }
    }
}
