//! The exact search of one start world: every configuration the robot
//! reaches by legal moves of any module inside the bounds, then every
//! configuration's distance in moves to the goal.
//!
//! A key design decision is that no edge is stored. Every legal move of
//! `MODEL.md` can be undone by one legal move (a slide back along the same
//! substrate; a convex transition back around the same pivot, through the
//! cell it swung through, which it left empty; connectivity asks the same
//! of the same other modules), so the move graph is symmetric, and the
//! backward breadth-first search from the goal states walks the forward
//! neighbours again, restricted to the reached states. The store is then
//! the states in the order found (24-byte [`Config`]s, the verifier's
//! encoding), an open-addressing table of their indices (4 bytes a slot)
//! and one distance each: `Plan::bytes_per_state` measures it.

use std::hash::BuildHasher;

use crate::lattice::{legal_directions, Pos, World};
use crate::runtime::Label;
use crate::verify::{Config, QuickHasher, Space};

use super::{PlanError, PlanSettings};

/// No distance: the goal is not reachable from the state within the bounds.
pub const FAR: u32 = u32::MAX;

/// The region modules may stand in (the floor bounds y from below when
/// there is one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bounds {
    pub x_lo: i32,
    pub y_lo: i32,
    pub y_hi: i32,
}

impl Bounds {
    pub fn contains(self, p: Pos) -> bool {
        p.x >= self.x_lo && p.y >= self.y_lo && p.y <= self.y_hi
    }
}

/// One start's searched configurations and their distances to the goal.
#[derive(Clone, Debug)]
pub struct Plan {
    space: Space,
    bounds: Bounds,
    /// The sum of x at which the goal is reached.
    goal_sum: i64,
    /// States in the order found; state 0 is the start.
    states: Vec<Config>,
    index: Index,
    /// Moves to the goal, [`FAR`] when it cannot be reached.
    dist: Vec<u32>,
}

impl Plan {
    /// Searches from `world` with goal `goal_dx` cells east.
    pub fn search(world: &World, goal_dx: u32, settings: &PlanSettings) -> Result<Plan, PlanError> {
        let n = world.modules().len();
        if n == 0 {
            return Err(PlanError::NoModules);
        }
        if n > crate::verify::MAX_NARROW_MODULES {
            return Err(PlanError::Modules {
                modules: n,
                max: crate::verify::MAX_NARROW_MODULES,
            });
        }
        if !world.is_connected() {
            return Err(PlanError::NotConnected);
        }
        let modules: Vec<Pos> = world.modules().iter().copied().collect();
        let start = Config::encode(&modules).map_err(|_| PlanError::TooFar)?;
        let (lo, hi) = bounding(&modules);
        let bounds = Bounds {
            x_lo: lo.x.saturating_sub(settings.west() as i32),
            y_lo: if world.has_floor() {
                0
            } else {
                lo.y.saturating_sub(settings.height() as i32)
            },
            y_hi: hi.y.saturating_add(settings.height() as i32),
        };
        let space = Space::of(world);
        let goal_sum = start.sum_x() + goal_dx as i64 * n as i64;
        let mut plan = Plan {
            space,
            bounds,
            goal_sum,
            states: vec![start],
            index: Index::with_capacity(1024),
            dist: Vec::new(),
        };
        plan.index.insert(&plan.states, 0);
        let mut next = Vec::new();
        let mut i = 0;
        while i < plan.states.len() {
            let c = plan.states[i];
            i += 1;
            if c.sum_x() >= goal_sum {
                continue;
            }
            next.clear();
            plan.neighbours(c, &mut next)?;
            for &(_, _, to) in &next {
                if plan.index.find(&plan.states, to).is_none() {
                    if plan.states.len() >= settings.max_states() {
                        return Err(PlanError::Bound {
                            max_states: settings.max_states(),
                        });
                    }
                    plan.states.push(to);
                    plan.index.insert(&plan.states, plan.states.len() - 1);
                }
            }
        }
        plan.states.shrink_to_fit();
        plan.distances()?;
        if plan.dist[0] == FAR {
            return Err(PlanError::Unreachable {
                states: plan.states.len(),
            });
        }
        Ok(plan)
    }

    /// The backward search: the goal states at 0, then breadth first over
    /// the (symmetric) moves among the reached states.
    fn distances(&mut self) -> Result<(), PlanError> {
        let mut dist = vec![FAR; self.states.len()];
        let mut queue: Vec<u32> = Vec::new();
        for (i, c) in self.states.iter().enumerate() {
            if c.sum_x() >= self.goal_sum {
                dist[i] = 0;
                queue.push(i as u32);
            }
        }
        let mut next = Vec::new();
        let mut head = 0;
        while head < queue.len() {
            let u = queue[head] as usize;
            head += 1;
            next.clear();
            self.neighbours(self.states[u], &mut next)?;
            for &(_, _, to) in &next {
                if let Some(j) = self.index.find(&self.states, to) {
                    if dist[j] == FAR {
                        dist[j] = dist[u] + 1;
                        queue.push(j as u32);
                    }
                }
            }
        }
        self.dist = dist;
        Ok(())
    }

