//! The controller's decisions memoised per window, for the search.
//!
//! A key design decision is a shared map (sharded, so parallel expansion
//! rarely waits on a lock) behind a per-thread front that a search holds
//! for a whole task ([`Decisions::with_front`]): the expansion of a state
//! builds every module's window, loads each one's slot of the front
//! ([`Front::touch`]) and only then reads the answers ([`Front::code`]), so
//! a state's misses overlap instead of following one another.

use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::RwLock;

use crate::lattice::{check_local, legal_directions};
use crate::runtime::guard::proves_connected;
use crate::runtime::{Cell, Controller, Label, WindowKey};

use super::index::QuickMap;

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

    fn recent_slot(bits: u64) -> usize {
        (Self::hash(bits) >> 20) as usize & (RECENT - 1)
    }

    /// The code stored for `bits`, if any (after [`Front::code`] found the
    /// recent slot holding another window), and the recent slot then holds it.
    fn get(&mut self, bits: u64) -> Option<u8> {
        let r = Self::recent_slot(bits);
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
    /// The per-thread front of the memo whose id it holds (`None` while a
    /// task holds it, [`Decisions::with_front`]).
    static LOCAL: RefCell<Option<(u64, WindowTable)>> = const { RefCell::new(None) };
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
        self.with_front(|front| front.decide(key))
    }

    /// Runs `task` with this thread's front of the memo, held for the
    /// whole task (one thread-local access, not one a window). A task
    /// nested in another on the same thread (a controller that itself runs
    /// parallel work) gets a front of its own: the answers are the same,
    /// the shared map is.
    pub(super) fn with_front<R>(&self, task: impl FnOnce(&mut Front<'_, 'a>) -> R) -> R {
        let held = LOCAL.with(|local| local.borrow_mut().take());
        let table = match held {
            Some((id, table)) if id == self.id => table,
            _ => WindowTable::new(),
        };
        let mut front = Front {
            decisions: self,
            table,
        };
        let out = task(&mut front);
        LOCAL.with(|local| *local.borrow_mut() = Some((self.id, front.table)));
        out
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

/// The answer a stored code stands for.
fn answer(code: u8) -> Option<Decided> {
    (code != NO_MOVE).then(|| Decided {
        dir: Label::from_index(code & !PROVED).expect("a stored label"),
        proved_connected: code & PROVED != 0,
    })
}

/// A memo's per-thread front, held by one task ([`Decisions::with_front`]).
pub(super) struct Front<'d, 'a> {
    decisions: &'d Decisions<'a>,
    table: WindowTable,
}

impl Front<'_, '_> {
    /// Loads the recent-answer slot of window `bits`: called for every
    /// window of a state before any is answered, so their misses overlap.
    /// What it returns is [`Front::code`]'s `recent`.
    #[inline]
    pub(super) fn touch(&self, bits: u64) -> u64 {
        self.table.recent[WindowTable::recent_slot(bits)]
    }

    /// Loads the memo slot of window `bits` if `recent` (what
    /// [`Front::touch`] loaded) is another window's: the value is of no use,
    /// the line it brings is.
    #[inline]
    pub(super) fn touch_slot(&self, bits: u64, recent: u64) -> u64 {
        if recent & KEY_MASK == bits {
            0
        } else {
            self.table.slots[self.table.slot(bits)]
        }
    }

    /// The stored code of window `bits` (a key with a locally legal move),
    /// deciding it if no thread has: `recent` is what [`Front::touch`]
    /// loaded for it.
    #[inline]
    pub(super) fn code(&mut self, bits: u64, recent: u64) -> u8 {
        if recent & KEY_MASK == bits {
            return (recent >> 56) as u8;
        }
        if let Some(code) = self.table.get(bits) {
            return code;
        }
        let key = WindowKey::from_bits(bits).expect("a window key's bits");
        let code = self.decisions.shared(key);
        self.table.insert(bits, code);
        code
    }

    /// [`Front::code`] as a decision.
    #[inline]
    pub(super) fn decided(&mut self, bits: u64, recent: u64) -> Option<Decided> {
        answer(self.code(bits, recent))
    }

    /// The locally legal move decided in `key`, if any ([`Decisions::decided`]).
    pub(super) fn decide(&mut self, key: WindowKey) -> Option<Decided> {
        if legal_directions(key) == 0 {
            return None;
        }
        let bits = key.bits();
        self.decided(bits, self.touch(bits))
    }
}
