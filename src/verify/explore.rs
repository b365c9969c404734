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

use rayon::prelude::*;

use crate::lattice::{Pos, World};
use crate::runtime::Label;

use super::cells::Cells;
use super::config::{Config, Space, TooWide};
use super::decisions::Decisions;
use super::expand::{Expander, Successor};
use super::index::{hash_key, StateIndex};

/// States expanded per parallel block: large enough that rayon's overhead
/// is small, small enough that the state bound is not overshot by much.
pub(super) const BLOCK: usize = 4096;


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

/// What stopped a search before its frontier was empty.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The state bound ([`Bounds::max_states`]).
    States,
    /// The memory bound ([`Bounds::max_memory`]): the next block could have
    /// taken the store and its analysis past it.
    Memory,
}

/// How far one search may go.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bounds {
    /// States stored before the search stops: it stops before expanding
    /// the first state (in queue order) that finds the store at the bound,
    /// so the count passes it by at most one state's successors.
    pub max_states: usize,
    /// Bytes the store and its analysis may take ([`ANALYSIS_BYTES_PER_STATE`]
    /// per state counted for the analysis); the search stops before a block
    /// that could pass it.
    pub max_memory: u64,
}

impl Bounds {
    /// A state bound alone.
    pub fn states(max_states: usize) -> Bounds {
        Bounds {
            max_states,
            max_memory: u64::MAX,
        }
    }
}

/// What the analysis of the graph ([`super::properties`]) adds per state
/// at most: its number in Pearce's search (4), the two stacks (4 and 8 at
/// the deepest), and the per-state flags (open, can-succeed, a component's
/// answer: 1 each).
pub const ANALYSIS_BYTES_PER_STATE: u64 = 4 + 4 + 8 + 3;

/// The explored graph of one start, its states as keys of `B` bits
/// ([`Cells`]; 128 unless the robot needs more). The graph alone, without
/// the keys, is an `Explored<()>` (what the coordinator of a search in
/// worker processes holds: its `states` cost nothing, the keys and the
/// parents stay with the workers, `super::workers`).
#[derive(Clone, Debug)]
pub struct Explored<B = u128> {
    pub space: Space,
    /// States in the order found, as fixed-width keys ([`Config::key`]);
    /// state 0 is the start.
    pub states: Vec<B>,
    /// The state each was first reached from (`u32::MAX` for the start;
    /// empty in a graph without keys).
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
    /// `levels[d]` is the first state at depth d (states are numbered
    /// breadth first, so depth d is `levels[d]..levels[d + 1]`).
    pub levels: Vec<u32>,
    /// Why the search stopped with states left open, if a bound did.
    pub stop: Option<Stop>,
    /// The bytes the store held at its peak, as written: its lists' lengths
    /// (capacity never written is address space, not memory: the pages are
    /// not touched) and its hash table's allocation (whose slots are
    /// spread over every page), both tables at the moment it grows. The
    /// table is dropped when the search returns.
    pub store_bytes: u64,
    /// The lists alone at the end (as written): what stays for the
    /// analysis.
    pub graph_bytes: u64,
}

impl<B> Explored<B> {
    /// The graph of a search that has stored its start, `first`, and
    /// expanded nothing: `goal_sum` is the sum of x of success, from a goal
    /// of `goal_dx`.
    pub(super) fn new(space: Space, first: B, goal_sum: i64, goal_dx: u32) -> Explored<B> {
        Explored {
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
            levels: vec![0],
            stop: None,
            store_bytes: 0,
            graph_bytes: 0,
        }
    }

    /// Whether every reachable state was expanded and every move followed.
    pub fn complete(&self) -> bool {
        !self.bound_hit() && self.beyond_limit.is_empty()
    }

    /// Whether a bound stopped the search (states are left open).
    pub fn bound_hit(&self) -> bool {
        self.expanded < self.states.len()
    }

