//! The `lrc compile` pipeline: demonstrations → training set → model →
//! collected windows → minimised rule table → `.lr` text, with a report.
//!
//! Stages, in order, each timed for the report: **train** (parameters by
//! LOOCV over the grid, or `Select::Gait`: the grid model whose gait
//! succeeds on most of the start set under both schedulers and whose small
//! starts the verifier proves most of, LOOCV breaking ties), **enumerate**
//! (the model's episodes, the all-orders search, the training windows),
//! **label** (the model's decision on every collected window), **minimise**,
//! **emit** (the table and its text) and **evaluate** (the table and the
//! model on the start set, episode against episode).
//!
//! A key design decision is that [`compile`] returns values only: the table,
//! its text and a [`CompileReport`]; the caller writes the file (atomically,
//! through `io`) and prints the report. The report's timings are the only
//! part that varies between runs, and they never reach the `.lr` text.

mod report;

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use crate::dataset::TrainingSet;
use crate::demo::DemoSet;
use crate::diag::{Error, Result};
use crate::emit::{self, Provenance};
use crate::enumerate::{self, EnumerateConfig, Enumeration};
use crate::memo::Memoized;
use crate::learn::{self, GridPoint, GridReport, GridSettings, Model, ModelKind};
use crate::minimise::{self, MinimiseConfig, Minimised};
use crate::progress::{Progress, Silent};
use crate::rules::Table;
use crate::runtime::{Controller, Label, WindowKey};
use crate::sim::{self, EvalReport, RunMatrix, Scheduler};

/// How the model's parameters are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Select {
    /// The grid point with the fewest leave-one-out errors.
    Loocv,
    /// The grid point whose gait does best on the start set: the share of
    /// sequential episodes that succeed, plus the share of random ones
    /// (seeds `0..GAIT_SELECT_SEEDS`), plus the share of the verifier's
    /// verdicts that hold on the start set's small starts (at most
    /// [`GAIT_SELECT_VERIFY_MODULES`] modules, every turn order: safety
    /// and progress, a proved property 2 points, an unknown one 1, a
    /// failed one 0), so each weighs the same; LOOCV errors break ties (the
    /// seed found LOOCV a poor guide to a gait, section VI). Without small
    /// starts the verdicts are left out.
    Gait,
}

impl Select {
    pub fn name(self) -> &'static str {
        match self {
            Select::Loocv => "loocv",
            Select::Gait => "gait",
        }
    }
}

/// Everything `compile` needs besides the demonstrations. Build with
/// [`CompileConfig::builder`]; every part has a documented default.
#[derive(Clone, Debug)]
pub struct CompileConfig {
    grid: GridSettings,
    select: Select,
    matrix: RunMatrix,
    enumerate: EnumerateConfig,
    minimise: MinimiseConfig,
    name: String,
    verify: Option<crate::verify::VerifySettings>,
    held_out: bool,
    guarded: bool,
}

/// The largest start `--verify` verifies: every start up to 3 × 4 searches
/// completely in well under a second for the compiled tables.
pub const VERIFY_MAX_MODULES: usize = 12;

impl CompileConfig {
    /// The defaults for a model kind (see each setter of
    /// [`CompileConfigBuilder`]).
    pub fn builder(kind: ModelKind) -> CompileConfigBuilder {
        CompileConfigBuilder(CompileConfig {
            grid: GridSettings::builder(kind).build(),
            select: Select::Loocv,
            matrix: default_matrix(),
            enumerate: EnumerateConfig::default(),
            minimise: MinimiseConfig::default(),
            name: "compiled".to_string(),
            verify: None,
            held_out: true,
            guarded: true,
        })
    }

    /// The classifier and its grids.
    pub fn grid(&self) -> &GridSettings {
        &self.grid
    }

    pub fn select(&self) -> Select {
        self.select
    }

    /// The episodes of enumeration and of the agreement check.
    pub fn matrix(&self) -> &RunMatrix {
        &self.matrix
    }

