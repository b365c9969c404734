//! The explicit-state search of one start world: every configuration
//! reachable when any module may take the next turn, breadth first.
//!
//! A key design decision is that the queue *is* the state list: states are
//! numbered in the order they are found, expanded in that order, and a
//! state's edges are appended while it is expanded, so the graph comes out
//! in compressed-row form with no second pass, and the first state found
//! with a property is one at the least depth (the shortest counterexample).
//! Expansion of a state depends on that state alone, so a block of the
//! queue is expanded in parallel and merged in order: the result is the
//! sequential one, byte for byte.

use std::cell::RefCell;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::RwLock;

use rayon::prelude::*;

use crate::lattice::{check_local, Pos, World};
use crate::runtime::{Cell, Controller, Label, WindowKey};

use super::config::{turns, Config, Space, TooWide, Turn};

/// States expanded per parallel block: large enough that rayon's overhead
/// is small, small enough that the state bound is not overshot by much.
const BLOCK: usize = 4096;

/// A multiply-rotate hasher with splitmix64's finaliser: the keys are
/// fixed-size bit patterns (configurations, window keys) that no adversary
/// chooses, so SipHash's strength buys nothing here, but their low bits
/// (a window's north-west corner, a box's first row) are nearly constant,
/// so every bit is mixed into every other before the table picks a bucket.
#[derive(Default, Clone, Copy)]
pub struct QuickHasher(u64);

impl Hasher for QuickHasher {
    fn finish(&self) -> u64 {
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut v = [0u8; 8];
            v[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(v));
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    fn write_u128(&mut self, v: u128) {
        self.write_u64(v as u64);
        self.write_u64((v >> 64) as u64);
    }
    fn write_i16(&mut self, v: i16) {
        self.write_u64(v as u64);
    }
    fn write_u8(&mut self, v: u8) {
        self.write_u64(v as u64);
    }
}

pub type QuickMap<K, V> = HashMap<K, V, BuildHasherDefault<QuickHasher>>;

/// Decisions memoised per window: the controller's label if it is a move
/// that passes the local rules (`None`: STAY or blocked, nothing changes).
/// A shared map, sharded so parallel expansion rarely waits on a lock, with
/// a per-thread map in front of it, so a repeated window costs no lock.
pub struct Decisions<'a> {
    controller: &'a dyn Controller,
    /// Tells this memo's entries in the per-thread maps from another's.
    id: u64,
    shards: Vec<RwLock<QuickMap<u64, u8>>>,
}

const SHARDS: usize = 16;

/// No move: STAY, or a move a local rule blocks.
const NO_MOVE: u8 = 0;

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

thread_local! {
    /// The per-thread front of the memo whose id it holds.
    static LOCAL: RefCell<(u64, QuickMap<u64, u8>)> = RefCell::new((0, QuickMap::default()));
}

impl<'a> Decisions<'a> {
    pub fn new(controller: &'a dyn Controller) -> Decisions<'a> {
        Decisions {
            controller,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            shards: (0..SHARDS)
                .map(|_| RwLock::new(QuickMap::default()))
                .collect(),
        }
    }

    /// The locally legal move the controller decides in `key`, if any.
    pub fn legal_move(&self, key: WindowKey) -> Option<Label> {
        let bits = key.bits();
        let code = LOCAL.with(|local| {
            let mut local = local.borrow_mut();
            if local.0 != self.id {
                *local = (self.id, QuickMap::default());
            }
            if let Some(&code) = local.1.get(&bits) {
                return code;
            }
            let code = self.shared(key);
            local.1.insert(bits, code);
            code
        });
        (code != NO_MOVE).then(|| Label::from_index(code).expect("a stored label"))
    }

    /// The shared memo's answer, deciding the window if it is new.
    fn shared(&self, key: WindowKey) -> u8 {
        let bits = key.bits();
        let shard = &self.shards[((bits ^ bits >> 29) % SHARDS as u64) as usize];
        if let Some(&known) = shard.read().unwrap_or_else(|e| e.into_inner()).get(&bits) {
            return known;
        }
        let dir = self.controller.decide(key);
        let cell = |dx: i32, dy: i32| key.at(dx, dy).unwrap_or(Cell::Empty);
        let legal = dir != Label::Stay && check_local(cell, dir).is_ok();
        let code = if legal { dir.index() } else { NO_MOVE };
        shard
            .write()
            .unwrap_or_else(|e| e.into_inner())
            .insert(bits, code);
        code
    }

    /// The controller whose decisions these are.
    pub fn controller(&self) -> &'a dyn Controller {
        self.controller
    }