    /// The depth the search proved: the deepest d such that every state
    /// at most d moves from the start was expanded (so every decision taken
    /// in a configuration reachable in d moves or fewer was examined).
    /// `None` when not even the start was expanded; the last level when
    /// the search is complete.
    pub fn proved_depth(&self) -> Option<usize> {
        (0..self.levels.len())
            .rev()
            .find(|&d| self.levels.get(d + 1).map_or(self.states.len(), |&l| l as usize) <= self.expanded)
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

    /// Number of moves from the start to `i`.
    pub fn depth(&self, i: u32) -> usize {
        self.levels.partition_point(|&l| l <= i) - 1
    }

    /// The states from the start to `i`, the start first.
    pub fn path_to(&self, i: u32) -> Vec<u32> {
        path_by(i, |s| self.parent[s as usize])
    }
}

/// The states from the start to `i`, the start first, following `parent`
/// (`u32::MAX` at the start).
pub(super) fn path_by(mut i: u32, mut parent: impl FnMut(u32) -> u32) -> Vec<u32> {
    let mut path = vec![i];
    loop {
        let p = parent(i);
        if p == u32::MAX {
            break;
        }
        i = p;
        path.push(i);
    }
    path.reverse();
    path
}

impl<B: Cells> Explored<B> {
    /// The configuration of state `i`.
    pub fn config(&self, i: u32) -> Config<B> {
        Config::from_key(self.states[i as usize])
    }

    pub fn world(&self, i: u32) -> World {
        self.config(i).world(&self.space)
    }
}


/// States per parallel task inside a block.
const CHUNK: usize = 256;

/// Successors a task looks up in the table at once ([`known_numbers`]).
const LOOKUPS: usize = 32;

/// Explores `start` up to `max_states` stored states; see [`explore_within`].
pub fn explore(
    start: &World,
    decisions: &Decisions,
    goal_dx: u32,
    max_states: usize,
    on_block: impl FnMut(usize),
) -> Result<Explored, TooWide> {
    explore_within(start, decisions, goal_dx, Bounds::states(max_states), on_block)
}

/// Explores `start` breadth first within `bounds`. `goal_dx`: the advance
/// of the centre of mass that counts as success. `on_block(states)` is
/// called after each block.
///
/// Blocks of the queue are expanded in parallel (rayon, chunks of
/// [`CHUNK`] states), their successors looked up in parallel in the index
/// as it stood before the block; the merge then walks the block in queue
/// order, inserting the successors not found, so states are numbered
/// exactly as a sequential search numbers them whatever the number of
/// threads. While a block merges, the next one is expanded when its range
/// is already certain.
pub fn explore_within(
    start: &World,
    decisions: &Decisions,
    goal_dx: u32,
    bounds: Bounds,
    on_block: impl FnMut(usize),
) -> Result<Explored, TooWide> {
    explore_as(start, decisions, goal_dx, bounds, on_block)
}

/// [`explore_within`] with keys of `B` bits: 128 for a robot of at most
/// [`super::cells::NARROW_MODULES`] modules, [`super::cells::U256`] up to
/// [`super::MAX_MODULES`] (a start whose configurations may not fit `B` is
/// `TooWide`).
pub fn explore_as<B: Cells>(
    start: &World,
    decisions: &Decisions,
    goal_dx: u32,
    bounds: Bounds,
    mut on_block: impl FnMut(usize),
) -> Result<Explored<B>, TooWide> {
    if start.modules().len() > B::MODULES {
        return Err(TooWide);
    }
    let modules: Vec<Pos> = start.modules().iter().copied().collect();
    let first = Config::<B>::encode(&modules)?;
    let first_key = first.key().ok_or(TooWide)?;
    let mut ex = Explored::new(Space::of(start), first_key, first.goal_sum(goal_dx), goal_dx);
    let space = ex.space.clone();
    let expander = Expander::new(&space, ex.goal_sum);
    let most_turns = modules.len();
    let mut table = StateIndex::new();
    table.insert_new(hash_key(first_key));
    // The depth of the state being merged.
    let mut depth = 0usize;
    // The next block's successors, found while this block merged.
    let mut ahead: Option<(std::ops::Range<usize>, Vec<Task<B>>)> = None;
    while ex.expanded < ex.states.len() {
        if ex.states.len() >= bounds.max_states {
            ex.stop = Some(Stop::States);
            break;
        }
        let lo = ex.expanded;
        // A small block while the search is small, so a tiny bound is not
        // overshot by a whole block.
        let room = bounds.max_states - ex.states.len();
        let hi = ex.states.len().min(lo + BLOCK.min(room.max(1)));
        if peak_after_block(&ex, &table, hi - lo, most_turns) > bounds.max_memory {
            ex.stop = Some(Stop::Memory);
            break;
        }
        let mut tasks = match ahead.take() {
            Some((range, tasks)) if range == (lo..hi) => tasks,
            _ => expand_block(&expander, decisions, &ex.states[lo..hi], &ex.success[lo..hi]),
        };
        // Each successor's number as the table stands before the block.
        tasks.par_iter_mut().for_each(|task| {
            task.known = known_numbers(&table, &ex.states, &task.found);
        });
        // The next block, if it is already certain: its states are stored,
        // and the state bound cannot shorten it whatever this block adds.
        // It is expanded while this one merges (expansion reads only the
        // block's keys, copied here; the merge writes the store).
        let next = (hi + BLOCK <= ex.states.len()
            && ex.states.len() + (hi - lo) * most_turns + BLOCK <= bounds.max_states)
            .then(|| (hi..hi + BLOCK, ex.states[hi..hi + BLOCK].to_vec(), ex.success[hi..hi + BLOCK].to_vec()));
        let (cut, expanded_ahead) = rayon::join(
            || merge_block(&mut ex, &mut table, tasks, lo..hi, &mut depth, bounds.max_states),
            || next.map(|(range, keys, success)| (range, expand_block(&expander, decisions, &keys, &success))),
        );
        ahead = expanded_ahead;
        on_block(ex.states.len());
        if cut < hi {
            ex.stop = Some(Stop::States);
            break;
        }
    }
    ex.graph_bytes = graph_bytes(&ex);
    ex.store_bytes = ex
        .store_bytes
        .max(ex.graph_bytes + table.allocation_size() as u64);
    Ok(ex)
}

/// What one parallel task found in its states of a block: their successors
/// in queue order, where each state's end (`ends`), and each successor's
/// number in the table as it stood before the block (`known`, `u32::MAX`
/// when not stored or not a move), so the sequential merge only inserts
/// what is new.
struct Task<B> {
    found: Vec<Successor<B>>,
    ends: Vec<usize>,
    known: Vec<u32>,
}

/// Expands the block whose states' keys and success flags these are, in
/// parallel (rayon, chunks of [`CHUNK`] states).
fn expand_block<B: Cells>(expander: &Expander, decisions: &Decisions, keys: &[B], success: &[bool]) -> Vec<Task<B>> {
    let expand = |range: std::ops::Range<usize>| {
        decisions.with_front(|front| {
            let mut found = Vec::with_capacity(range.len() * 4);
            let mut ends = Vec::with_capacity(range.len());
            for i in range {
                if !success[i] {
                    expander.expand(front, keys[i], &mut found);
                }
                ends.push(found.len());
            }
            Task {
                found,
                ends,
                known: Vec::new(),
            }
        })
    };
    if keys.len() > 64 {
        (0..keys.len())
            .step_by(CHUNK)
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|a| expand(a..(a + CHUNK).min(keys.len())))
            .collect()
    } else {
        vec![expand(0..keys.len())]
    }
}

