//! Move legality, clause by clause as `MODEL.md` ("Moves and labels") states
//! it.
//!
//! The order of the checks is part of the contract, because it decides which
//! reason a rejected move reports: the target first, then the substrate or
//! pivot, then connectivity. The simulator relies on the same order to tell a
//! `blocked` move (any local reason) from a `disconnected` one.

use std::fmt;
use std::sync::OnceLock;

use super::{Cell, Label, Pos, WindowKey, World};

/// Why a move is not legal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Illegal {
    /// STAY is not a move.
    Stay,
    /// There is no module at the start cell.
    NotAModule,
    /// The target cell is not empty.
    TargetNotEmpty(Cell),
    /// A slide with no module substrate on either side.
    NoSubstrate,
    /// A convex transition with no free swing cell and module pivot in
    /// either order.
    NoPivot,
    /// The other modules would not form one 4-connected group.
    Disconnects,
}

impl Illegal {
    /// Whether the move fails a local rule (the simulator's `blocked`)
    /// rather than the global connectivity rule.
    pub fn is_local(self) -> bool {
        !matches!(self, Illegal::Disconnects)
    }
}

impl fmt::Display for Illegal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Illegal::Stay => f.write_str("STAY is not a move"),
            Illegal::NotAModule => f.write_str("there is no module there"),
            Illegal::TargetNotEmpty(Cell::Module) => {
                f.write_str("target occupied: a module is there")
            }
            Illegal::TargetNotEmpty(_) => f.write_str("target occupied: an obstacle is there"),
            Illegal::NoSubstrate => f.write_str(
                "no substrate: a slide needs modules beside both the start and the target cell, on the same side",
            ),
            Illegal::NoPivot => f.write_str(
                "no pivot: a convex transition needs an empty cell to swing through and a module to pivot on",
            ),
            Illegal::Disconnects => {
                f.write_str("would disconnect: the other modules would not stay one 4-connected group")
            }
        }
    }
}

/// The local rules of a move in direction `dir`, given the cells around the
/// mover as a function of the offset `(dx, dy)` (y north, |dx|, |dy| ≤ 1).
///
/// Works on anything that can answer for the 8-neighbourhood: a [`World`],
/// a window key, a simulator's grid.
pub fn check_local(cell: impl Fn(i32, i32) -> Cell, dir: Label) -> Result<(), Illegal> {
    let Some((a, b)) = dir.components() else {
        return Err(Illegal::Stay);
    };
    let (dx, dy) = dir.delta();
    let target = cell(dx, dy);
    if target != Cell::Empty {
        return Err(Illegal::TargetNotEmpty(target));
    }
    if dir.is_cardinal() {
        // Slide: for a perpendicular e, p+e and p+d+e are both modules.
        let substrate = [a, b].into_iter().any(|e| {
            let (ex, ey) = e.delta();
            cell(ex, ey) == Cell::Module && cell(dx + ex, dy + ey) == Cell::Module
        });
        if substrate {
            Ok(())
        } else {
            Err(Illegal::NoSubstrate)
        }
    } else {
        // Convex transition d = first + second: p+first empty (swung
        // through), p+second a module (the pivot).
        let pivot = [(a, b), (b, a)].into_iter().any(|(first, second)| {
            let (fx, fy) = first.delta();
            let (sx, sy) = second.delta();
            cell(fx, fy) == Cell::Empty && cell(sx, sy) == Cell::Module
        });
        if pivot {
            Ok(())
        } else {
            Err(Illegal::NoPivot)
        }
    }
}

/// The directions that pass the local rules in the window `key` (bit i for
/// `Label::DIRECTIONS[i]`): one lookup in a table filled by
/// [`check_local`] itself, indexed by the key's 18 bits of the 3×3 block
/// (its three middle columns' middle rows lie at bits 12..18, 22..28 and
/// 32..38 of the key), so the planner and the verifier ask it per module
/// for the price of three shifts.
pub fn legal_directions(key: WindowKey) -> u8 {
    static TABLE: OnceLock<Vec<u8>> = OnceLock::new();
    let table = TABLE.get_or_init(|| {
        (0..1usize << 18)
            .map(|block| {
                // Column dx + 1 of the block, row 1 − dy (north first),
                // two bits a cell: robot, then obstacle.
                let cell = |dx: i32, dy: i32| -> Cell {
                    match block >> (6 * (dx + 1) + 2 * (1 - dy)) & 3 {
                        1 => Cell::Module,
                        2 => Cell::Obstacle,
                        _ => Cell::Empty,
                    }
                };
                Label::DIRECTIONS
                    .iter()
                    .enumerate()
                    .filter(|&(_, &d)| check_local(cell, d).is_ok())
                    .fold(0u8, |acc, (i, _)| acc | 1 << i)
            })
            .collect()
    });
    let bits = key.bits();
    let block = (bits >> 12 & 63) | (bits >> 22 & 63) << 6 | (bits >> 32 & 63) << 12;
    table[block as usize]
}