    pub fn enumerate(&self) -> &EnumerateConfig {
        &self.enumerate
    }

    pub fn minimise(&self) -> &MinimiseConfig {
        &self.minimise
    }

    /// The table's name in its header.
    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn verify(&self) -> Option<&crate::verify::VerifySettings> {
        self.verify.as_ref()
    }

    pub fn held_out(&self) -> bool {
        self.held_out
    }

    pub fn guarded(&self) -> bool {
        self.guarded
    }

    /// This configuration as a builder, to change a part of it.
    pub fn to_builder(&self) -> CompileConfigBuilder {
        CompileConfigBuilder(self.clone())
    }
}

/// Builds a [`CompileConfig`]; [`CompileConfigBuilder::build`] checks the
/// table name.
#[derive(Clone, Debug)]
pub struct CompileConfigBuilder(CompileConfig);

impl CompileConfigBuilder {
    /// The classifier and its grids (a given parameter is a grid of one).
    /// Default: the kind's default grids ([`GridSettings::builder`]).
    pub fn grid(mut self, grid: GridSettings) -> Self {
        self.0.grid = grid;
        self
    }

    /// How the grid point is chosen. Default: [`Select::Loocv`].
    pub fn select(mut self, select: Select) -> Self {
        self.0.select = select;
        self
    }

    /// The episodes of enumeration and of the agreement check (and the
    /// start set of `Select::Gait`). Default: rectangles 2..8 × 2..8 on a
    /// floor, the sequential scheduler and the random one with seeds 0..8
    /// ([`default_matrix`]).
    pub fn matrix(mut self, matrix: RunMatrix) -> Self {
        self.0.matrix = matrix;
        self
    }

    /// Default: [`EnumerateConfig::default`].
    pub fn enumerate(mut self, enumerate: EnumerateConfig) -> Self {
        self.0.enumerate = enumerate;
        self
    }

    /// Default: [`MinimiseConfig::default`].
    pub fn minimise(mut self, minimise: MinimiseConfig) -> Self {
        self.0.minimise = minimise;
        self
    }

    /// The table's name in its header, one line, not empty. Default
    /// `compiled`.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.0.name = name.into();
        self
    }

    /// Verify the compiled table (`lrc verify`) on the starts with at most
    /// [`VERIFY_MAX_MODULES`] modules. Default: `None` (not verified).
    pub fn verify(mut self, verify: Option<crate::verify::VerifySettings>) -> Self {
        self.0.verify = verify;
        self
    }

    /// Compare the table with the model on episodes the enumeration did not
    /// run (other seeds, larger rectangles). Default: true.
    pub fn held_out(mut self, held_out: bool) -> Self {
        self.0.held_out = held_out;
        self
    }

    /// Guarded (the default, true): the table is run behind the runtime's
    /// guard ([`crate::runtime::guard`]: a move the window cannot prove
    /// keeps the robot connected is STAY), and so is the model it is
    /// distilled from, for the enumeration, the minimiser and the
    /// evaluation alike. False writes `meta unguarded` into the header:
    /// the table's moves are then executed unchecked.
    pub fn guarded(mut self, guarded: bool) -> Self {
        self.0.guarded = guarded;
        self
    }

    /// The configuration, or a usage error when the name is empty or not
    /// one line (a table header could not hold it).
    pub fn build(self) -> Result<CompileConfig> {
        let name = &self.0.name;
        if name.trim().is_empty() || name.contains(['\n', '\r']) {
            return Err(Error::usage(format!(
                "the table name {name:?} must be one line of text"
            )));
        }
        Ok(self.0)
    }
}

/// The default episodes, [`StartDefaults::COMPILE`]'s: rectangles
/// 2..8 × 2..8, the sequential scheduler and the random one with seeds 0..8.
pub fn default_matrix() -> RunMatrix {
    crate::sim::StartSpec::default()
        .run_matrix(&crate::sim::StartDefaults::COMPILE)
        .expect("the default matrix is valid")
}

