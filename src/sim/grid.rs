//! The simulator's world: a dense grid that keeps every module's window key
//! up to date as modules move, and decides connectivity locally when it can.
//!
//! A key design decision is that a move costs O(1), whatever the robot's
//! size. The grid stores each module's 50-bit key; a move changes only the
//! windows of modules within Chebyshev distance 2 of the two cells it
//! touches, so it clears one robot bit in each module around the cell left,
//! sets one in each module around the cell entered, and recomputes the
//! mover's own key (at most 3 × 25 cell reads). The connectivity rule is
//! decided from the mover's 8-neighbourhood when that is sound (see
//! [`Grid::connected_without`]) and falls back to a box search, then to a
//! search of the whole robot, only when the local test cannot decide.
//!
//! [`crate::lattice::World`] stays the plain reference; this type is tested
//! against it (unit tests here, and a separate plain model in `tests/`).

use crate::lattice::{Cell, Pos, World};
use crate::runtime::WindowKey;

/// Free cells kept around the robot when the grid is (re)allocated.
const MARGIN: i32 = 8;
/// No module in a cell.
const NONE: u32 = u32::MAX;

/// The eight neighbours in ring order N, NE, E, SE, S, SW, W, NW: each cell
/// is edge-adjacent to the next (and the last to the first).
const RING: [(i32, i32); 8] = [
    (0, 1),
    (1, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (-1, 0),
    (-1, 1),
];


/// A module's index in the grid; fixed for the whole episode (traces and
/// schedulers need identities, the model does not).
pub type ModuleId = u32;

/// The world of one episode, with incremental window keys.
///
/// **Invariant:** for every module `m`, `keys[m]` equals the window of
/// `pos[m]` as [`World::window`] would compute it.
#[derive(Clone, Debug)]
pub struct Grid {
    floor: bool,
    /// South-west corner and size of the allocated box.
    x0: i32,
    y0: i32,
    w: i32,
    h: i32,
    /// Cells of the box, row-major from the south-west corner.
    cells: Vec<Cell>,
    /// The module in each cell of the box, or `NONE`.
    ids: Vec<u32>,
    pos: Vec<Pos>,
    keys: Vec<u64>,
    sum_x: i64,
    /// Moves made so far.
    moves: u64,
    /// Whether the robot is one 4-connected group (true after any executed
    /// move if it was at the start); when false, connectivity is always
    /// decided by a global search.
    connected: bool,
    /// Search scratch: a cell is visited when its stamp equals `epoch`.
    stamp: Vec<u32>,
    epoch: u32,
    queue: Vec<usize>,
}

impl Grid {
    /// The grid of `world`; module ids follow the world's sorted order.
    pub fn new(world: &World) -> Grid {
        let (lo, hi) = world.bounds().unwrap_or((Pos::new(0, 0), Pos::new(0, 0)));
        let mut grid = Grid {
            floor: world.has_floor(),
            x0: 0,
            y0: 0,
            w: 0,
            h: 0,
            cells: Vec::new(),
            ids: Vec::new(),
            pos: world.modules().iter().copied().collect(),
            keys: Vec::new(),
            sum_x: world.modules().iter().map(|p| p.x as i64).sum(),
            moves: 0,
            connected: true,
            stamp: Vec::new(),
            epoch: 0,
            queue: Vec::new(),
        };
        let obstacles: Vec<Pos> = world.obstacles().iter().copied().collect();
        grid.allocate(
            lo.offset(-MARGIN, -MARGIN),
            hi.offset(MARGIN, MARGIN),
            &obstacles,
        );
        grid.keys = (0..grid.pos.len())
            .map(|m| grid.compute_key(grid.pos[m]).bits())
            .collect();
        grid.connected = grid.count_reachable(None) == grid.pos.len();
        grid
    }

    /// Lays the box `lo..=hi` out afresh with the current modules and the
    /// given obstacles.
    fn allocate(&mut self, lo: Pos, hi: Pos, obstacles: &[Pos]) {
        self.x0 = lo.x;
        self.y0 = lo.y;
        self.w = hi.x - lo.x + 1;
        self.h = hi.y - lo.y + 1;
        let n = (self.w * self.h) as usize;
        self.cells = vec![Cell::Empty; n];
        self.ids = vec![NONE; n];
        self.stamp = vec![0; n];
        self.epoch = 0;
        if self.floor {
            for y in self.y0..0.min(self.y0 + self.h) {
                for x in self.x0..self.x0 + self.w {
                    let i = self.index(Pos::new(x, y)).expect("inside the box");
                    self.cells[i] = Cell::Obstacle;
                }
            }
        }
        for &p in obstacles {
            if let Some(i) = self.index(p) {
                self.cells[i] = Cell::Obstacle;
            }
        }
        for m in 0..self.pos.len() {
            let i = self.index(self.pos[m]).expect("modules lie inside the box");
            self.cells[i] = Cell::Module;
            self.ids[i] = m as u32;
        }
    }

    /// Re-lays the box around the robot so that `p` lies well inside it:
    /// the new box is the bounding box of the modules, the obstacles and
    /// `p`, with a margin of half the robot's size (at least `MARGIN`).
    /// Fitting the box to the robot, rather than only growing it, keeps
    /// memory proportional to the robot when a small robot walks far; the
    /// margin keeps re-layouts rare (amortised O(1) per move).
    fn grow_to(&mut self, p: Pos) {
        let mut obstacles = Vec::new();
        for y in self.y0..self.y0 + self.h {
            for x in self.x0..self.x0 + self.w {
                let q = Pos::new(x, y);
                let below_floor = self.floor && y < 0;
                if !below_floor && self.cell(q) == Cell::Obstacle {
                    obstacles.push(q);
                }
            }
        }
        let (mut lo, mut hi) = (p, p);
        for q in self.pos.iter().chain(&obstacles) {
            lo = Pos::new(lo.x.min(q.x), lo.y.min(q.y));
            hi = Pos::new(hi.x.max(q.x), hi.y.max(q.y));
        }
        let grow = MARGIN.max((hi.x - lo.x).max(hi.y - lo.y) / 2);
        self.allocate(lo.offset(-grow, -grow), hi.offset(grow, grow), &obstacles);
    }

    fn index(&self, p: Pos) -> Option<usize> {
        let x = p.x - self.x0;
        let y = p.y - self.y0;
        if x < 0 || y < 0 || x >= self.w || y >= self.h {
            None
        } else {
            Some((y * self.w + x) as usize)
        }
    }

    /// What the cell at `p` holds.
    #[inline]
    pub fn cell(&self, p: Pos) -> Cell {
        match self.index(p) {
            Some(i) => self.cells[i],
            None if self.floor && p.y < 0 => Cell::Obstacle,
            None => Cell::Empty,
        }
    }

    /// The module standing at `p`, if any.
    pub fn module_at(&self, p: Pos) -> Option<ModuleId> {
        self.index(p).map(|i| self.ids[i]).filter(|&m| m != NONE)
    }

    /// The number of modules.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether there are no modules.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Where module `m` stands.
    #[inline]
    pub fn pos(&self, m: ModuleId) -> Pos {
        self.pos[m as usize]
    }

    /// Every module's position, by module id.
    pub fn positions(&self) -> &[Pos] {
        &self.pos
    }

    /// Module `m`'s window as it is now.
    #[inline]
    pub fn key(&self, m: ModuleId) -> WindowKey {
        WindowKey::from_bits(self.keys[m as usize]).expect("the grid keeps valid keys")
    }

    /// The sum of the modules' x-coordinates (the centre of mass times the
    /// number of modules, kept exact).
    pub fn sum_x(&self) -> i64 {
        self.sum_x
    }

    /// The moves made on this grid so far.
    pub fn moves(&self) -> u64 {
        self.moves
    }

    /// The current state as a plain [`World`].
    pub fn to_world(&self) -> World {
        let mut obstacles = Vec::new();
        for y in self.y0..self.y0 + self.h {
            for x in self.x0..self.x0 + self.w {
                let q = Pos::new(x, y);
                if !(self.floor && y < 0) && self.cell(q) == Cell::Obstacle {
                    obstacles.push(q);
                }
            }
        }
        World::new(self.floor, self.pos.iter().copied(), obstacles)
            .expect("the grid keeps modules off obstacles")
    }

    fn compute_key(&self, p: Pos) -> WindowKey {
        WindowKey::from_fn(|c, r| self.cell(p.offset(c as i32 - 2, 2 - r as i32)))
    }

    /// Whether the modules other than the one at `p` form one 4-connected
    /// group (`MODEL.md`'s connectivity rule for a move of that module).
    ///
    /// Why the local test is sound: the robot is connected before the move
    /// (`self.connected`). Any path between two other modules that passes
    /// through `p` enters and leaves it through two of its edge neighbours.
    /// If all edge neighbours of `p` are joined by a path that avoids `p`
    /// (here: through a run of occupied cells of the 8-cell ring around
    /// `p`, whose consecutive cells are edge-adjacent), that segment of the
    /// path can be replaced by it, so every pair of other modules stays
    /// joined. The second test is the same argument with paths inside a
    /// 9×9 box. When neither finds such paths, the robot may still be
    /// connected around a larger loop, so the whole robot is searched.
    pub fn connected_without(&mut self, p: Pos) -> bool {
        if !self.connected {
            return self.count_reachable(Some(p)) + 1 == self.pos.len();
        }
        let mut ring = 0u8;
        for (i, &(dx, dy)) in RING.iter().enumerate() {
            if self.cell(p.offset(dx, dy)) == Cell::Module {
                ring |= 1 << i;
            }
        }
        if crate::runtime::guard::ring_joins(ring) {
            return true;
        }
        if self.box_joins_neighbours(p, 4) {
            return true;
        }
        self.count_reachable(Some(p)) + 1 == self.pos.len()
    }

    fn next_epoch(&mut self) -> u32 {
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.stamp.fill(0);
            self.epoch = 1;
        }
        self.epoch
    }

    /// Whether the edge neighbours of `p` are joined by paths of modules
    /// that stay within distance `radius` of `p` and avoid `p`.
    fn box_joins_neighbours(&mut self, p: Pos, radius: i32) -> bool {
        let neighbours: Vec<usize> = p
            .edge_neighbours()
            .into_iter()
            .filter_map(|q| self.module_at(q).map(|_| self.index(q).expect("a module")))
            .collect();
        let Some(&start) = neighbours.first() else {
            return true;
        };
        let skip = self.index(p);
        let epoch = self.flood(start, skip, |r| {
            (r.x - p.x).abs() <= radius && (r.y - p.y).abs() <= radius
        });
        neighbours.iter().all(|&i| self.stamp[i] == epoch)
    }

    /// Stamps, with a fresh epoch, every module cell reachable from cell
    /// `start` by edge steps over modules, leaving out cell `skip` and
    /// cells outside `within`; returns the epoch. The queue ends holding
    /// exactly the stamped cells.
    fn flood(&mut self, start: usize, skip: Option<usize>, within: impl Fn(Pos) -> bool) -> u32 {
        let epoch = self.next_epoch();
        self.queue.clear();
        self.queue.push(start);
        self.stamp[start] = epoch;
        let mut head = 0;
        while head < self.queue.len() {
            let i = self.queue[head];
            head += 1;
            let q = self.pos_of_index(i);
            for r in q.edge_neighbours() {
                if !within(r) {
                    continue;
                }
                if let Some(j) = self.index(r) {
                    if Some(j) != skip && self.ids[j] != NONE && self.stamp[j] != epoch {
                        self.stamp[j] = epoch;
                        self.queue.push(j);
                    }
                }
            }
        }
        epoch
    }

    fn pos_of_index(&self, i: usize) -> Pos {
        let i = i as i32;
        Pos::new(self.x0 + i % self.w, self.y0 + i / self.w)
    }

    /// How many modules (other than the one at `without`) are reachable from
    /// the first other module by edge steps over modules.
    fn count_reachable(&mut self, without: Option<Pos>) -> usize {
        let skip = without.and_then(|p| self.index(p));
        let Some(start) = self
            .pos
            .iter()
            .filter_map(|&q| self.index(q))
            .find(|&i| Some(i) != skip)
        else {
            return 0;
        };
        self.flood(start, skip, |_| true);
        self.queue.len()
    }

    /// Moves module `m` to the empty cell `to` and updates every key that
    /// sees either cell. Callers check legality first.
    pub fn relocate(&mut self, m: ModuleId, to: Pos) {
        if self.index(to).is_none_or(|_| !self.well_inside(to)) {
            self.grow_to(to);
        }
        let from = self.pos(m);
        // Modules around `from` no longer see a robot there.
        let _ = self.touch_around(from, m, false);
        let fi = self.index(from).expect("a module's cell is inside the box");
        self.cells[fi] = Cell::Empty;
        self.ids[fi] = NONE;
        let ti = self.index(to).expect("grown to hold the target");
        self.cells[ti] = Cell::Module;
        self.ids[ti] = m;
        self.pos[m as usize] = to;
        self.sum_x += (to.x - from.x) as i64;
        self.moves += 1;
        // Modules around `to` now see one, and the mover sees them.
        self.keys[m as usize] = self.touch_around(to, m, true);
    }

    /// Whether `p` is at least two cells inside the box, so that its whole
    /// window lies in the box. Every module's cell is: the box starts with
    /// a margin of `MARGIN` and is re-laid whenever a target is not.
    fn well_inside(&self, p: Pos) -> bool {
        p.x >= self.x0 + 2
            && p.y >= self.y0 + 2
            && p.x < self.x0 + self.w - 2
            && p.y < self.y0 + self.h - 2
    }

    /// Sets (`robot`) or clears the robot bit for cell `c` in the key of
    /// every module other than `mover` within distance 2 of `c`, and
    /// returns the key a module at `c` would have (the cells around `c` as
    /// they are now). `c` is well inside the box, so its whole window is.
    fn touch_around(&mut self, c: Pos, mover: ModuleId, robot: bool) -> u64 {
        let base = self
            .index(c)
            .expect("a module's cell is well inside the box") as isize;
        let w = self.w as isize;
        let mut own = 1u64 << (2 * crate::runtime::CENTRE);
        for &(dx, dy, seen_at, seen_from) in &WINDOW {
            let i = (base + dy as isize * w + dx as isize) as usize;
            own |= match self.cells[i] {
                Cell::Empty => 0,
                Cell::Module => 1,
                Cell::Obstacle => 2,
            } << (2 * seen_at);
            let j = self.ids[i];
            if j == NONE || j == mover {
                continue;
            }
            // Seen from the module at c + (dx, dy), c is at (-dx, -dy).
            let bit = 1u64 << (2 * seen_from);
            let key = &mut self.keys[j as usize];
            if robot {
                *key |= bit;
            } else {
                *key &= !bit;
            }
        }
        own
    }
}

