//! The breadth-first search over every scheduling order.
//!
//! A state is a configuration of the modules; from it, any module whose
//! decision is a move legal under `MODEL.md` (connectivity included) may
//! move next. That asynchronous closure holds every state that any turn
//! order of the episode rules reaches (a round is a sequence of such single
//! moves), so its windows include all of theirs; it may hold a few more,
//! which only makes the compiled table agree with the model on more windows.
//!
//! A key design decision is that states are taken up to translation when
//! nothing but the floor is fixed (no listed obstacles): a gait that rolls
//! east revisits the same shapes, and without this the search never ends.
//! The floor fixes y, so only x is normalised then. With listed obstacles the
//! positions are kept as they are. The search stops at a state bound, and
//! says so: the number of states grows fast beyond 3×4 rectangles.

use std::collections::{BTreeSet, HashSet, VecDeque};

use crate::lattice::{check_move, Pos, World};
use crate::runtime::{Controller, Label, WindowKey};

/// What the search over one start world found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OrdersReport {
    /// Distinct states explored (the start included).
    pub states: usize,
    /// Whether the search ran out of states (`false`: the bound was hit
    /// and the windows are those of the states explored so far).
    pub complete: bool,
}

/// Explores every state reachable from `start` by moves `controller`
/// decides, up to `state_bound` states, adding every window any module sees
/// in them to `windows`.
pub fn explore_orders(
    start: &World,
    controller: &dyn Controller,
    state_bound: usize,
    windows: &mut BTreeSet<WindowKey>,
) -> OrdersReport {
    let translate = start.obstacles().is_empty();
    let mut seen: HashSet<Vec<Pos>> = HashSet::new();
    let mut queue: VecDeque<World> = VecDeque::new();
    let first = normalise(start, translate);
    seen.insert(first.modules().iter().copied().collect());
    queue.push_back(first);
    let mut complete = true;
    while let Some(world) = queue.pop_front() {
        for &p in world.modules() {
            let key = world.window(p);
            windows.insert(key);
            let dir = controller.decide(key);
            if dir == Label::Stay || check_move(&world, p, dir).is_err() {
                continue;
            }
            let mut next = world.clone();
            next.make_move(p, dir).expect("the move was checked");
            let next = normalise(&next, translate);
            let state: Vec<Pos> = next.modules().iter().copied().collect();
            if seen.contains(&state) {
                continue;
            }
            if seen.len() >= state_bound {
                complete = false;
                continue;
            }
            seen.insert(state);
            queue.push_back(next);
        }
    }
    OrdersReport {
        states: seen.len(),
        complete,
    }
}

/// The world shifted so that its westmost module is at x = 0 (and, without
/// a floor, its southmost at y = 0), when `translate`.
fn normalise(world: &World, translate: bool) -> World {
    if !translate {
        return world.clone();
    }
    let min_x = world.modules().iter().map(|p| p.x).min().unwrap_or(0);
    let min_y = if world.has_floor() {
        0
    } else {
        world.modules().iter().map(|p| p.y).min().unwrap_or(0)
    };
    let modules = world.modules().iter().map(|p| p.offset(-min_x, -min_y));
    World::new(world.has_floor(), modules, []).expect("a translate of a world is a world")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::FnController;

    #[test]
    fn a_rolling_pair_is_a_small_closed_space() {
        // Every module swings NE over an east neighbour or drops SE off it:
        // a 1×2 pair on the floor rolls east forever, which up to
        // translation is a handful of states.
        let roll = FnController(|k: WindowKey| {
            use crate::runtime::Cell::Module;
            if k.at(1, 0) == Some(Module) {
                Label::NE
            } else if k.at(0, -1) == Some(Module) {
                Label::SE
            } else {
                Label::Stay
            }
        });
        let mut windows = BTreeSet::new();
        let report = explore_orders(&World::rectangle(1, 2), &roll, 100, &mut windows);
        assert!(report.complete);
        // Side by side, then one on top of the other.
        assert_eq!(report.states, 2);
        assert_eq!(windows.len(), 4, "two windows per state");
        // A bound of one state stops at the start and says so.
        let mut few = BTreeSet::new();
        let capped = explore_orders(&World::rectangle(1, 2), &roll, 1, &mut few);
        assert_eq!(
            capped,
            OrdersReport {
                states: 1,
                complete: false
            }
        );
        assert_eq!(few.len(), 2);
    }

    #[test]
    fn translation_is_kept_when_obstacles_are_listed() {
        let world = World::new(true, [Pos::new(3, 0)], [Pos::new(0, 0)]).unwrap();
        assert_eq!(normalise(&world, false), world);
        let free = World::new(false, [Pos::new(3, 2), Pos::new(4, 2)], []).unwrap();
        let n = normalise(&free, true);
        assert_eq!(
            n.modules().iter().copied().collect::<Vec<_>>(),
            [Pos::new(0, 0), Pos::new(1, 0)]
        );
    }
}