/// The time one stage took.
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    pub name: &'static str,
    pub time: Duration,
}

/// The table and the model, episode by episode, on the start set.
#[derive(Clone, Debug)]
pub struct Agreement {
    /// The table's evaluation.
    pub table: EvalReport,
    /// The model's evaluation, same jobs in the same order.
    pub model: EvalReport,
    /// Episodes whose outcome, moves and rounds differ.
    pub differing: Vec<String>,
    /// The same comparison on episodes the enumeration never ran.
    pub held_out: Option<HeldOut>,
}

/// The table against the model on episodes the enumeration did not run:
/// the random scheduler with seeds `seeds..2·seeds` on the start set, and
/// both schedulers on the rectangles one row and one column larger than
/// the start set's largest.
#[derive(Clone, Debug, PartialEq)]
pub struct HeldOut {
    /// What was run, in words.
    pub what: String,
    pub episodes: usize,
    /// Episodes the table wins / the model wins.
    pub table_success: usize,
    pub model_success: usize,
    /// Episodes whose outcome, moves or rounds differ.
    pub differing: Vec<String>,
}

/// What a compile run did.
#[derive(Clone, Debug)]
pub struct CompileReport {
    pub samples: usize,
    pub grid: GridReport,
    /// Index of the chosen point in `grid.points`.
    pub chosen: usize,
    pub select: Select,
    pub model_summary: String,
    pub enumeration: Enumeration,
    pub minimised: Minimised,
    pub agreement: Agreement,
    /// The verifier's verdicts on the small starts, with `--verify`.
    pub verification: Option<crate::verify::Report>,
    pub stages: Vec<Stage>,
    /// Guarded: how many collected windows the model moves in and the
    /// table stays in, because the window cannot prove the move keeps the
    /// robot connected (`None` for an unguarded table).
    pub guard_stays: Option<usize>,
}

impl CompileReport {
    pub fn chosen(&self) -> &GridPoint {
        &self.grid.points[self.chosen]
    }
}

/// The outputs of a compile run.
#[derive(Clone, Debug)]
pub struct Compiled {
    pub table: Table,
    /// The `.lr` text of `table`.
    pub text: String,
    pub model: Model,
    /// Every collected window and the model's label for it.
    pub decisions: BTreeMap<WindowKey, Label>,
    pub report: CompileReport,
}

/// The model [`compile`] learns from `demos` under `cfg` (the same training
/// set and parameter choice), without the stages after training: for a
/// teaching loop that examines the model, and distils only its last round.
pub fn learn(demos: &DemoSet, cfg: &CompileConfig, progress: &dyn Progress) -> Result<Model> {
    let data = training_data(demos)?;
    let (_, _, model) = train(&data, cfg, progress)?;
    Ok(model)
}

/// The labelled windows of `demos`, refused when they hold fewer than two
/// classes.
fn training_data(demos: &DemoSet) -> Result<Vec<(WindowKey, Label)>> {
    let set = TrainingSet::from_demos(demos);
    let data: Vec<(WindowKey, Label)> = set.samples.iter().map(|s| (s.key, s.label)).collect();
    let files: Vec<String> = demos.files.iter().map(|f| f.path.clone()).collect();
    crate::learn::check_classes(&data, &files)?;
    Ok(data)
}