/// The 24 cells of a window around its centre: `(dx, dy, k, k')`, where k
/// is the cell's index seen from the centre and k' the centre's index seen
/// from the cell.
const WINDOW: [(i32, i32, usize, usize); 24] = window_table();

const fn window_table() -> [(i32, i32, usize, usize); 24] {
    let mut out = [(0, 0, 0, 0); 24];
    let mut n = 0;
    let mut dy = -2;
    while dy <= 2 {
        let mut dx = -2;
        while dx <= 2 {
            if dx != 0 || dy != 0 {
                let at = WindowKey::cell_index((dx + 2) as usize, (2 - dy) as usize);
                let from = WindowKey::cell_index((2 - dx) as usize, (2 + dy) as usize);
                out[n] = (dx, dy, at, from);
                n += 1;
            }
            dx += 1;
        }
        dy += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::test_world;

    fn assert_keys_match(grid: &Grid) {
        let world = grid.to_world();
        for m in 0..grid.len() as u32 {
            assert_eq!(grid.key(m), world.window(grid.pos(m)), "module {m}");
        }
    }

    #[test]
    fn ring_table_joins_runs_only() {
        use crate::runtime::guard::ring_joins;
        // N and S alone: two runs.
        assert!(!ring_joins(0b0001_0001));
        // N, NE, E: one run.
        assert!(ring_joins(0b0000_0111));
        // N and W joined through NW (bit 7 wraps to bit 0).
        assert!(ring_joins(0b1100_0001));
        // Corners alone never matter.
        assert!(ring_joins(0b1010_1010));
        assert!(ring_joins(0));
        assert!(ring_joins(255));
    }

    #[test]
    fn keys_follow_moves_and_growth() {
        let world = test_world(
            "
            o#.
            ooo
            ===",
        );
        let mut grid = Grid::new(&world);
        assert_keys_match(&grid);
        let m = grid.module_at(Pos::new(2, 0)).unwrap();
        // Far east, beyond the box: the grid grows and keeps every key.
        grid.relocate(m, Pos::new(40, 3));
        assert_keys_match(&grid);
        grid.relocate(m, Pos::new(3, 0));
        assert_keys_match(&grid);
        assert_eq!(grid.sum_x(), 4, "0 + 1 + 0 + 3");
        assert_eq!(grid.to_world().obstacles().len(), 1);
        // A small robot walking far east: the box follows it instead of
        // growing without bound.
        let mut grid = Grid::new(&World::rectangle(1, 2));
        for x in 2..400 {
            let back = grid.module_at(Pos::new(x - 2, 0)).unwrap();
            grid.relocate(back, Pos::new(x, 0));
        }
        assert_keys_match(&grid);
        assert!(grid.w < 60, "the box is {} wide", grid.w);
    }

    #[test]
    fn connectivity_agrees_with_the_reference() {
        let pics = [
            "
            ooo.
            o.o.
            o.o.
            ====",
            "
            ooooo
            o...o
            o.o.o
            o.ooo
            =====",
            "
            .o.
            ooo
            .o.",
            "
            o.o
            ooo",
        ];
        for pic in pics {
            let world = test_world(pic);
            let mut grid = Grid::new(&world);
            for &p in world.modules() {
                assert_eq!(
                    grid.connected_without(p),
                    world.connected_without(Some(p)),
                    "{pic} without {p}"
                );
            }
        }
        // A disconnected start world: every removal is searched globally.
        let world = test_world("o.o");
        let mut grid = Grid::new(&world);
        assert_eq!(
            grid.connected_without(Pos::new(0, 0)),
            world.connected_without(Some(Pos::new(0, 0)))
        );
    }

    /// A hollow square of side `side`, less the modules in `gaps`.
    fn hollow(side: i32, gaps: &[Pos]) -> World {
        let modules = (0..side)
            .flat_map(|x| (0..side).map(move |y| Pos::new(x, y)))
            .filter(|p| p.x == 0 || p.y == 0 || p.x == side - 1 || p.y == side - 1)
            .filter(|p| !gaps.contains(p));
        World::new(true, modules, []).unwrap()
    }

    #[test]
    fn big_loops_fall_back_to_the_global_search() {
        // Removing a side module of a 12 × 12 ring: neither the 8-cell ring
        // nor the 9 × 9 box joins its two neighbours, but the loop does.
        for world in [hollow(12, &[]), hollow(12, &[Pos::new(5, 0)])] {
            let mut grid = Grid::new(&world);
            for &p in world.modules() {
                assert_eq!(
                    grid.connected_without(p),
                    world.connected_without(Some(p)),
                    "without {p}"
                );
            }
        }
        let mut grid = Grid::new(&hollow(12, &[]));
        assert!(grid.connected_without(Pos::new(6, 11)));
        let mut cut = Grid::new(&hollow(12, &[Pos::new(5, 0)]));
        assert!(!cut.connected_without(Pos::new(6, 11)));
    }

    proptest::proptest! {
        #[test]
        fn connectivity_agrees_on_random_polyominoes(
            steps in proptest::collection::vec((0usize..1000, 0u8..4), 1..120),
        ) {
            // Grow a polyomino by random edge steps inside a 16 × 16 box.
            let mut cells = vec![Pos::new(0, 0)];
            for (pick, d) in steps {
                let base = cells[pick % cells.len()];
                let next = base.edge_neighbours()[d as usize];
                if (0..16).contains(&next.x) && (0..16).contains(&next.y) && !cells.contains(&next) {
                    cells.push(next);
                }
            }
            let world = World::new(true, cells.iter().copied(), []).unwrap();
            let mut grid = Grid::new(&world);
            for &p in world.modules() {
                proptest::prop_assert_eq!(
                    grid.connected_without(p),
                    world.connected_without(Some(p)),
                    "without {}", p
                );
            }
        }
    }
}
