//! Turn orders: who moves when in a round (`MODEL.md`, "Episodes").
//!
//! A key design decision is that the random order is portable: the
//! generator is `rand_pcg::Pcg64` seeded with `seed_from_u64(seed)`, and the
//! permutation and the bounded draws are written out here (not taken from a
//! library whose algorithm may change), so the same seed gives the same
//! episode on every platform and in every version of lrc.
//!
//! The random permutation of a round, exactly: start from the modules
//! sorted by x then y (the sequential order); for i = n−1 down to 1, draw
//! j = `below(i + 1)` and swap entries i and j. `below(b)` draws `next_u64`
//! values until one is < b·⌊2⁶⁴ / b⌋ and returns it modulo b.

use std::fmt;
use std::str::FromStr;

use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64;

use super::grid::{Grid, ModuleId};

/// The order of turns in a round.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Scheduler {
    /// Modules sorted by x, then y, of their positions at the round's start.
    Sequential,
    /// A fresh seeded permutation each round.
    Random,
}

impl Scheduler {
    /// Both schedulers, sequential first.
    pub const ALL: [Scheduler; 2] = [Scheduler::Sequential, Scheduler::Random];

    /// `sequential` or `random`.
    pub const fn name(self) -> &'static str {
        match self {
            Scheduler::Sequential => "sequential",
            Scheduler::Random => "random",
        }
    }
}

impl fmt::Display for Scheduler {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Scheduler {
    type Err = String;

    fn from_str(s: &str) -> Result<Scheduler, String> {
        match s {
            "sequential" => Ok(Scheduler::Sequential),
            "random" => Ok(Scheduler::Random),
            _ => Err(format!(
                "unknown scheduler `{s}`: expected sequential or random"
            )),
        }
    }
}

/// The turn order of one episode: the state the scheduler carries from
/// round to round.
pub(crate) struct TurnOrder {
    scheduler: Scheduler,
    rng: Pcg64,
    order: Vec<ModuleId>,
}

impl TurnOrder {
    pub(crate) fn new(scheduler: Scheduler, seed: u64, modules: usize) -> TurnOrder {
        TurnOrder {
            scheduler,
            rng: Pcg64::seed_from_u64(seed),
            order: (0..modules as ModuleId).collect(),
        }
    }

    /// The order of the round that starts now.
    pub(crate) fn next_round(&mut self, grid: &Grid) -> &[ModuleId] {
        // The previous order is nearly sorted after a round, which the
        // adaptive sort exploits; positions are distinct, so the result
        // does not depend on the previous order.
        self.order.sort_by_key(|&m| grid.pos(m));
        if self.scheduler == Scheduler::Random {
            shuffle(&mut self.order, &mut self.rng);
        }
        &self.order
    }
}

/// Fisher–Yates from the end, as the module documentation states.
pub(crate) fn shuffle<T>(items: &mut [T], rng: &mut impl RngCore) {
    for i in (1..items.len()).rev() {
        let j = below(rng, i as u64 + 1) as usize;
        items.swap(i, j);
    }
}

/// A uniform draw from `0..bound` (`bound` ≥ 1) by rejection.
pub(crate) fn below(rng: &mut impl RngCore, bound: u64) -> u64 {
    let zone = (u64::MAX / bound) * bound;
    loop {
        let v = rng.next_u64();
        if v < zone {
            return v % bound;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_random_order_is_pinned() {
        // These numbers are the portable contract: if they change, every
        // recorded random episode changes.
        let mut rng = Pcg64::seed_from_u64(7);
        let mut items: Vec<u32> = (0..10).collect();
        shuffle(&mut items, &mut rng);
        insta::assert_debug_snapshot!(items);
        let mut rng = Pcg64::seed_from_u64(0);
        assert_eq!(below(&mut rng, 1), 0);
        assert!((0..100).all(|_| below(&mut rng, 3) < 3));
    }

    #[test]
    fn names_round_trip() {
        for s in Scheduler::ALL {
            assert_eq!(s.name().parse::<Scheduler>(), Ok(s));
        }
        assert!("fifo".parse::<Scheduler>().is_err());
    }
}