    /// Every legal move inside the bounds from `c`: mover, direction, the
    /// configuration after it, in position order then direction order.
    pub fn neighbours(
        &self,
        c: Config,
        out: &mut Vec<(Pos, Label, Config)>,
    ) -> Result<(), PlanError> {
        for p in c.positions() {
            self.moves_of(c, p, |dir, to| out.push((p, dir, to)))?;
        }
        Ok(())
    }

    /// The legal moves of the module at `p` in `c` inside the bounds.
    fn moves_of(
        &self,
        c: Config,
        p: Pos,
        mut each: impl FnMut(Label, Config),
    ) -> Result<(), PlanError> {
        let mut legal = legal_directions(self.space.window(c, p));
        if legal == 0 || !c.connected_without(p) {
            return Ok(());
        }
        while legal != 0 {
            let dir = Label::DIRECTIONS[legal.trailing_zeros() as usize];
            legal &= legal - 1;
            let to = p.step(dir);
            if !self.bounds.contains(to) {
                continue;
            }
            let moved = c.moved(p, to).map_err(|_| PlanError::TooFar)?;
            each(dir, moved);
        }
        Ok(())
    }

    /// The moves of the module at `p` that bring the goal one move nearer,
    /// as a set of directions (bit i for `Label::DIRECTIONS[i]`); empty
    /// when `c` was not reached, is a goal, or is far.
    pub fn nearer(&self, c: Config, p: Pos) -> u8 {
        let Some(d) = self.distance(c) else { return 0 };
        if d == 0 || d == FAR {
            return 0;
        }
        let mut set = 0u8;
        // A configuration reached by the search has encodable successors.
        let _ = self.moves_of(c, p, |dir, to| {
            if self.distance(to) == Some(d - 1) {
                set |= 1 << (dir.index() - 1);
            }
        });
        set
    }

    /// The distance in moves from `c` to the goal: `None` for a
    /// configuration the search never reached, [`FAR`] for one from which
    /// the goal cannot be reached within the bounds.
    pub fn distance(&self, c: Config) -> Option<u32> {
        self.index.find(&self.states, c).map(|i| self.dist[i])
    }

    /// The start's distance to the goal.
    pub fn start_distance(&self) -> u32 {
        self.dist[0]
    }

    /// The configurations searched.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// The searched configurations, in the order found (the start first).
    pub fn states(&self) -> &[Config] {
        &self.states
    }

    /// The distance of every searched configuration, in that order.
    pub fn distances_in_order(&self) -> &[u32] {
        &self.dist
    }

    /// The fixed part of the world (floor, obstacles).
    pub fn space(&self) -> &Space {
        &self.space
    }

    pub fn bounds(&self) -> Bounds {
        self.bounds
    }

    /// Whether `c` is a goal configuration.
    pub fn is_goal(&self, c: Config) -> bool {
        c.sum_x() >= self.goal_sum
    }

    /// The bytes the plan holds (states, index, distances).
    pub fn bytes(&self) -> usize {
        self.states.capacity() * std::mem::size_of::<Config>()
            + self.index.slots.len() * std::mem::size_of::<u32>()
            + self.dist.capacity() * std::mem::size_of::<u32>()
    }

    /// [`Plan::bytes`] per searched configuration.
    pub fn bytes_per_state(&self) -> f64 {
        self.bytes() as f64 / self.len() as f64
    }
}

fn bounding(modules: &[Pos]) -> (Pos, Pos) {
    let lo = Pos::new(
        modules.iter().map(|p| p.x).min().unwrap_or(0),
        modules.iter().map(|p| p.y).min().unwrap_or(0),
    );
    let hi = Pos::new(
        modules.iter().map(|p| p.x).max().unwrap_or(0),
        modules.iter().map(|p| p.y).max().unwrap_or(0),
    );
    (lo, hi)
}

/// An open-addressing set of state indices (linear probing), hashed by the
/// state they name: 4 bytes a slot, at most three quarters full.
#[derive(Clone, Debug)]
struct Index {
    slots: Vec<u32>,
    len: usize,
}

const EMPTY: u32 = u32::MAX;

impl Index {
    fn with_capacity(slots: usize) -> Index {
        Index {
            slots: vec![EMPTY; slots.next_power_of_two()],
            len: 0,
        }
    }

    fn hash(c: Config) -> usize {
        std::hash::BuildHasherDefault::<QuickHasher>::default().hash_one(c) as usize
    }

    fn find(&self, states: &[Config], c: Config) -> Option<usize> {
        let mask = self.slots.len() - 1;
        let mut s = Index::hash(c) & mask;
        loop {
            match self.slots[s] {
                EMPTY => return None,
                i if states[i as usize] == c => return Some(i as usize),
                _ => s = (s + 1) & mask,
            }
        }
    }

    /// Adds state `i` (not yet present).
    fn insert(&mut self, states: &[Config], i: usize) {
        if (self.len + 1) * 4 > self.slots.len() * 3 {
            let mut grown = Index::with_capacity(self.slots.len() * 2);
            for &j in self.slots.iter().filter(|&&j| j != EMPTY) {
                grown.put(states, j);
            }
            *self = grown;
        }
        self.put(states, i as u32);
    }

    fn put(&mut self, states: &[Config], i: u32) {
        let mask = self.slots.len() - 1;
        let mut s = Index::hash(states[i as usize]) & mask;
        while self.slots[s] != EMPTY {
            s = (s + 1) & mask;
        }
        self.slots[s] = i;
        self.len += 1;
    }
}