/// Merges the successors of the states `block` (the tasks in queue order)
/// into the store: new states are numbered as they are first met, every
/// move is an edge. Returns where it stopped: `block.end`, or the first
/// state it did not merge because the store was at `max_states` (checked
/// before each state, not each block: where the search stops does not
/// depend on the block size, the thread count or the process count).
fn merge_block<B: Cells>(
    ex: &mut Explored<B>,
    table: &mut StateIndex,
    tasks: Vec<Task<B>>,
    block: std::ops::Range<usize>,
    depth: &mut usize,
    max_states: usize,
) -> usize {
    let table_before = table.allocation_size() as u64;
    let unknown = tasks
        .iter()
        .map(|t| t.known.iter().filter(|&&k| k == u32::MAX).count())
        .sum();
    table.reserve(unknown);
    let mut i = block.start as u32;
    let mut cut = block.end;
    'merge: for task in tasks {
        // Load the slots the new states go to before inserting any.
        let touched = task
            .found
            .iter()
            .zip(&task.known)
            .filter(|(_, &k)| k == u32::MAX)
            .fold(0u64, |acc, (f, _)| match f {
                Successor::Move { hash, .. } => acc ^ table.touch(*hash),
                _ => acc,
            });
        std::hint::black_box(touched);
        let mut at = 0;
        for &end in &task.ends {
            if ex.states.len() >= max_states {
                cut = i as usize;
                break 'merge;
            }
            while (*depth + 1) < ex.levels.len() && ex.levels[*depth + 1] <= i {
                *depth += 1;
            }
            for (f, &known) in task.found[at..end].iter().zip(&task.known[at..end]) {
                match *f {
                    Successor::BeyondLimit { from, dir } => ex.beyond_limit.push(BeyondLimit { state: i, from, dir }),
                    Successor::Disconnects { from, dir } => ex.disconnections.push(Disconnection { state: i, from, dir }),
                    Successor::Move { key, hash, success } => {
                        let j = if known != u32::MAX {
                            known
                        } else {
                            let states = &ex.states;
                            match table.find_or_insert(hash, |n| states[n as usize] == key) {
                                Ok(j) => j,
                                Err(next) => {
                                    if ex.levels.len() == *depth + 1 {
                                        ex.levels.push(next);
                                    }
                                    ex.states.push(key);
                                    ex.parent.push(i);
                                    ex.success.push(success);
                                    next
                                }
                            }
                        };
                        ex.targets.push(j);
                    }
                }
            }
            at = end;
            ex.offsets.push(ex.targets.len() as u32);
            i += 1;
        }
    }
    ex.expanded = cut;
    let table_now = table.allocation_size() as u64;
    // While the table grows, the old one and the new are both held.
    let grown = if table_now != table_before { table_before } else { 0 };
    ex.store_bytes = ex.store_bytes.max(graph_bytes(ex) + table_now + grown);
    cut
}

