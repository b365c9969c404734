//! Evaluation: every start world × scheduler × seed, in parallel, as the
//! seed paper tests a controller on every rectangle (section IV).
//!
//! A key design decision is that the job list is the [`RunMatrix`]'s, in its
//! fixed order (starts as given, then schedulers, then seeds), and rayon
//! only maps it: `collect` keeps the order, and each episode depends on its
//! own seed alone, so the report is the same whatever the thread count.

use std::collections::BTreeMap;
use std::fmt::Write;

use rayon::prelude::*;
use serde::Serialize;

use crate::progress::Progress;
use crate::runtime::Controller;

use super::{
    run_decided, Decider, EpisodeReport, Outcome, RunMatrix, Scheduler, SimConfig, Start, DEFAULT_GOAL_DX,
};

/// One episode of an evaluation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EvalResult {
    pub rows: Option<u32>,
    pub cols: Option<u32>,
    pub world: String,
    #[serde(serialize_with = "scheduler_name")]
    pub scheduler: Scheduler,
    pub seed: u64,
    #[serde(serialize_with = "outcome_name")]
    pub outcome: Outcome,
    pub moves: u64,
    pub rounds: u64,
    pub blocked: u64,
    pub com_dx: f64,
    /// The goal distance, in the JSON only when it is not 5.
    #[serde(skip_serializing_if = "is_default_goal")]
    pub goal_dx: u32,
}

fn is_default_goal(goal_dx: &u32) -> bool {
    *goal_dx == DEFAULT_GOAL_DX
}

impl EvalResult {
    /// The result line of one episode of `world` under `cfg`.
    pub fn new(world: &Start, cfg: &SimConfig, report: &EpisodeReport) -> EvalResult {
        EvalResult {
            rows: world.rect.map(|r| r.0),
            cols: world.rect.map(|r| r.1),
            world: world.name.clone(),
            scheduler: cfg.scheduler(),
            seed: cfg.seed(),
            outcome: report.outcome,
            moves: report.moves,
            rounds: report.rounds,
            blocked: report.blocked,
            com_dx: report.com_dx,
            goal_dx: cfg.goal_dx(),
        }
    }

    /// The result as one JSON object.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("results always serialize")
    }

    /// The result as `key: value` lines for people.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "world: {}", self.world);
        match self.scheduler {
            Scheduler::Sequential => {
                let _ = writeln!(out, "scheduler: sequential");
            }
            Scheduler::Random => {
                let _ = writeln!(out, "scheduler: random (seed {})", self.seed);
            }
        }
        match self.outcome {
            Outcome::Disconnected { from, dir } => {
                let _ = writeln!(
                    out,
                    "outcome: disconnected (the module at {from} deciding {dir} would cut the robot)"
                );
            }
            o => {
                let _ = writeln!(out, "outcome: {}", o.name());
            }
        }
        let _ = writeln!(out, "moves: {}", self.moves);
        let _ = writeln!(out, "rounds: {}", self.rounds);
        let _ = writeln!(out, "blocked: {}", self.blocked);
        let _ = writeln!(out, "com_dx: {:.2}", self.com_dx);
        if !is_default_goal(&self.goal_dx) {
            let _ = writeln!(out, "goal_dx: {}", self.goal_dx);
        }
        out
    }
}

fn scheduler_name<S: serde::Serializer>(s: &Scheduler, ser: S) -> Result<S::Ok, S::Error> {
    ser.serialize_str(s.name())
}

fn outcome_name<S: serde::Serializer>(o: &Outcome, ser: S) -> Result<S::Ok, S::Error> {
    ser.serialize_str(o.name())
}

/// Every result, in job order, and the totals.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EvalReport {
    pub results: Vec<EvalResult>,
    pub success: usize,
    pub total: usize,
}

/// Runs every episode of the matrix, reporting each to `progress`.
pub fn eval(
    matrix: &RunMatrix,
    controller: &dyn Controller,
    progress: &dyn Progress,
) -> EvalReport {
    eval_decided(matrix, &controller, progress)
        .expect("a window controller begins every episode")
}

/// [`eval`] for any [`Decider`]: the first refusal in job order is the
/// error (whatever the thread count).
pub fn eval_decided(
    matrix: &RunMatrix,
    decider: &dyn Decider,
    progress: &dyn Progress,
) -> crate::Result<EvalReport> {
    let runs = matrix.runs();
    let bar = progress.stage("episodes", runs.len() as u64);
    let results: Vec<crate::Result<EvalResult>> = runs
        .par_iter()
        .map(|run| {
            let r = run_decided(&run.start.world, decider, &run.sim)
                .map_err(|e| super::for_start(e, &run.start.name))?;
            bar.inc(1);
            Ok(EvalResult::new(run.start, &run.sim, &r))
        })
        .collect();
    drop(bar);
    Ok(report(results.into_iter().collect::<crate::Result<_>>()?))
}

