//! Worlds: the listed modules and obstacles of Z², and an optional floor.
//!
//! Sets are `BTreeSet`s so that every iteration (traces, samples, pictures)
//! is in a fixed order: lrc's artefacts are byte-identical for the same
//! input. The simulator keeps its own grid for speed; this type is the plain
//! reference.

use std::collections::{BTreeSet, VecDeque};
use std::fmt;

use super::{Cell, Label, WindowKey};

/// A lattice point; x grows to the east, y to the north.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Pos {
    pub x: i32,
    pub y: i32,
}

impl Pos {
    pub const fn new(x: i32, y: i32) -> Pos {
        Pos { x, y }
    }

    /// The neighbouring point in direction `dir` (itself for STAY).
    pub const fn step(self, dir: Label) -> Pos {
        let (dx, dy) = dir.delta();
        Pos::new(self.x + dx, self.y + dy)
    }

    /// The point displaced by `(dx, dy)`.
    pub const fn offset(self, dx: i32, dy: i32) -> Pos {
        Pos::new(self.x + dx, self.y + dy)
    }

    /// The four edge neighbours, N, E, S, W.
    pub fn edge_neighbours(self) -> [Pos; 4] {
        [
            self.step(Label::N),
            self.step(Label::E),
            self.step(Label::S),
            self.step(Label::W),
        ]
    }
}

impl fmt::Display for Pos {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

/// Why a set of modules and obstacles is not a world.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum WorldError {
    #[error("module at {0} stands on an obstacle")]
    ModuleOnObstacle(Pos),
    #[error("module at {0} is under the floor (y < 0)")]
    ModuleUnderFloor(Pos),
}

/// A world of `MODEL.md`: listed modules and obstacles, optionally a floor
/// that makes every cell with y < 0 an obstacle.
///
/// **Invariant:** no module stands on an obstacle or under the floor. A world
/// need not be connected (the checker and the simulator test that).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct World {
    floor: bool,
    modules: BTreeSet<Pos>,
    obstacles: BTreeSet<Pos>,
}

impl World {
    /// Builds a world, refusing modules on obstacles or under the floor.
    /// Listed obstacles under the floor are kept (they change nothing).
    pub fn new(
        floor: bool,
        modules: impl IntoIterator<Item = Pos>,
        obstacles: impl IntoIterator<Item = Pos>,
    ) -> Result<World, WorldError> {
        let world = World {
            floor,
            modules: modules.into_iter().collect(),
            obstacles: obstacles.into_iter().collect(),
        };
        for &p in &world.modules {
            if world.obstacles.contains(&p) {
                return Err(WorldError::ModuleOnObstacle(p));
            }
            if floor && p.y < 0 {
                return Err(WorldError::ModuleUnderFloor(p));
            }
        }
        Ok(world)
    }

    /// A `rows × cols` rectangle of modules on a floor, its south-west
    /// corner at (0, 0).
    pub fn rectangle(rows: u32, cols: u32) -> World {
        let modules = (0..cols as i32).flat_map(|x| (0..rows as i32).map(move |y| Pos::new(x, y)));
        World::new(true, modules, []).expect("a rectangle above the floor is a world")
    }

    pub fn has_floor(&self) -> bool {
        self.floor
    }

    /// The modules, sorted by x then y.
    pub fn modules(&self) -> &BTreeSet<Pos> {
        &self.modules
    }

    /// The listed obstacles (the floor is not listed), sorted by x then y.
    pub fn obstacles(&self) -> &BTreeSet<Pos> {
        &self.obstacles
    }

    /// What the cell at `p` holds.
    pub fn cell(&self, p: Pos) -> Cell {
        if self.modules.contains(&p) {
            Cell::Module
        } else if self.obstacles.contains(&p) || (self.floor && p.y < 0) {
            Cell::Obstacle
        } else {
            Cell::Empty
        }
    }

    /// The window of a module at `p` (the centre reads as a module even if
    /// `p` holds none, which is how a module sees itself).
    pub fn window(&self, p: Pos) -> WindowKey {
        WindowKey::from_fn(|c, r| self.cell(p.offset(c as i32 - 2, 2 - r as i32)))
    }

    /// The x-coordinate of the modules' centre of mass (0 for no modules).
    pub fn centre_of_mass_x(&self) -> f64 {
        if self.modules.is_empty() {
            return 0.0;
        }
        let sum: i64 = self.modules.iter().map(|p| p.x as i64).sum();
        sum as f64 / self.modules.len() as f64
    }