/// Per successor, the number of its state in `table` as it stands
/// (`u32::MAX`: not stored, or not a move), looked up [`LOOKUPS`] at a
/// time: first every slot the batch probes is loaded, then every key its
/// tags point to, then the lookups run on lines already in the cache, so
/// the batch's misses overlap.
pub(super) fn known_numbers<B: Cells>(table: &StateIndex, keys: &[B], found: &[Successor<B>]) -> Vec<u32> {
    let mut known = vec![u32::MAX; found.len()];
    for (batch, out) in found.chunks(LOOKUPS).zip(known.chunks_mut(LOOKUPS)) {
        let mut touched = 0u64;
        for f in batch {
            if let Successor::Move { hash, .. } = f {
                touched ^= table.touch(*hash);
            }
        }
        let mut candidates = [B::ZERO; LOOKUPS];
        for (c, f) in candidates.iter_mut().zip(batch) {
            if let Successor::Move { hash, .. } = f {
                if let Some(n) = table.candidate(*hash) {
                    *c = keys[n as usize];
                }
            }
        }
        std::hint::black_box((touched, &candidates));
        for (k, f) in out.iter_mut().zip(batch) {
            if let Successor::Move { key, hash, .. } = *f {
                *k = table.find(hash, |n| keys[n as usize] == key).unwrap_or(u32::MAX);
            }
        }
    }
    known
}

/// The bytes of the explored graph's lists as written (their lengths).
pub(super) fn graph_bytes<B>(ex: &Explored<B>) -> u64 {
    use std::mem::size_of;
    (ex.states.len() * size_of::<B>()
        + ex.parent.len() * 4
        + ex.success.len()
        + ex.offsets.len() * 4
        + ex.targets.len() * 4
        + ex.levels.len() * 4
        + ex.disconnections.len() * size_of::<Disconnection>()
        + ex.beyond_limit.len() * size_of::<BeyondLimit>()) as u64
}

/// A bound, counted high, on the bytes the store and its analysis may hold
/// once a block of `block` states is merged: each list that may have to
/// grow counted at its old and its doubled capacity at once (the moment of
/// the copy), the hash table likewise, and the analysis of every state.
fn peak_after_block<B: Cells>(
    ex: &Explored<B>,
    table: &StateIndex,
    block: usize,
    modules: usize,
) -> u64 {
    lists_after_block(ex, block, modules) + table.bytes_after(block * modules)
}

/// The bytes, counted high, of a list of `len` items of `size` bytes in
/// `cap` once `add` more are pushed: its old and its doubled capacity at
/// once if it has to grow.
pub(super) fn list_after(len: usize, cap: usize, add: usize, size: usize) -> u64 {
    let bytes = (cap * size) as u64;
    if len + add > cap {
        bytes + (((len + add).max(2 * cap)) * size) as u64
    } else {
        bytes
    }
}

/// The graph's lists and the analysis, counted high, once a block of
/// `block` states is merged (at most one successor per module each).
pub(super) fn lists_after_block<B>(ex: &Explored<B>, block: usize, modules: usize) -> u64 {
    let most = block * modules;
    let states = ex.states.len() + most;
    list_after(ex.states.len(), ex.states.capacity(), most, std::mem::size_of::<B>())
        + list_after(ex.parent.len(), ex.parent.capacity(), most, 4)
        + list_after(ex.success.len(), ex.success.capacity(), most, 1)
        + list_after(ex.offsets.len(), ex.offsets.capacity(), block, 4)
        + list_after(ex.targets.len(), ex.targets.capacity(), most, 4)
        + ANALYSIS_BYTES_PER_STATE * states as u64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::{Cell, FnController, WindowKey};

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
