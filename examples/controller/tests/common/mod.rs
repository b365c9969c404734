//! What the controller's tests and benchmark share: the interpreted tables
//! (lrc's parser and `TableController`), the episode matrix 2..8 × 2..8
//! under both schedulers, and the windows those episodes meet (sorted and
//! once each for the tests, in order and with repeats for the benchmark).

#![allow(dead_code, reason = "each test binary uses a different part")]

use std::collections::BTreeSet;
use std::path::Path;

use lrc::rules::TableController;
use lrc::runtime::WindowKey;
use lrc::sim::{run_episode_observed, RunMatrix, SimConfig, Start, StartSet};

/// Seeds of the random scheduler's episodes (the sequential one has one).
pub const RANDOM_SEEDS: u64 = 3;

/// The table of `path` (relative to the workspace root), interpreted.
pub fn interpreted(path: &str) -> (lrc::rules::Table, TableController) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let source = lrc::io::read_source(&root.join(path)).expect("the table reads");
    let table = lrc::rules::parse(&source).expect("the table parses");
    let controller = table.controller();
    (table, controller)
}

/// Every episode of the matrix (lrc's shared `RunMatrix`): start and
/// configuration, the trace recorded.
pub fn episodes() -> Vec<(Start, SimConfig)> {
    let matrix = RunMatrix::builder(StartSet::default_rectangles())
        .sequential_and_random(RANDOM_SEEDS)
        .build()
        .expect("a valid matrix");
    matrix
        .runs()
        .into_iter()
        .map(|run| {
            let base = SimConfig::builder()
                .scheduler(run.sim.scheduler())
                .seed(run.sim.seed())
                .record_trace(true);
            let cfg = run.start.sim_config(base).expect("a valid configuration");
            (run.start.clone(), cfg)
        })
        .collect()
}

/// Every decision the interpreted table's episodes make, in the order
/// they make it (repeats kept): the windows a module actually meets, for
/// the benchmark.
pub fn episode_stream(table: &TableController) -> Vec<WindowKey> {
    let mut stream = Vec::new();
    for (start, cfg) in episodes() {
        run_episode_observed(&start.world, table, &cfg, |_, _, key, _| stream.push(key));
    }
    stream
}

/// The windows the interpreted table's episodes meet, sorted, once each.
pub fn episode_windows(table: &TableController) -> Vec<WindowKey> {
    let mut seen = BTreeSet::new();
    for (start, cfg) in episodes() {
        run_episode_observed(&start.world, table, &cfg, |_, _, key, _| {
            seen.insert(key);
        });
    }
    seen.into_iter().collect()
}