fn report(results: Vec<EvalResult>) -> EvalReport {
    let success = results.iter().filter(|r| r.outcome.is_success()).count();
    EvalReport {
        total: results.len(),
        success,
        results,
    }
}

/// A short cell text for one or more outcomes: the outcome's name for one
/// run, `k/N` successes for several.
pub(crate) fn cell_text(outcomes: &[Outcome]) -> String {
    match outcomes {
        [one] => match one {
            Outcome::Success => "ok".into(),
            Outcome::Disconnected { .. } => "cut".into(),
            Outcome::Stuck => "stuck".into(),
            Outcome::Timeout => "time".into(),
        },
        many => format!(
            "{}/{}",
            many.iter().filter(|o| o.is_success()).count(),
            many.len()
        ),
    }
}

/// One world's first result (for its name and size) and its outcomes over
/// the seeds of one scheduler.
pub(crate) type WorldOutcomes<'a> = (&'a EvalResult, Vec<Outcome>);

impl EvalReport {
    /// `{"results":[…],"success":N,"total":M}` on one line.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("reports always serialize")
    }

    /// The outcomes grouped by scheduler, then by world name, in job order.
    pub(crate) fn by_scheduler(&self) -> Vec<(Scheduler, Vec<WorldOutcomes<'_>>)> {
        let mut out: Vec<(Scheduler, Vec<WorldOutcomes<'_>>)> = Vec::new();
        for r in &self.results {
            let i = match out.iter().position(|(s, _)| *s == r.scheduler) {
                Some(i) => i,
                None => {
                    out.push((r.scheduler, Vec::new()));
                    out.len() - 1
                }
            };
            let worlds = &mut out[i].1;
            match worlds.iter_mut().find(|(w, _)| w.world == r.world) {
                Some((_, o)) => o.push(r.outcome),
                None => worlds.push((r, vec![r.outcome])),
            }
        }
        out
    }

    /// The human table: for each scheduler, rows × cols of outcomes
    /// (`ok`, `cut`, `stuck`, `time`, or `k/N` over seeds), then named
    /// worlds one a line, then the totals.
    pub fn table(&self) -> String {
        let mut out = String::new();
        for (scheduler, worlds) in self.by_scheduler() {
            let runs: usize = worlds.iter().map(|(_, o)| o.len()).sum();
            let ok: usize = worlds
                .iter()
                .map(|(_, o)| o.iter().filter(|x| x.is_success()).count())
                .sum();
            let _ = writeln!(out, "{scheduler}: {ok}/{runs} succeed");
            let mut grid: BTreeMap<(u32, u32), String> = BTreeMap::new();
            for (r, outcomes) in &worlds {
                if let (Some(rows), Some(cols)) = (r.rows, r.cols) {
                    grid.insert((rows, cols), cell_text(outcomes));
                }
            }
            let rows: Vec<u32> = grid
                .keys()
                .map(|k| k.0)
                .collect::<std::collections::BTreeSet<_>>()
                .into_iter()
                .collect();
            let cols: Vec<u32> = grid
                .keys()
                .map(|k| k.1)
                .collect::<std::collections::BTreeSet<_>>()
                .into_iter()
                .collect();
            if !grid.is_empty() {
                let _ = write!(out, "{:>10}", "rows/cols");
                for c in &cols {
                    let _ = write!(out, "{c:>6}");
                }
                out.push('\n');
                for r in &rows {
                    let _ = write!(out, "{r:>10}");
                    for c in &cols {
                        let t = grid.get(&(*r, *c)).map_or("-", String::as_str);
                        let _ = write!(out, "{t:>6}");
                    }
                    out.push('\n');
                }
            }
            for (r, outcomes) in &worlds {
                if r.rows.is_none() {
                    let _ = writeln!(out, "  {}: {}", r.world, cell_text(outcomes));
                }
            }
        }
        let _ = writeln!(out, "success: {}/{}", self.success, self.total);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::{FnController, Label};

    #[test]
    fn results_do_not_depend_on_the_thread_count() {
        let worlds = super::super::StartSet::rectangles("1..3x1..3".parse().unwrap()).unwrap();
        let busy = FnController(|k: crate::runtime::WindowKey| {
            let h = k.bits().wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 59;
            Label::from_index((h % 9) as u8).unwrap()
        });
        let cfg = RunMatrix::builder(worlds)
            .schedulers(&Scheduler::ALL)
            .seeds(3)
            .max_moves(300)
            .build()
            .unwrap();
        let run = |threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| eval(&cfg, &busy, &crate::progress::Silent))
        };
        let one = run(1);
        assert_eq!(one.total, 9 * 4);
        assert_eq!(one, run(2));
        assert_eq!(one.to_json(), run(3).to_json());
    }
}
