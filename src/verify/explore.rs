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

use hashbrown::hash_table::{Entry, HashTable};
use std::hash::{BuildHasherDefault, Hash, Hasher};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::RwLock;

use rayon::prelude::*;

use crate::lattice::{check_local, legal_directions, Pos, World};
use crate::runtime::guard::proves_connected;
use crate::runtime::{Cell, Controller, Label, WindowKey};

use super::cells::Cells;
use super::config::{turns, Config, Space, TooWide, Turn};

/// States expanded per parallel block: large enough that rayon's overhead
/// is small, small enough that the state bound is not overshot by much.
pub(super) const BLOCK: usize = 4096;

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
/// that passes the local rules (`None`: STAY or blocked, nothing changes),
/// and whether the window alone proves the move keeps the robot connected
/// (`lrc_runtime::guard::proves_connected`), so that the search skips the
/// global connectivity test for it. A shared map, sharded so parallel
/// expansion rarely waits on a lock, with a per-thread table in front of it,
/// so a repeated window costs no lock.
///
/// The per-thread table is open addressing over plain `u64`s, the window's
/// 50 bits and its answer packed in one word: a lookup reads one slot, where
/// a map of (key, value) pairs with control bytes reads two places, and on
/// a large start nearly every lookup misses the caches (the memo of a 4×4
/// robot holds some 300 000 windows), so the search's speed is the number
/// of memory reads per module.
pub struct Decisions<'a> {
    controller: &'a dyn Controller,
    /// Tells this memo's entries in the per-thread maps from another's.
    id: u64,
    shards: Vec<RwLock<QuickMap<u64, u8>>>,
}

const SHARDS: usize = 16;

/// No move: STAY, or a move a local rule blocks.
const NO_MOVE: u8 = 0;
/// Set in a stored answer whose window proves the move connected.
const PROVED: u8 = 0x80;

/// A decided move that passes the local rules.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decided {
    pub dir: Label,
    /// The window alone proves that the other modules stay one group
    /// (`lrc_runtime::guard::proves_connected`): no global test is needed.
    pub proved_connected: bool,
}

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// The per-thread front of a memo: open addressing, linear probing, each
/// slot `key bits | answer << 56` (0 is free: a window's centre bit is
/// always set), at most half full.
struct WindowTable {
    slots: Vec<u64>,
    len: usize,
    /// A direct-mapped cache of recent answers in front of the slots
    /// (512 KiB, within the core's own cache): on 4×4 some 85 % of the
    /// lookups hit it, since a few thousand windows (straight edges,
    /// corners) make most of them.
    recent: Vec<u64>,
}

/// Slots of [`WindowTable::recent`].
const RECENT: usize = 1 << 16;

const KEY_MASK: u64 = (1 << 50) - 1;

impl WindowTable {
    fn new() -> WindowTable {
        WindowTable {
            slots: vec![0; 1 << 12],
            len: 0,
            recent: vec![0; RECENT],
        }
    }

    fn slot(&self, bits: u64) -> usize {
        (Self::hash(bits) >> (64 - self.slots.len().trailing_zeros())) as usize
    }

    fn hash(bits: u64) -> u64 {
        (bits ^ bits >> 25).wrapping_mul(0x9e37_79b9_7f4a_7c15)
    }

    fn get(&mut self, bits: u64) -> Option<u8> {
        let h = Self::hash(bits);
        let r = (h >> 20) as usize & (RECENT - 1);
        let s = self.recent[r];
        if s & KEY_MASK == bits {
            return Some((s >> 56) as u8);
        }
        let mask = self.slots.len() - 1;
        let mut i = self.slot(bits);
        loop {
            let s = self.slots[i];
            if s == 0 {
                return None;
            }
            if s & KEY_MASK == bits {
                self.recent[r] = s;
                return Some((s >> 56) as u8);
            }
            i = (i + 1) & mask;
        }
    }

