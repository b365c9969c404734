//! Evaluation: every start world × scheduler × seed, in parallel, as the
//! seed paper tests a controller on every rectangle (section IV).
//!
//! A key design decision is that the job list is built first, in a fixed
//! order (worlds as given, then schedulers, then seeds), and rayon only maps
//! it: `collect` keeps the order, and each episode depends on its own seed
//! alone, so the report is the same whatever the thread count.

use std::collections::BTreeMap;
use std::fmt::Write;

use rayon::prelude::*;
use serde::Serialize;

use crate::lattice::World;
use crate::runtime::Controller;

use super::{run_episode, EpisodeReport, Outcome, Scheduler, SimConfig, DEFAULT_GOAL_DX};

/// A start world of an evaluation, with the name results are reported by.
#[derive(Clone, Debug)]
pub struct StartWorld {
    /// `ROWSxCOLS` for a rectangle, else the file it came from.
    pub name: String,
    /// The rectangle's size, if it is one.
    pub rect: Option<(u32, u32)>,
    pub world: World,
    /// How far the centre of mass must advance for success: 5 cells unless
    /// the world file sets a `goal` ([`StartWorld::with_goal_dx`]).
    pub goal_dx: u32,
}

impl StartWorld {
    /// The `rows × cols` rectangle on a floor, named `ROWSxCOLS`.
    pub fn rectangle(rows: u32, cols: u32) -> StartWorld {
        StartWorld {
            name: format!("{rows}x{cols}"),
            rect: Some((rows, cols)),
            world: World::rectangle(rows, cols),
            goal_dx: DEFAULT_GOAL_DX,
        }
    }

    /// The same start with another goal distance (at least 1 cell; a world
    /// file's `goal` line is checked when it is read).
    pub fn with_goal_dx(mut self, goal_dx: u32) -> StartWorld {
        self.goal_dx = goal_dx;
        self
    }

    /// The settings of one episode from this start: `base` with the start's
    /// goal distance.
    pub fn sim_config(&self, base: crate::sim::SimConfigBuilder) -> crate::Result<SimConfig> {
        base.goal_dx(self.goal_dx).build()
    }

    /// A named world (from a file). Refuses a world whose bounding box
    /// holds more than [`MAX_BOX_CELLS`] cells: the simulator lays its grid
    /// over that box.
    pub fn named(name: impl Into<String>, world: World) -> crate::Result<StartWorld> {
        let name = name.into();
        if let Some((lo, hi)) = world.bounds() {
            let cells = (hi.x as i64 - lo.x as i64 + 1) * (hi.y as i64 - lo.y as i64 + 1);
            if cells > MAX_BOX_CELLS {
                return Err(crate::Diagnostic::file(
                    &name,
                    format!(
                        "the world spans {}..{} × {}..{}: more than {MAX_BOX_CELLS} cells",
                        lo.x, hi.x, lo.y, hi.y
                    ),
                )
                .into());
            }
        }
        Ok(StartWorld {
            name,
            rect: None,
            world,
            goal_dx: DEFAULT_GOAL_DX,
        })
    }
}

/// The settings of an evaluation. Build with [`EvalConfig::builder`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EvalConfig {
    schedulers: Vec<Scheduler>,
    seeds: u64,
    max_moves: Option<u64>,
}

impl EvalConfig {
    pub fn builder() -> EvalConfigBuilder {
        EvalConfigBuilder(EvalConfig {
            schedulers: vec![Scheduler::Sequential],
            seeds: 1,
            max_moves: None,
        })
    }

    pub fn schedulers(&self) -> &[Scheduler] {
        &self.schedulers
    }

    /// The seeds one scheduler runs with: `0..seeds` for the random one,
    /// `0` alone for the sequential one (it does not use the seed).
    fn seeds_for(&self, scheduler: Scheduler) -> std::ops::Range<u64> {
        match scheduler {
            Scheduler::Sequential => 0..1,
            Scheduler::Random => 0..self.seeds,
        }
    }
}

/// Builds an [`EvalConfig`]; each setting documents its default.
#[derive(Clone, Debug)]
pub struct EvalConfigBuilder(EvalConfig);

impl EvalConfigBuilder {
    /// The schedulers to run, in this order (duplicates are dropped).
    /// Default: sequential alone.
    pub fn schedulers(mut self, schedulers: &[Scheduler]) -> Self {
        let mut list = Vec::new();
        for &s in schedulers {
            if !list.contains(&s) {
                list.push(s);
            }
        }
        self.0.schedulers = list;
        self
    }

    /// How many seeds (0..N, at most [`MAX_SEEDS`]) the random scheduler
    /// runs. Default: 1.
    pub fn seeds(mut self, seeds: u64) -> Self {
        self.0.seeds = seeds;
        self
    }

    /// The move budget of every episode. Default: that of
    /// [`SimConfig::move_budget`].
    pub fn max_moves(mut self, max_moves: u64) -> Self {
        self.0.max_moves = Some(max_moves);
        self
    }

