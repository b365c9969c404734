//! Large training sets made by lrc itself: the windows a controller reads
//! in its own episodes, labelled by that controller's decisions.
//!
//! The episodes run on every rectangle 2..=8 × 2..=8, first under the
//! sequential scheduler, then under the random scheduler with seeds 0, 1,
//! …, until `count` distinct windows have been read. A key design decision
//! is that each window is kept once, in the order it was first read: a rule
//! table labels a window the same every time, so repeats would only add
//! weight, and distinct windows are what makes a set hard for a learner
//! (the SVM merges repeats anyway). The same controller and count give the
//! same set, byte for byte, so tests and benchmarks generate their data
//! instead of committing it.

use std::collections::HashSet;

use crate::runtime::{Controller, Label, WindowKey};
use crate::sim::{run_episode_observed, Scheduler, SimConfig};

/// The rectangles the episodes start from (rows, columns), inclusive.
pub const EPISODE_SIDES: (u32, u32) = (2, 8);

/// Up to `count` distinct windows read by `controller` in its episodes,
/// each with the controller's decision, in order of first reading; fewer
/// when `max_seeds` random seeds do not reach that many.
pub fn episode_samples(
    controller: &dyn Controller,
    count: usize,
    max_seeds: u64,
) -> crate::Result<Vec<(WindowKey, Label)>> {
    let mut sims = vec![SimConfig::builder().build()?];
    for seed in 0..max_seeds {
        sims.push(
            SimConfig::builder()
                .scheduler(Scheduler::Random)
                .seed(seed)
                .build()?,
        );
    }
    let (lo, hi) = EPISODE_SIDES;
    let mut seen: HashSet<WindowKey> = HashSet::new();
    let mut out = Vec::with_capacity(count);
    'all: for sim in &sims {
        for rows in lo..=hi {
            for cols in lo..=hi {
                let world = crate::lattice::World::rectangle(rows, cols);
                run_episode_observed(&world, controller, sim, |_, _, key, label| {
                    if out.len() < count && seen.insert(key) {
                        out.push((key, label));
                    }
                });
                if out.len() >= count {
                    break 'all;
                }
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_are_distinct_labelled_by_the_controller_and_reproducible() {
        let table = crate::controllers::load("builtin:caterpillar").unwrap();
        let a = episode_samples(&table, 300, 3).unwrap();
        assert_eq!(a.len(), 300);
        let keys: HashSet<WindowKey> = a.iter().map(|s| s.0).collect();
        assert_eq!(keys.len(), a.len());
        assert!(a.iter().all(|&(k, l)| table.decide(k) == l));
        assert_eq!(a, episode_samples(&table, 300, 3).unwrap());
        assert!(a.iter().any(|s| s.1 != Label::Stay));
    }
}