/// Runs the pipeline on checked demonstrations.
/// Reports each stage's steps to `progress`.
pub fn compile(demos: &DemoSet, cfg: &CompileConfig, progress: &dyn Progress) -> Result<Compiled> {
    let mut stages = Vec::new();
    let mut clock = Instant::now();
    let mut lap = |name: &'static str, stages: &mut Vec<Stage>| {
        let now = Instant::now();
        stages.push(Stage {
            name,
            time: now - clock,
        });
        clock = now;
    };
    let data = training_data(demos)?;
    let (grid, chosen, model) = train(&data, cfg, progress)?;
    lap("train", &mut stages);

    // The gait the table must reproduce: the model's behind the guard (every
    // move the window cannot prove safe made STAY), as the guarded table
    // will run it, or unguarded the model's own.
    // Every stage below asks it about the same windows again (the
    // enumeration's episodes, the labels, the agreement and held-out
    // episodes), and a model's answer is a kernel sum over its support
    // vectors, so it is asked once per window.
    let guarded_model = crate::runtime::Guarded(&model);
    let unmemoized: &dyn Controller = if cfg.guarded {
        &guarded_model
    } else {
        &model
    };
    let memoized = Memoized::new(unmemoized);
    let gait: &dyn Controller = &memoized;
    let training: Vec<WindowKey> = data.iter().map(|&(k, _)| k).collect();
    let enumeration = enumerate::enumerate(&cfg.matrix, gait, &training, &cfg.enumerate, progress);
    lap("enumerate", &mut stages);

    let decisions = enumerate::label_all(&enumeration.windows, gait);
    let guard_stays = cfg.guarded.then(|| {
        decisions
            .iter()
            .filter(|&(&k, &l)| l == Label::Stay && model.decide(k) != Label::Stay)
            .count()
    });
    lap("label", &mut stages);

    let minimised = minimise::minimise(&decisions, &cfg.minimise);
    lap("minimise", &mut stages);

    let point = &grid.points[chosen];
    let provenance = Provenance {
        demos: demos
            .files
            .iter()
            .map(|f| (f.path.clone(), f.sha256.clone()))
            .collect(),
        model: model.kind().name().to_string(),
        params: params(point),
        select: cfg.select.name().to_string(),
        loocv: (point.loocv_errors, point.n),
        windows: enumeration.windows.len(),
        states: enumeration.states(),
        bound_hit: enumeration.bound_hit().len(),
        unguarded: !cfg.guarded,
    };
    let table = emit::table(&cfg.name, &minimised, &decisions, &provenance)?;
    let text = crate::rules::print(&table);
    lap("emit", &mut stages);

    let mut agreement = agree(&cfg.matrix, &table, gait, progress);
    if cfg.held_out {
        agreement.held_out = Some(held_out(&cfg.matrix, &table, gait, progress)?);
    }
    lap("evaluate", &mut stages);

    let verification = match &cfg.verify {
        Some(settings) => {
            let small = small_starts(&cfg.matrix, VERIFY_MAX_MODULES);
            if small.is_empty() {
                None
            } else {
                Some(crate::verify::verify(
                    &table.controller(),
                    &small,
                    settings,
                    progress,
                )?)
            }
        }
        None => None,
    };
    if cfg.verify.is_some() {
        lap("verify", &mut stages);
    }

    let report = CompileReport {
        samples: data.len(),
        model_summary: model.summary(),
        grid,
        chosen,
        select: cfg.select,
        enumeration,
        minimised,
        agreement,
        verification,
        stages,
        guard_stays,
    };
    Ok(Compiled {
        table,
        text,
        model,
        decisions,
        report,
    })
}

/// The parameters of a grid point as (name, value) text, in a fixed order.
fn params(p: &GridPoint) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if let Some(c) = p.c() {
        out.push(("c".to_string(), c.to_string()));
    }
    if let Some(l) = p.lambda() {
        out.push(("lambda".to_string(), l.to_string()));
    }
    out.push(("gamma".to_string(), p.gamma().to_string()));
    out
}