    fn insert(&mut self, bits: u64, code: u8) {
        if 2 * (self.len + 1) > self.slots.len() {
            let grown = vec![0; 2 * self.slots.len()];
            let old = std::mem::replace(&mut self.slots, grown);
            self.len = 0;
            for s in old.into_iter().filter(|&s| s != 0) {
                self.insert(s & KEY_MASK, (s >> 56) as u8);
            }
        }
        let mask = self.slots.len() - 1;
        let mut i = self.slot(bits);
        while self.slots[i] != 0 {
            i = (i + 1) & mask;
        }
        self.slots[i] = bits | (code as u64) << 56;
        self.len += 1;
    }
}

thread_local! {
    /// The per-thread front of the memo whose id it holds.
    static LOCAL: RefCell<(u64, WindowTable)> = RefCell::new((0, WindowTable::new()));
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
        self.decided(key).map(|d| d.dir)
    }

    /// The locally legal move the controller decides in `key`, if any, and
    /// whether the window proves it connected. A window where no move is
    /// locally legal (`lattice::legal_directions`, a table over its 3×3
    /// block) is answered without the memo.
    pub fn decided(&self, key: WindowKey) -> Option<Decided> {
        if legal_directions(key) == 0 {
            return None;
        }
        let bits = key.bits();
        let code = LOCAL.with(|local| {
            let mut local = local.borrow_mut();
            if local.0 != self.id {
                *local = (self.id, WindowTable::new());
            }
            if let Some(code) = local.1.get(bits) {
                return code;
            }
            let code = self.shared(key);
            local.1.insert(bits, code);
            code
        });
        (code != NO_MOVE).then(|| Decided {
            dir: Label::from_index(code & !PROVED).expect("a stored label"),
            proved_connected: code & PROVED != 0,
        })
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
        let code = if !legal {
            NO_MOVE
        } else if proves_connected(key) {
            dir.index() | PROVED
        } else {
            dir.index()
        };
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

    /// The windows decided so far (their key bits), in no order.
    pub fn windows(&self) -> Vec<u64> {
        let mut out = Vec::with_capacity(self.len());
        for s in &self.shards {
            out.extend(s.read().unwrap_or_else(|e| e.into_inner()).keys().copied());
        }
        out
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
/// at most: Tarjan's number, low link and component (4 each), its two
/// stacks (4 and 8 at the deepest), and the per-state flags (open,
/// can-succeed, a component's answer: 1 each).
pub const ANALYSIS_BYTES_PER_STATE: u64 = 4 + 4 + 4 + 4 + 8 + 3;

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

/// The hash of a key: splitmix64's finaliser over both halves (see
/// [`QuickHasher`]).
pub(super) fn hash_key<B: Hash>(key: B) -> u64 {
    let mut h = QuickHasher::default();
    key.hash(&mut h);
    h.finish()
}

/// States per parallel task inside a block.
const CHUNK: usize = 256;

/// One successor found by a parallel task, resolved against the table as
/// it stood before the block (`known`), so the sequential merge only
/// inserts what is new.
#[derive(Clone, Copy)]
enum Found<B> {
    Move {
        key: B,
        hash: u64,
        known: u32,
        success: bool,
    },
    Disconnects {
        from: Pos,
        dir: Label,
    },
    BeyondLimit {
        from: Pos,
        dir: Label,
    },
}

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
/// [`CHUNK`] states), each successor looked up in the table as it stood
/// before the block by the task that found it; the merge then walks the
/// block in queue order, inserting the successors not found, so states are
/// numbered exactly as a sequential search numbers them whatever the
/// number of threads.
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
    let space = Space::of(start);
    let modules: Vec<Pos> = start.modules().iter().copied().collect();
    let first = Config::<B>::encode(&modules)?;
    let first_key = first.key().ok_or(TooWide)?;
    let goal_sum = first.goal_sum(goal_dx);
    let mut ex = Explored {
        space,
        states: vec![first_key],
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
    };
    let most_turns = modules.len();
    let mut table: HashTable<u32> = HashTable::new();
    table.insert_unique(hash_key(first_key), 0, |_| hash_key(first_key));
    // The depth of the state being merged, and where the next level begins.
    let mut depth = 0usize;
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
        let expand = |range: std::ops::Range<usize>| {
            let mut found = Vec::new();
            let mut ends = Vec::with_capacity(range.len());
            let mut turns_here = Vec::new();
            for i in range {
                if !ex.success[i] {
                    let c = Config::from_key(ex.states[i]);
                    let sum = c.sum_x();
                    turns_here.clear();
                    turns(&ex.space, c, |k| decisions.decided(k), &mut turns_here);
                    for turn in &turns_here {
                        found.push(match *turn {
                            Turn::Move { from, dir, to } => match to.key() {
                                Some(key) => {
                                    let hash = hash_key(key);
                                    let known = table
                                        .find(hash, |&id| ex.states[id as usize] == key)
                                        .copied()
                                        .unwrap_or(u32::MAX);
                                    let dx = from.step(dir).x - from.x;
                                    Found::Move {
                                        key,
                                        hash,
                                        known,
                                        success: sum + dx as i64 >= goal_sum,
                                    }
                                }
                                None => Found::BeyondLimit { from, dir },
                            },
                            Turn::Disconnects { from, dir } => Found::Disconnects { from, dir },
                            Turn::BeyondLimit { from, dir } => Found::BeyondLimit { from, dir },
                        });
                    }
                }
                ends.push(found.len());
            }
            (found, ends)
        };
        let results: Vec<(Vec<Found<B>>, Vec<usize>)> = if hi - lo > 64 {
            (lo..hi)
                .step_by(CHUNK)
                .collect::<Vec<_>>()
                .into_par_iter()
                .map(|a| expand(a..(a + CHUNK).min(hi)))
                .collect()
        } else {
            vec![expand(lo..hi)]
        };
        let table_before = table.allocation_size() as u64;
        let mut i = lo as u32;
        let mut cut = hi;
        'merge: for (found, ends) in results {
            let mut at = 0;
            for end in ends {
                // The bound is checked before each state, not each block:
                // where the search stops does not depend on the block size,
                // the thread count or the process count.
                if ex.states.len() >= bounds.max_states {
                    cut = i as usize;
                    break 'merge;
                }
                while (depth + 1) < ex.levels.len() && ex.levels[depth + 1] <= i {
                    depth += 1;
                }
                for f in &found[at..end] {
                    match *f {
                        Found::BeyondLimit { from, dir } => ex.beyond_limit.push(BeyondLimit {
                            state: i,
                            from,
                            dir,
                        }),
                        Found::Disconnects { from, dir } => {
                            ex.disconnections.push(Disconnection { state: i, from, dir })
                        }
                        Found::Move {
                            key,
                            hash,
                            known,
                            success,
                        } => {
                            let j = if known != u32::MAX {
                                known
                            } else {
                                let next = ex.states.len() as u32;
                                let states = &ex.states;
                                match table.entry(
                                    hash,
                                    |&id| states[id as usize] == key,
                                    |&id| hash_key(states[id as usize]),
                                ) {
                                    Entry::Occupied(o) => *o.get(),
                                    Entry::Vacant(v) => {
                                        v.insert(next);
                                        if ex.levels.len() == depth + 1 {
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
        ex.store_bytes = ex
            .store_bytes
            .max(graph_bytes(&ex) + table_now + grown);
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
    table: &HashTable<u32>,
    block: usize,
    modules: usize,
) -> u64 {
    lists_after_block(ex, block, modules) + table_after(table, block * modules)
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

/// A hash table of state numbers, counted high, once `add` more are
/// inserted: while it grows, the old table and a new one at least three
/// times its size are held at once.
pub(super) fn table_after(table: &HashTable<u32>, add: usize) -> u64 {
    let bytes = table.allocation_size() as u64;
    if table.len() + add > table.capacity() {
        3 * bytes.max(5 * (table.len() + add) as u64)
    } else {
        bytes
    }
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
