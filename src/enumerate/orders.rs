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
//! The floor fixes y, so only x is normalised then. With listed obstacles (a
//! course) a shape at another x sees other obstacles, so positions are kept
//! as they are, and the goal bounds the search instead: a state whose centre
//! of mass has advanced by the start's goal distance ends every episode
//! through it (`success`), so it is neither expanded nor read. The states
//! are then those of the robot between its start and its goal. The search
//! stops at a state bound, and says so: the number of states grows fast
//! beyond 3×4 rectangles.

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
/// in them to `windows`. With listed obstacles, states whose centre of mass
/// has advanced by `goal_dx` cells are the episodes' ends: counted, not
/// expanded, their windows not read.
pub fn explore_orders(
    start: &World,
    goal_dx: u32,
    controller: &dyn Controller,
    state_bound: usize,
    windows: &mut BTreeSet<WindowKey>,
) -> OrdersReport {
    let translate = start.obstacles().is_empty();
    let sum_x = |w: &World| w.modules().iter().map(|p| p.x as i64).sum::<i64>();
    let goal_sum = sum_x(start) + goal_dx as i64 * start.modules().len() as i64;
    let mut seen: HashSet<Vec<Pos>> = HashSet::new();
    let mut queue: VecDeque<World> = VecDeque::new();
    let first = normalise(start, translate);
    seen.insert(first.modules().iter().copied().collect());
    queue.push_back(first);
    let mut complete = true;
    while let Some(world) = queue.pop_front() {
        if !translate && sum_x(&world) >= goal_sum {
            continue;
        }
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

    /// Every module swings NE over an east neighbour or drops SE off it.
    fn rolling_pair() -> FnController<impl Fn(WindowKey) -> Label> {
        FnController(|k: WindowKey| {
            use crate::runtime::Cell::Module;
            if k.at(1, 0) == Some(Module) {
                Label::NE
            } else if k.at(0, -1) == Some(Module) {
                Label::SE
            } else {
                Label::Stay
            }
        })
    }

    #[test]
    fn a_rolling_pair_is_a_small_closed_space() {
        // Every module swings NE over an east neighbour or drops SE off it:
        // a 1×2 pair on the floor rolls east forever, which up to
        // translation is a handful of states.
        let roll = rolling_pair();
        let mut windows = BTreeSet::new();
        let report = explore_orders(&World::rectangle(1, 2), 5, &roll, 100, &mut windows);
        assert!(report.complete);
        // Side by side, then one on top of the other.
        assert_eq!(report.states, 2);
        assert_eq!(windows.len(), 4, "two windows per state");
        // A bound of one state stops at the start and says so.
        let mut few = BTreeSet::new();
        let capped = explore_orders(&World::rectangle(1, 2), 5, &roll, 1, &mut few);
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
    fn on_a_course_the_goal_ends_the_search() {
        // The rolling pair on a course: positions are kept, and the search
        // stops where the pair has advanced by the goal, far from any
        // state bound; a farther goal means proportionally more states.
        let roll = rolling_pair();
        let course = World::new(true, [Pos::new(0, 0), Pos::new(1, 0)], [Pos::new(-3, 0)]).unwrap();
        let states = |goal| {
            let mut windows = BTreeSet::new();
            let r = explore_orders(&course, goal, &roll, 10_000, &mut windows);
            assert!(r.complete);
            (r.states, windows.len())
        };
        // Each move advances the pair half a cell: 2 × goal moves, one
        // state each, the start included; the windows are the rolling
        // pair's four (the obstacle is out of view).
        assert_eq!(states(5), (11, 4));
        assert_eq!(states(12), (25, 4));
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