/// The grid search and the chosen model.
fn train(
    data: &[(WindowKey, Label)],
    cfg: &CompileConfig,
    progress: &dyn Progress,
) -> Result<(GridReport, usize, Model)> {
    let grid = learn::loocv_grid(data, &cfg.grid, progress)?;
    match cfg.select {
        Select::Loocv => {
            let chosen = grid.chosen;
            let model = learn::fit_model(data, &grid.points[chosen])?;
            Ok((grid, chosen, model))
        }
        Select::Gait => {
            let both = RunMatrix::builder(cfg.matrix.starts().clone())
                .sequential_and_random(GAIT_SELECT_SEEDS)
                .build()?;
            let small = small_starts(&cfg.matrix, GAIT_SELECT_VERIFY_MODULES);
            let verify_settings = cfg.verify.clone().unwrap_or_default();
            let bar = progress.stage("gait select", grid.points.len() as u64);
            let mut best: Option<(usize, usize, Model)> = None;
            for (i, point) in grid.points.iter().enumerate() {
                let model = learn::fit_model(data, point)?;
                // The episodes ask the same windows again and again: the
                // model is asked once per window, as in `compile`.
                let gait = Memoized::new(&model);
                let verdicts = if small.is_empty() {
                    None
                } else {
                    Some(crate::verify::verify(
                        &gait,
                        &small,
                        &verify_settings,
                        &Silent,
                    )?)
                };
                let success = gait_score(&sim::eval(&both, &gait, &Silent), verdicts.as_ref());
                bar.inc(1);
                // More successes first, then fewer LOOCV errors, then the
                // grid's own order.
                let better = match &best {
                    None => true,
                    Some((j, s, _)) => {
                        (success, std::cmp::Reverse(point.loocv_errors))
                            > (*s, std::cmp::Reverse(grid.points[*j].loocv_errors))
                    }
                };
                if better {
                    best = Some((i, success, model));
                }
            }
            drop(bar);
            let (chosen, _, model) = best.expect("a grid has a point");
            Ok((grid, chosen, model))
        }
    }
}

/// The starts of `matrix` with at most `modules` modules: those the
/// verifier searches under every turn order.
fn small_starts(matrix: &RunMatrix, modules: usize) -> Vec<sim::Start> {
    matrix
        .starts()
        .iter()
        .filter(|s| s.world.modules().len() <= modules)
        .cloned()
        .collect()
}

/// Seeds of the random scheduler `Select::Gait` scores a grid point on.
pub const GAIT_SELECT_SEEDS: u64 = 2;

/// The starts `Select::Gait` verifies under every turn order: those with at
/// most this many modules (2×2, 2×3, 3×2 among rectangles), whose searches
/// complete in milliseconds, so that every grid point can afford them.
pub const GAIT_SELECT_VERIFY_MODULES: usize = 6;

/// The verifier's points for one verdict: proved 2, unknown 1, failed 0.
pub fn verdict_points(v: crate::verify::Verdict) -> usize {
    match v {
        crate::verify::Verdict::Holds => 2,
        crate::verify::Verdict::Unknown => 1,
        crate::verify::Verdict::Fails => 0,
    }
}

/// The shares `Select::Gait` weighs alike, as one integer so that ties are
/// exact: sequential successes / sequential episodes + random successes /
/// random episodes (+ verdict points / their maximum), each term brought
/// to the common denominator.
pub fn gait_score(report: &EvalReport, verdicts: Option<&crate::verify::Report>) -> usize {
    let mut tally = [(0usize, 0usize); 2];
    for r in &report.results {
        let t = &mut tally[usize::from(r.scheduler == Scheduler::Random)];
        t.0 += usize::from(r.outcome.is_success());
        t.1 += 1;
    }
    let [(s, sn), (r, rn)] = tally;
    let (sn, rn) = (sn.max(1), rn.max(1));
    let (v, vn) = match verdicts {
        Some(rep) => (
            rep.starts
                .iter()
                .map(|st| verdict_points(st.safety) + verdict_points(st.progress))
                .sum(),
            (4 * rep.starts.len()).max(1),
        ),
        None => (0, 1),
    };
    s * rn * vn + r * sn * vn + v * sn * rn
}