    /// Validates: at least one scheduler, one seed and one move.
    pub fn build(self) -> crate::Result<EvalConfig> {
        if self.0.schedulers.is_empty() {
            return Err(crate::Error::usage("give at least one scheduler"));
        }
        if self.0.seeds == 0 || self.0.seeds > MAX_SEEDS {
            return Err(crate::Error::usage(format!(
                "--seeds must be between 1 and {MAX_SEEDS}"
            )));
        }
        if self.0.max_moves == Some(0) {
            return Err(crate::Error::usage("the move budget must be at least 1"));
        }
        Ok(self.0)
    }
}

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
    pub fn new(world: &StartWorld, cfg: &SimConfig, report: &EpisodeReport) -> EvalResult {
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

/// Runs every start world under every configured scheduler and seed.
pub fn eval(worlds: &[StartWorld], controller: &dyn Controller, cfg: &EvalConfig) -> EvalReport {
    let mut jobs = Vec::new();
    for w in worlds {
        for &s in &cfg.schedulers {
            for seed in cfg.seeds_for(s) {
                jobs.push((w, s, seed));
            }
        }
    }
    let bar = crate::progress::bar(jobs.len() as u64, "episodes");
    let results: Vec<EvalResult> = jobs
        .par_iter()
        .map(|&(w, scheduler, seed)| {
            let mut b = SimConfig::builder().scheduler(scheduler).seed(seed);
            if let Some(m) = cfg.max_moves {
                b = b.max_moves(m);
            }
            let sim = w
                .sim_config(b)
                .expect("validated by EvalConfigBuilder::build and the world file");
            let r = run_episode(&w.world, controller, &sim);
            bar.inc(1);
            EvalResult::new(w, &sim, &r)
        })
        .collect();
    bar.finish_and_clear();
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
                let _ = write!(out, "{:>10}", "rows\\cols");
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

/// The most seeds an evaluation runs per world.
pub const MAX_SEEDS: u64 = 100_000;

/// The largest bounding box (in cells) of a start world from a file.
pub const MAX_BOX_CELLS: i64 = 20_000_000;

/// The largest robot a `--rect` may ask for (a million modules).
pub const MAX_MODULES: u64 = 1_000_000;

/// Parses `ROWSxCOLS` (both at least 1, at most [`MAX_MODULES`] modules).
pub fn parse_rect(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("`{s}` is not a size: expected ROWSxCOLS such as 8x8");
    let (r, c) = s.split_once('x').ok_or_else(bad)?;
    let rows: u32 = r.trim().parse().map_err(|_| bad())?;
    let cols: u32 = c.trim().parse().map_err(|_| bad())?;
    if rows == 0 || cols == 0 {
        return Err(format!("`{s}`: rows and columns must be at least 1"));
    }
    if rows as u64 * cols as u64 > MAX_MODULES {
        return Err(format!("`{s}`: at most {MAX_MODULES} modules"));
    }
    Ok((rows, cols))
}

/// Parses an inclusive range `A..B` (or a single number `A`), 1 ≤ A ≤ B ≤ 1000.
pub fn parse_range(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("`{s}` is not a range: expected A..B such as 2..8, or one number");
    let (a, b) = match s.split_once("..") {
        Some((a, b)) => (a, b),
        None => (s, s),
    };
    let a: u32 = a.trim().parse().map_err(|_| bad())?;
    let b: u32 = b.trim().parse().map_err(|_| bad())?;
    if a == 0 || a > b || b > 1000 {
        return Err(format!("`{s}`: expected 1 ≤ A ≤ B ≤ 1000"));
    }
    Ok((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::Pos;
    use crate::runtime::{FnController, Label};

    #[test]
    fn sizes_and_ranges_are_checked() {
        assert_eq!(parse_rect("8x8"), Ok((8, 8)));
        assert_eq!(parse_rect("2x30"), Ok((2, 30)));
        assert!(parse_rect("0x3").unwrap_err().contains("at least 1"));
        assert!(parse_rect("8by8").unwrap_err().contains("ROWSxCOLS"));
        assert!(parse_rect("2000x2000").unwrap_err().contains("at most"));
        assert_eq!(parse_range("2..8"), Ok((2, 8)));
        assert_eq!(parse_range("4"), Ok((4, 4)));
        assert!(parse_range("8..2").is_err());
        assert!(parse_range("a..b").is_err());
        let far = World::new(true, [Pos::new(0, 0), Pos::new(1_000_000, 100)], []).unwrap();
        let err = StartWorld::named("far.world", far).unwrap_err().to_string();
        assert!(err.contains("far.world: error: the world spans"), "{err}");
    }

    #[test]
    fn results_do_not_depend_on_the_thread_count() {
        let worlds: Vec<_> = (1..4)
            .flat_map(|r| (1..4).map(move |c| StartWorld::rectangle(r, c)))
            .collect();
        let busy = FnController(|k: crate::runtime::WindowKey| {
            let h = k.bits().wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 59;
            Label::from_index((h % 9) as u8).unwrap()
        });
        let cfg = EvalConfig::builder()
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
            pool.install(|| eval(&worlds, &busy, &cfg))
        };
        let one = run(1);
        assert_eq!(one.total, 9 * 4);
        assert_eq!(one, run(2));
        assert_eq!(one.to_json(), run(3).to_json());
    }
}
