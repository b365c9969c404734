//! Enumeration: the 5×5 windows a controller's modules reach from a start
//! set, the collected set the minimiser must reproduce.
//!
//! Three sources, all deterministic and gathered into one sorted set:
//! - the training windows;
//! - every window a module reads in the controller's episodes of a
//!   [`RunMatrix`] (start worlds × schedulers × seeds; the simulator's
//!   observer, so the episode rules are the simulator's own);
//! - where the start world is small enough, a breadth-first search over
//!   every scheduling order ([`explore_orders`]), with a state bound and a
//!   report of the worlds where it was hit (up to translation on a flat
//!   floor; on a course, positions as they are, up to the start's goal).
//!
//! A key design decision is that decisions are memoised per window
//! ([`Memoized`]): a learned model costs a kernel sum per decision, and the
//! episodes and the search ask about the same windows again and again.

mod orders;

use std::collections::{BTreeMap, BTreeSet};

pub use orders::{explore_orders, OrdersReport};

use crate::memo::Memoized;
use crate::progress::Progress;
use crate::runtime::{Controller, Label, WindowKey};
use crate::sim::{run_episode_observed, Run, RunMatrix, Start};

/// What the all-orders search explores (the episodes are the
/// [`RunMatrix`]'s). Build with [`EnumerateConfig::builder`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EnumerateConfig {
    state_bound: usize,
    orders_max_modules: usize,
}

impl Default for EnumerateConfig {
    fn default() -> Self {
        EnumerateConfig::builder().build()
    }
}

impl EnumerateConfig {
    /// A builder with every setting at its default.
    pub fn builder() -> EnumerateConfigBuilder {
        EnumerateConfigBuilder(EnumerateConfig {
            state_bound: 2_000,
            orders_max_modules: 12,
        })
    }

    pub fn state_bound(&self) -> usize {
        self.state_bound
    }

    pub fn orders_max_modules(&self) -> usize {
        self.orders_max_modules
    }
}

/// Builds an [`EnumerateConfig`]; each setting documents its default.
#[derive(Clone, Debug)]
pub struct EnumerateConfigBuilder(EnumerateConfig);

impl EnumerateConfigBuilder {
    /// States the all-orders search explores per start world before it
    /// stops. Default 2 000.
    pub fn state_bound(mut self, bound: usize) -> Self {
        self.0.state_bound = bound;
        self
    }

    /// Start worlds with at most this many modules get the all-orders
    /// search (0: none). Default 12 (a 3×4 rectangle).
    pub fn orders_max_modules(mut self, n: usize) -> Self {
        self.0.orders_max_modules = n;
        self
    }

    /// Every value is valid (a bound of 0 stops each search at once).
    pub fn build(self) -> EnumerateConfig {
        self.0
    }
}

/// The all-orders search of one start world.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OrdersRun {
    pub start: String,
    pub report: OrdersReport,
}

/// The collected windows and how they were found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Enumeration {
    /// Every collected window, sorted.
    pub windows: BTreeSet<WindowKey>,
    /// Windows from the training set alone.
    pub training: usize,
    /// Episodes run.
    pub episodes: usize,
    /// The all-orders searches, in start order.
    pub orders: Vec<OrdersRun>,
}

impl Enumeration {
    /// States explored by all the all-orders searches together.
    pub fn states(&self) -> usize {
        self.orders.iter().map(|o| o.report.states).sum()
    }

    /// The starts whose search hit the state bound.
    pub fn bound_hit(&self) -> Vec<&str> {
        self.orders
            .iter()
            .filter(|o| !o.report.complete)
            .map(|o| o.start.as_str())
            .collect()
    }
}

/// Every window of every episode of `controller` in the matrix, plus the
/// all-orders search on small starts and the training windows.
pub fn enumerate(
    matrix: &RunMatrix,
    controller: &dyn Controller,
    training: &[WindowKey],
    cfg: &EnumerateConfig,
    progress: &dyn Progress,
) -> Enumeration {
    let memo = Memoized::new(controller);
    let seen = episode_windows(matrix, &[&memo], progress);
    let mut out = enumerate_orders(matrix.starts(), &memo, training, cfg);
    out.windows.extend(seen);
    out.episodes = matrix.runs().len();
    out
}