    /// Whether the modules, leaving out `without`, form one 4-connected
    /// group. Obstacles never connect modules; no modules at all count as
    /// connected.
    pub fn connected_without(&self, without: Option<Pos>) -> bool {
        let mut rest = self.modules.clone();
        if let Some(w) = without {
            rest.remove(&w);
        }
        let Some(&start) = rest.iter().next() else {
            return true;
        };
        let mut seen = BTreeSet::from([start]);
        let mut queue = VecDeque::from([start]);
        while let Some(p) = queue.pop_front() {
            for q in p.edge_neighbours() {
                if rest.contains(&q) && seen.insert(q) {
                    queue.push_back(q);
                }
            }
        }
        seen.len() == rest.len()
    }

    /// Whether all modules form one 4-connected group.
    pub fn is_connected(&self) -> bool {
        self.connected_without(None)
    }

    /// Moves the module at `from` to `to` without any check: callers check
    /// legality first ([`super::check_move`]).
    pub(crate) fn relocate(&mut self, from: Pos, to: Pos) {
        let was = self.modules.remove(&from);
        debug_assert!(was, "no module at {from}");
        self.modules.insert(to);
    }

    /// The bounding box `(min, max)` of modules and listed obstacles.
    pub fn bounds(&self) -> Option<(Pos, Pos)> {
        let mut it = self.modules.iter().chain(self.obstacles.iter());
        let first = *it.next()?;
        let (mut lo, mut hi) = (first, first);
        for p in it {
            lo = Pos::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Pos::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        Some((lo, hi))
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_world;
    use super::*;

    #[test]
    fn cells_outside_the_lists_are_empty_or_floor() {
        let w = test_world(
            "
            o#
            oo
            ==",
        );
        assert_eq!(w.cell(Pos::new(0, 1)), Cell::Module);
        assert_eq!(w.cell(Pos::new(1, 1)), Cell::Obstacle);
        assert_eq!(w.cell(Pos::new(2, 1)), Cell::Empty);
        assert_eq!(w.cell(Pos::new(-5, 7)), Cell::Empty);
        // Under the floor every cell is an obstacle, listed or not.
        assert_eq!(w.cell(Pos::new(40, -1)), Cell::Obstacle);
        assert_eq!(w.cell(Pos::new(0, -3)), Cell::Obstacle);
        // Without a floor the same cell is empty.
        let nf = World::new(false, [Pos::new(0, 0)], []).unwrap();
        assert_eq!(nf.cell(Pos::new(0, -1)), Cell::Empty);
    }

    #[test]
    fn no_module_on_an_obstacle_or_under_the_floor() {
        assert_eq!(
            World::new(true, [Pos::new(0, -1)], []),
            Err(WorldError::ModuleUnderFloor(Pos::new(0, -1)))
        );
        assert_eq!(
            World::new(false, [Pos::new(2, 2)], [Pos::new(2, 2)]),
            Err(WorldError::ModuleOnObstacle(Pos::new(2, 2)))
        );
    }

    #[test]
    fn the_window_is_columns_west_to_east_rows_north_to_south() {
        // A module two to the east, an obstacle one to the north-west.
        let w = World::new(
            true,
            [Pos::new(0, 0), Pos::new(1, 0), Pos::new(2, 0)],
            [Pos::new(-1, 1)],
        )
        .unwrap();
        let key = w.window(Pos::new(0, 0));
        assert_eq!(
            key.to_string(),
            ".....\n.#...\n..@oo\n#####\n#####",
            "the floor fills rows y = -1 and y = -2"
        );
        assert_eq!(key.at(2, 0), Some(Cell::Module));
        assert_eq!(key.at(-1, 1), Some(Cell::Obstacle));
        // Features: cell k = 5c + r; robot bit 2k, obstacle bit 2k + 1.
        let k_east2 = 5 * 4 + 2;
        assert_ne!(key.bits() & (1 << (2 * k_east2)), 0);
        let k_nw = 5 + 1;
        assert_ne!(key.bits() & (1 << (2 * k_nw + 1)), 0);
        assert_eq!(key.bits() & (1 << (2 * 12 + 1)), 0, "centre is ROBOT");
    }

    #[test]
    fn connectivity_is_by_edges_and_obstacles_do_not_connect() {
        let diagonal = test_world(
            "
            .o
            o.",
        );
        assert!(!diagonal.is_connected(), "corners do not connect");
        let bridged = test_world(
            "
            o#o",
        );
        assert!(!bridged.is_connected(), "an obstacle does not connect");
        let line = test_world(
            "
            ooo",
        );
        assert!(line.is_connected());
        assert!(!line.connected_without(Some(Pos::new(1, 0))));
        assert!(line.connected_without(Some(Pos::new(0, 0))));
    }

    #[test]
    fn rectangle_and_centre_of_mass() {
        let r = World::rectangle(2, 3);
        assert_eq!(r.modules().len(), 6);
        assert!(r.has_floor());
        assert_eq!(r.centre_of_mass_x(), 1.0);
        assert_eq!(r.bounds(), Some((Pos::new(0, 0), Pos::new(2, 1))));
    }
}