    /// Windows decided so far.
    pub fn len(&self) -> usize {
        self.shards
            .iter()
            .map(|s| s.read().unwrap_or_else(|e| e.into_inner()).len())
            .sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A decided move that passes every rule but connectivity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Disconnection {
    pub state: u32,
    pub from: Pos,
    pub dir: Label,
}

/// A legal move the search cannot follow: its configuration lies past
/// lrc's 16-bit coordinates ([`Config::encode`]). The state it leaves from
/// is expanded (its other moves are edges) but counts as open: what lies
/// beyond is not known.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BeyondLimit {
    pub state: u32,
    pub from: Pos,
    pub dir: Label,
}

/// The explored graph of one start.
#[derive(Clone, Debug)]
pub struct Explored {
    pub space: Space,
    /// States in the order found; state 0 is the start.
    pub states: Vec<Config>,
    /// The state each was first reached from (`u32::MAX` for the start).
    pub parent: Vec<u32>,
    /// Whether the state is a success (expanded no further).
    pub success: Vec<bool>,
    /// States `0..expanded` were expanded; the rest are the open frontier.
    pub expanded: usize,
    /// Compressed rows: the edges of state i are
    /// `targets[offsets[i]..offsets[i + 1]]`, for i < expanded.
    pub offsets: Vec<u32>,
    pub targets: Vec<u32>,
    pub disconnections: Vec<Disconnection>,
    /// The moves past the coordinate limit, in the order found.
    pub beyond_limit: Vec<BeyondLimit>,
    /// The sum of x that counts as success.
    pub goal_sum: i64,
    /// The goal distance it comes from.
    pub goal_dx: u32,
}

impl Explored {
    /// Whether every reachable state was expanded and every move followed.
    pub fn complete(&self) -> bool {
        !self.bound_hit() && self.beyond_limit.is_empty()
    }

    /// Whether the state bound stopped the search (states are left open).
    pub fn bound_hit(&self) -> bool {
        self.expanded < self.states.len()
    }

    /// Per state, whether what follows it is unknown: not expanded, or a
    /// move from it passes the coordinate limit.
    pub fn open(&self) -> Vec<bool> {
        let mut open: Vec<bool> = (0..self.states.len()).map(|i| i >= self.expanded).collect();
        for b in &self.beyond_limit {
            open[b.state as usize] = true;
        }
        open
    }