/// Every window a module reads in its turn, in the matrix's episodes of
/// each controller (through the simulator's observer, so the episode rules
/// are the simulator's own). `diff` and `check` collect their windows here.
pub fn episode_windows(
    matrix: &RunMatrix,
    controllers: &[&dyn Controller],
    progress: &dyn Progress,
) -> BTreeSet<WindowKey> {
    use rayon::prelude::*;
    let runs = matrix.runs();
    let jobs: Vec<(&Run<'_>, &dyn Controller)> = runs
        .iter()
        .flat_map(|run| controllers.iter().map(move |&c| (run, c)))
        .collect();
    let bar = progress.stage("episodes", jobs.len() as u64);
    let seen: Vec<BTreeSet<WindowKey>> = jobs
        .par_iter()
        .map(|&(run, controller)| {
            let mut windows = BTreeSet::new();
            run_episode_observed(&run.start.world, controller, &run.sim, |_, _, key, _| {
                windows.insert(key);
            });
            bar.inc(1);
            windows
        })
        .collect();
    drop(bar);
    seen.into_iter().flatten().collect()
}

/// The all-orders part of enumeration: searches every small enough start
/// and adds the training windows.
pub fn enumerate_orders(
    starts: &[Start],
    controller: &dyn Controller,
    training: &[WindowKey],
    cfg: &EnumerateConfig,
) -> Enumeration {
    use rayon::prelude::*;
    let memo = Memoized::new(controller);
    let searched: Vec<(OrdersRun, BTreeSet<WindowKey>)> = starts
        .par_iter()
        .filter(|s| s.world.modules().len() <= cfg.orders_max_modules)
        .map(|s| {
            let mut windows = BTreeSet::new();
            let report = explore_orders(&s.world, s.goal_dx, &memo, cfg.state_bound, &mut windows);
            let run = OrdersRun {
                start: s.name.clone(),
                report,
            };
            (run, windows)
        })
        .collect();
    let mut windows: BTreeSet<WindowKey> = training.iter().copied().collect();
    let training = windows.len();
    let mut orders = Vec::new();
    for (run, found) in searched {
        windows.extend(found);
        orders.push(run);
    }
    Enumeration {
        windows,
        training,
        episodes: 0,
        orders,
    }
}

/// Labels every window with the controller's decision.
pub fn label_all(
    windows: &BTreeSet<WindowKey>,
    controller: &dyn Controller,
) -> BTreeMap<WindowKey, Label> {
    use rayon::prelude::*;
    let keys: Vec<WindowKey> = windows.iter().copied().collect();
    let labels: Vec<Label> = keys.par_iter().map(|&k| controller.decide(k)).collect();
    keys.into_iter().zip(labels).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::{check_local, Cell};
    use crate::progress::Silent;
    use crate::runtime::FnController;
    use crate::sim::{Scheduler, SimConfig, StartSet};

    fn eastward(key: WindowKey) -> Label {
        let cell = |dx, dy| key.at(dx, dy).unwrap_or(Cell::Empty);
        for dir in [Label::NE, Label::E, Label::SE] {
            if cell(0, 1) == Cell::Empty && check_local(cell, dir).is_ok() {
                return dir;
            }
        }
        Label::Stay
    }

    #[test]
    fn orders_search_small_starts_and_reports_the_bound() {
        let c = FnController(eastward);
        let starts = StartSet::rectangles("2..3x2..5".parse().unwrap()).unwrap();
        let cfg = EnumerateConfig::builder()
            .orders_max_modules(9)
            .state_bound(50)
            .build();
        let e = enumerate_orders(&starts, &c, &[WindowKey::LONE], &cfg);
        let searched: Vec<&str> = e.orders.iter().map(|o| o.start.as_str()).collect();
        assert_eq!(searched, ["2x2", "2x3", "2x4", "3x2", "3x3"]);
        assert_eq!(e.training, 1);
        assert!(e.windows.contains(&WindowKey::LONE));
        assert!(e.states() >= 5);
        for o in &e.orders {
            assert!(o.report.states <= 50);
            assert_eq!(o.report.complete, o.report.states < 50, "{}", o.start);
        }
        assert_eq!(
            e,
            enumerate_orders(&starts, &c, &[WindowKey::LONE], &cfg),
            "deterministic"
        );
        let labels = label_all(&e.windows, &Memoized::new(&c));
        assert!(labels.iter().all(|(&k, &l)| eastward(k) == l));
    }

    #[test]
    fn episodes_add_the_windows_of_every_schedule() {
        let c = FnController(eastward);
        let mut starts = StartSet::new();
        starts.push(Start::rectangle(2, 5));
        starts.push(Start::rectangle(4, 4));
        let matrix = RunMatrix::builder(starts.clone())
            .sequential_and_random(3)
            .build()
            .unwrap();
        let cfg = EnumerateConfig::builder().orders_max_modules(0).build();
        let e = enumerate(&matrix, &c, &[], &cfg, &Silent);
        assert_eq!(e.episodes, 2 * (1 + 3));
        assert!(e.orders.is_empty());
        // The first turn of the sequential order is the south-west corner's,
        // in the start world.
        for s in starts.iter() {
            let corner = crate::lattice::Pos::new(0, 0);
            assert!(e.windows.contains(&s.world.window(corner)));
        }
        // Replaying one episode through the observer sees nothing new.
        let sim = SimConfig::builder()
            .scheduler(Scheduler::Random)
            .seed(2)
            .build()
            .unwrap();
        run_episode_observed(&starts[1].world, &c, &sim, |_, _, k, _| {
            assert!(e.windows.contains(&k));
        });
        assert_eq!(
            e,
            enumerate(&matrix, &c, &[], &cfg, &Silent),
            "deterministic"
        );
    }
}