/// Evaluates the table and the model on the matrix (the enumeration's own
/// episodes) and lists the episodes where they differ.
fn agree(
    matrix: &RunMatrix,
    table: &Table,
    model: &dyn Controller,
    progress: &dyn Progress,
) -> Agreement {
    let controller = table.controller();
    let t = sim::eval(matrix, &controller, progress);
    let m = sim::eval(matrix, model, progress);
    let differing = t
        .results
        .iter()
        .zip(&m.results)
        .filter(|(a, b)| (a.outcome, a.moves, a.rounds) != (b.outcome, b.moves, b.rounds))
        .map(|(a, _)| format!("{} {} seed {}", a.world, a.scheduler.name(), a.seed))
        .collect();
    Agreement {
        table: t,
        model: m,
        differing,
        held_out: None,
    }
}

/// The table against the model on held-out episodes ([`HeldOut`]).
fn held_out(
    matrix: &RunMatrix,
    table: &Table,
    model: &dyn Controller,
    progress: &dyn Progress,
) -> Result<HeldOut> {
    use crate::sim::Scheduler;
    use rayon::prelude::*;
    let starts: &[sim::Start] = matrix.starts();
    let (first, seeds) = if matrix.schedulers().contains(&Scheduler::Random) {
        (matrix.first_seed(), matrix.seeds())
    } else {
        (0, 0)
    };
    // The seeds after the matrix's own, as many again.
    let held_seeds = first + seeds..first + 2 * seeds;
    let mut jobs: Vec<(sim::Start, Scheduler, u64)> = Vec::new();
    for s in starts {
        for seed in held_seeds.clone() {
            jobs.push((s.clone(), Scheduler::Random, seed));
        }
    }
    let rects: Vec<(u32, u32)> = starts.iter().filter_map(|s| s.rect).collect();
    let mut larger = Vec::new();
    if let (Some(r_max), Some(c_max)) = (
        rects.iter().map(|r| r.0).max(),
        rects.iter().map(|r| r.1).max(),
    ) {
        let r_min = rects.iter().map(|r| r.0).min().unwrap_or(r_max);
        let c_min = rects.iter().map(|r| r.1).min().unwrap_or(c_max);
        for c in c_min..=c_max + 1 {
            larger.push((r_max + 1, c));
        }
        for r in r_min..=r_max {
            larger.push((r, c_max + 1));
        }
    }
    for &(r, c) in &larger {
        let s = sim::Start::rectangle(r, c);
        jobs.push((s.clone(), Scheduler::Sequential, 0));
        for seed in matrix.seed_range().take(seeds as usize) {
            jobs.push((s.clone(), Scheduler::Random, seed));
        }
    }
    let controller = table.controller();
    let bar = progress.stage("held out", jobs.len() as u64);
    let runs: Vec<(String, bool, bool, bool)> = jobs
        .par_iter()
        .map(|(start, scheduler, seed)| {
            let sim_cfg =
                start.sim_config(sim::SimConfig::builder().scheduler(*scheduler).seed(*seed))?;
            let a = sim::run_episode(&start.world, &controller, &sim_cfg);
            let b = sim::run_episode(&start.world, model, &sim_cfg);
            let same = (a.outcome, a.moves, a.rounds) == (b.outcome, b.moves, b.rounds);
            let name = format!("{} {} seed {}", start.name, scheduler.name(), seed);
            bar.inc(1);
            Ok((name, same, a.outcome.is_success(), b.outcome.is_success()))
        })
        .collect::<Result<_>>()?;
    let what = format!(
        "random seeds {}..{} on the start set{}",
        held_seeds.start,
        held_seeds.end,
        if larger.is_empty() {
            String::new()
        } else {
            format!(
                ", and {} larger rectangles (one more row or column) under both schedulers",
                larger.len()
            )
        }
    );
    Ok(HeldOut {
        what,
        episodes: runs.len(),
        table_success: runs.iter().filter(|r| r.2).count(),
        model_success: runs.iter().filter(|r| r.3).count(),
        differing: runs.into_iter().filter(|r| !r.1).map(|r| r.0).collect(),
    })
}