    /// The edges of state `i` (none for an open or success state).
    pub fn edges(&self, i: usize) -> &[u32] {
        if i >= self.expanded {
            return &[];
        }
        &self.targets[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// Number of moves from the start to `i` along the search tree.
    pub fn depth(&self, mut i: u32) -> usize {
        let mut d = 0;
        while self.parent[i as usize] != u32::MAX {
            i = self.parent[i as usize];
            d += 1;
        }
        d
    }

    /// The states from the start to `i`, the start first.
    pub fn path_to(&self, mut i: u32) -> Vec<u32> {
        let mut path = vec![i];
        while self.parent[i as usize] != u32::MAX {
            i = self.parent[i as usize];
            path.push(i);
        }
        path.reverse();
        path
    }

    pub fn world(&self, i: u32) -> World {
        self.states[i as usize].world(&self.space)
    }
}

/// Explores `start` up to `max_states` stored states (the states found while
/// expanding the last block are kept, so the count may pass the bound by
/// one block's successors). `goal_dx`: the advance of the centre of mass
/// that counts as success. `on_block(states)` is called after each block.
pub fn explore(
    start: &World,
    decisions: &Decisions,
    goal_dx: u32,
    max_states: usize,
    mut on_block: impl FnMut(usize),
) -> Result<Explored, TooWide> {
    let space = Space::of(start);
    let modules: Vec<Pos> = start.modules().iter().copied().collect();
    let first = Config::encode(&modules)?;
    let goal_sum = first.sum_x() + goal_dx as i64 * modules.len() as i64;
    let mut ex = Explored {
        space,
        states: vec![first],
        parent: vec![u32::MAX],
        success: vec![false],
        expanded: 0,
        offsets: vec![0],
        targets: Vec::new(),
        disconnections: Vec::new(),
        beyond_limit: Vec::new(),
        goal_sum,
        goal_dx,
    };
    let mut index: QuickMap<Config, u32> = QuickMap::default();
    index.insert(first, 0);
    while ex.expanded < ex.states.len() && ex.states.len() < max_states {
        let lo = ex.expanded;
        // A small block while the search is small, so a tiny bound is not
        // overshot by a whole block.
        let room = max_states - ex.states.len();
        let hi = ex.states.len().min(lo + BLOCK.min(room.max(1)));
        let block: Vec<(usize, Config, bool)> =
            (lo..hi).map(|i| (i, ex.states[i], ex.success[i])).collect();
        let expand = |&(_, c, success): &(usize, Config, bool)| {
            let mut out = Vec::new();
            if !success {
                turns(&ex.space, c, |k| decisions.legal_move(k), &mut out);
            }
            out
        };
        let results: Vec<Vec<Turn>> = if block.len() > 64 {
            block.par_iter().map(expand).collect()
        } else {
            block.iter().map(expand).collect()
        };
        for ((i, _, _), result) in block.iter().zip(results) {
            let i = *i as u32;
            for turn in result {
                match turn {
                    Turn::BeyondLimit { from, dir } => ex.beyond_limit.push(BeyondLimit {
                        state: i,
                        from,
                        dir,
                    }),
                    Turn::Disconnects { from, dir } => ex.disconnections.push(Disconnection {
                        state: i,
                        from,
                        dir,
                    }),
                    Turn::Move { to, .. } => {
                        let next = ex.states.len() as u32;
                        let j = *index.entry(to).or_insert(next);
                        if j == next {
                            ex.states.push(to);
                            ex.parent.push(i);
                            ex.success.push(to.sum_x() >= goal_sum);
                        }
                        ex.targets.push(j);
                    }
                }
            }
            ex.offsets.push(ex.targets.len() as u32);
        }
        ex.expanded = hi;
        on_block(ex.states.len());
    }
    Ok(ex)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::FnController;

    /// The two-module wheel: NE over an east neighbour, SE off a module
    /// below.
    fn roll(k: WindowKey) -> Label {
        if k.at(1, 0) == Some(Cell::Module) {
            Label::NE
        } else if k.at(0, -1) == Some(Cell::Module) {
            Label::SE
        } else {
            Label::Stay
        }
    }

    #[test]
    fn a_rolling_pair_reaches_success_in_a_line() {
        let c = FnController(roll);
        let d = Decisions::new(&c);
        let ex = explore(&World::rectangle(1, 2), &d, 5, 1000, |_| {}).unwrap();
        assert!(ex.complete());
        // Side by side, stacked, side by side one further, ...: every
        // half-roll is a new absolute state until the sum of x has grown
        // by 10 (two modules, 5 cells).
        assert_eq!(ex.states.len(), 11);
        assert_eq!(ex.success.iter().filter(|&&s| s).count(), 1);
        assert!(ex.success[10]);
        assert_eq!(ex.depth(10), 10);
        assert_eq!(ex.path_to(2), [0, 1, 2]);
        assert!(ex.disconnections.is_empty());
        // Only the success state is a sink.
        for i in 0..10 {
            assert_eq!(ex.edges(i).len(), 1, "state {i}");
        }
        assert!(ex.edges(10).is_empty());
    }

    #[test]
    fn the_bound_stops_the_search_and_leaves_a_frontier() {
        let c = FnController(roll);
        let d = Decisions::new(&c);
        let ex = explore(&World::rectangle(1, 2), &d, 5, 3, |_| {}).unwrap();
        assert!(!ex.complete());
        assert_eq!(ex.states.len(), 3);
        assert!(ex.expanded < 3);
    }

    #[test]
    fn a_bridge_that_moves_is_a_disconnection() {
        let north = FnController(|_k: WindowKey| Label::N);
        let d = Decisions::new(&north);
        // o.
        // oo   the east module slides N along the west column, then
        // nothing can move (no substrate for N anywhere).
        let w = World::new(true, [Pos::new(0, 0), Pos::new(0, 1), Pos::new(1, 0)], []).unwrap();
        let ex = explore(&w, &d, 5, 100, |_| {}).unwrap();
        assert!(ex.complete());
        assert!(ex.disconnections.is_empty());
        assert_eq!(ex.states.len(), 2, "(1,0) climbs to (1,1), then nothing");
        // o.o
        // ooo  the middle of the U slides N along the east column, and
        //      that cuts the west column off.
        let w = World::new(
            true,
            [
                Pos::new(0, 0),
                Pos::new(1, 0),
                Pos::new(2, 0),
                Pos::new(0, 1),
                Pos::new(2, 1),
            ],
            [],
        )
        .unwrap();
        let ex = explore(&w, &d, 5, 100, |_| {}).unwrap();
        assert!(ex.disconnections.contains(&Disconnection {
            state: 0,
            from: Pos::new(1, 0),
            dir: Label::N
        }));
    }
}
