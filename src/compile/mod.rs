//! The `lrc compile` pipeline: demonstrations → training set → model →
//! collected windows → minimised rule table → `.lr` text, with a report.
//!
//! Stages, in order, each timed for the report: **train** (parameters by
//! LOOCV over the grid, or `Select::Gait`: the grid model whose gait
//! succeeds on most of the start set, LOOCV breaking ties), **enumerate**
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
use crate::diag::Result;
use crate::emit::{self, Provenance};
use crate::enumerate::{self, EnumerateConfig, Enumeration};
use crate::learn::{self, GridPoint, GridReport, GridSettings, Model, ModelKind};
use crate::minimise::{self, MinimiseConfig, Minimised};
use crate::progress::{Progress, Silent};
use crate::rules::Table;
use crate::runtime::{Controller, Label, WindowKey};
use crate::sim::{self, EvalReport, RunMatrix, StartSet};

/// How the model's parameters are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Select {
    /// The grid point with the fewest leave-one-out errors.
    Loocv,
    /// The grid point whose gait succeeds on most start worlds (sequential
    /// scheduler); LOOCV errors break ties.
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

/// Everything `compile` needs besides the demonstrations.
#[derive(Clone, Debug)]
pub struct CompileConfig {
    /// The classifier and its grids (a given parameter is a grid of one).
    pub grid: GridSettings,
    /// Default: [`Select::Loocv`].
    pub select: Select,
    /// The episodes of enumeration and of the agreement check (and the
    /// start set of `Select::Gait`). Default: rectangles 2..8 × 2..8 on a
    /// floor, the sequential scheduler and the random one with seeds 0..8.
    pub matrix: RunMatrix,
    /// Default: [`EnumerateConfig::default`].
    pub enumerate: EnumerateConfig,
    /// Default: [`MinimiseConfig::default`].
    pub minimise: MinimiseConfig,
    /// The table's name in its header. Default `compiled`.
    pub name: String,
}

impl CompileConfig {
    /// The defaults for a model kind.
    pub fn new(kind: ModelKind) -> CompileConfig {
        CompileConfig {
            grid: GridSettings::builder(kind).build(),
            select: Select::Loocv,
            matrix: default_matrix(),
            enumerate: EnumerateConfig::default(),
            minimise: MinimiseConfig::default(),
            name: "compiled".to_string(),
        }
    }
}

/// The default episodes: rectangles 2..8 × 2..8, the sequential scheduler
/// and the random one with seeds 0..8.
pub fn default_matrix() -> RunMatrix {
    RunMatrix::builder(StartSet::default_rectangles())
        .sequential_and_random(8)
        .build()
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
    pub stages: Vec<Stage>,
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
    let set = TrainingSet::from_demos(demos);
    let data: Vec<(WindowKey, Label)> = set.samples.iter().map(|s| (s.key, s.label)).collect();
    let (grid, chosen, model) = train(&data, cfg, progress)?;
    lap("train", &mut stages);

    let training: Vec<WindowKey> = data.iter().map(|&(k, _)| k).collect();
    let enumeration =
        enumerate::enumerate(&cfg.matrix, &model, &training, &cfg.enumerate, progress);
    lap("enumerate", &mut stages);

    let decisions = enumerate::label_all(&enumeration.windows, &model);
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
    };
    let table = emit::table(&cfg.name, &minimised, &decisions, &provenance)?;
    let text = crate::rules::print(&table);
    lap("emit", &mut stages);

    let agreement = agree(&cfg.matrix, &table, &model, progress);
    lap("evaluate", &mut stages);

    let report = CompileReport {
        samples: data.len(),
        model_summary: model.summary(),
        grid,
        chosen,
        select: cfg.select,
        enumeration,
        minimised,
        agreement,
        stages,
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
            let sequential = RunMatrix::builder(cfg.matrix.starts().clone()).build()?;
            let bar = progress.stage("gait select", grid.points.len() as u64);
            let mut best: Option<(usize, usize, Model)> = None;
            for (i, point) in grid.points.iter().enumerate() {
                let model = learn::fit_model(data, point)?;
                let success = sim::eval(&sequential, &model, &Silent).success;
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
    }
}