/// The modules of `world` that have at least one legal move (every rule of
/// `MODEL.md`, connectivity included), in the world's module order: who
/// could have moved where a robot is stuck or trapped.
pub fn movable(world: &World) -> Vec<Pos> {
    world
        .modules()
        .iter()
        .copied()
        .filter(|&p| {
            Label::DIRECTIONS
                .iter()
                .any(|&d| check_move(world, p, d).is_ok())
        })
        .collect()
}

/// Whether the module at `from` may move in direction `dir` in `world`: all
/// of `MODEL.md`'s rules, connectivity last.
pub fn check_move(world: &World, from: Pos, dir: Label) -> Result<(), Illegal> {
    if world.cell(from) != Cell::Module {
        return Err(Illegal::NotAModule);
    }
    check_local(|dx, dy| world.cell(from.offset(dx, dy)), dir)?;
    if !world.connected_without(Some(from)) {
        return Err(Illegal::Disconnects);
    }
    Ok(())
}

impl World {
    /// Checks the move and, if it is legal, makes it; returns the target.
    pub fn make_move(&mut self, from: Pos, dir: Label) -> Result<Pos, Illegal> {
        check_move(self, from, dir)?;
        let to = from.step(dir);
        self.relocate(from, to);
        Ok(to)
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn movable_lists_the_modules_with_a_legal_move() {
        // A lone module has nothing to slide along or swing around; each of
        // a pair on the floor can swing over the other.
        let lone = World::rectangle(1, 1);
        assert!(movable(&lone).is_empty());
        let pair = World::rectangle(1, 2);
        assert_eq!(movable(&pair), pair.modules().iter().copied().collect::<Vec<_>>());
    }

    use super::super::test_world;
    use super::*;

    proptest::proptest! {
        /// The block table answers what `check_local` answers on the
        /// window, for every direction.
        #[test]
        fn legal_directions_are_check_locals(cells in proptest::collection::vec(0u8..3, 24)) {
            let mut key = WindowKey::LONE;
            let mut it = cells.iter();
            for k in (0..25).filter(|&k| k != 12) {
                let cell = [Cell::Empty, Cell::Module, Cell::Obstacle][*it.next().unwrap() as usize];
                key = key.with_cell(k, cell);
            }
            let cell = |dx: i32, dy: i32| key.at(dx, dy).unwrap_or(Cell::Empty);
            for (i, &d) in Label::DIRECTIONS.iter().enumerate() {
                proptest::prop_assert_eq!(legal_directions(key) >> i & 1 == 1, check_local(cell, d).is_ok());
            }
        }
    }

    /// The module drawn as `A` in a test picture.
    fn a(w: &str) -> (World, Pos) {
        let world = test_world(w);
        let a = super::super::picture::test_named(w, 'A');
        (world, a)
    }

    #[test]
    fn slide_needs_substrate_on_one_side() {
        // A slides east along the row below it.
        let (w, p) = a("
            A.
            oo
            ==");
        assert_eq!(check_move(&w, p, Label::E), Ok(()));
        // Only the cell below A, not below the target: no substrate.
        let (w, p) = a("
            A.
            o.
            ==");
        assert_eq!(check_move(&w, p, Label::E), Err(Illegal::NoSubstrate));
        // Substrate above works as well as below (perpendicular e = N).
        let (w, p) = a("
            oo
            A.
            ==");
        assert_eq!(check_move(&w, p, Label::E), Ok(()));
    }

    #[test]
    fn obstacles_are_never_substrate_nor_pivot() {
        // The floor is an obstacle: a module on the floor cannot slide on it.
        let (w, p) = a("
            Ao.
            ===");
        assert_eq!(check_move(&w, p, Label::W), Err(Illegal::NoSubstrate));
        let (w, p) = a("
            A.
            ##
            oo
            ==");
        assert_eq!(check_move(&w, p, Label::E), Err(Illegal::NoSubstrate));
        // A NE move around an obstacle at p+E has no pivot.
        let (w, p) = a("
            ..
            A#
            oo
            ==");
        assert_eq!(check_move(&w, p, Label::NE), Err(Illegal::NoPivot));
    }

    #[test]
    fn target_must_be_empty() {
        let (w, p) = a("
            Ao
            oo
            ==");
        assert_eq!(
            check_move(&w, p, Label::E),
            Err(Illegal::TargetNotEmpty(Cell::Module))
        );
        let (w, p) = a("
            A#
            oo
            ==");
        assert_eq!(
            check_move(&w, p, Label::E),
            Err(Illegal::TargetNotEmpty(Cell::Obstacle))
        );
        let (w, p) = a("
            oA
            ==");
        assert_eq!(
            check_move(&w, p, Label::S),
            Err(Illegal::TargetNotEmpty(Cell::Obstacle)),
            "the floor is an obstacle"
        );
    }

    #[test]
    fn convex_transition_swings_through_an_empty_cell_around_a_pivot() {
        // MODEL.md's example: NE around a pivot at p+E swings through p+N and
        // lands on top of the pivot.
        let (w, p) = a("
            ...
            Ao.
            ooo
            ===");
        assert_eq!(check_move(&w, p, Label::NE), Ok(()));
        // The other order: pivot at p+N, swing through p+E.
        let (w, p) = a("
            oo..
            oA..
            oooo
            ====");
        assert_eq!(check_move(&w, p, Label::NE), Ok(()));
        // Both p+N and p+E full: nothing to swing through.
        let (w, p) = a("
            o.
            Ao
            oo
            ==");
        assert_eq!(check_move(&w, p, Label::NE), Err(Illegal::NoPivot));
        // Both empty: nothing to pivot on.
        let (w, p) = a("
            ..
            A.
            oo
            ==");
        assert_eq!(check_move(&w, p, Label::NE), Err(Illegal::NoPivot));
    }

    #[test]
    fn every_diagonal_has_both_orders() {
        // A lone pair: the mover swings around its one neighbour in every
        // diagonal direction that ends next to it.
        let (w, p) = a("
            ...
            .A.
            .o.
            ...");
        assert_eq!(check_move(&w, p, Label::SE), Ok(()));
        assert_eq!(check_move(&w, p, Label::SW), Ok(()));
        assert_eq!(check_move(&w, p, Label::NE), Err(Illegal::NoPivot));
        assert_eq!(check_move(&w, p, Label::NW), Err(Illegal::NoPivot));
    }

    #[test]
    fn connectivity_counts_the_other_modules_only() {
        // A is the bridge between the two halves: moving it disconnects.
        let (w, p) = a("
            ...
            oAo
            o.o
            ===");
        assert_eq!(check_move(&w, p, Label::N), Err(Illegal::NoSubstrate));
        let (w, p) = a("
            ...
            oAo
            ooo
            o.o
            ===");
        // NE swings through p+N around the pivot p+E: local rules pass, but
        // the rest stays connected through the bottom row.
        assert_eq!(check_move(&w, p, Label::NE), Ok(()));
        let (w, p) = a("
            ooo.
            A.o.
            o.o.
            ====");
        // A's moving cuts the module below it from the rest.
        assert_eq!(check_move(&w, p, Label::E), Err(Illegal::Disconnects));
        assert!(!Illegal::Disconnects.is_local());
    }

    #[test]
    fn stay_and_no_module_are_refused() {
        let (w, p) = a("
            A
            =");
        assert_eq!(check_move(&w, p, Label::Stay), Err(Illegal::Stay));
        assert_eq!(
            check_move(&w, Pos::new(5, 5), Label::E),
            Err(Illegal::NotAModule)
        );
    }

    #[test]
    fn make_move_moves_only_legal_moves() {
        let (mut w, p) = a("
            A.
            oo
            ==");
        assert_eq!(w.make_move(p, Label::E), Ok(p.step(Label::E)));
        assert_eq!(w.cell(p), Cell::Empty);
        assert_eq!(w.cell(p.step(Label::E)), Cell::Module);
        let before = w.clone();
        assert_eq!(w.make_move(p, Label::E), Err(Illegal::NotAModule));
        assert_eq!(w, before);
    }
}
