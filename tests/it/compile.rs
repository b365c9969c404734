//! `lrc compile` end to end on the committed demonstrations: the tables
//! (SVM and RLS) are pinned by snapshots, the table decides every collected
//! window as the model, and its episodes on the start set are the model's,
//! move for move.
//!
//! The parameters are fixed (`--c`/`--gamma`/`--lambda`) and the start set
//! is the rectangles 2..4 × 2..5 so the suite stays fast; the full default
//! run is the README's main command, and one test pins its output on a
//! frozen copy of the demonstrations byte for byte; another requires the
//! committed `rules/demos.lr` to be today's output for `demos/`.

use std::path::PathBuf;

use lrc::compile::{compile, CompileConfig, Compiled};
use lrc::enumerate::EnumerateConfig;
use lrc::learn::{Grid, GridSettings, ModelKind, Spacing};
use lrc::runtime::Controller;
use lrc::sim::{run_episode, RunMatrix, Scheduler, SimConfig, StartSet};

fn demos() -> lrc::demo::DemoSet {
    // The flat-floor demonstrations (`demos/` also holds the obstacle one,
    // compiled with the courses in the README's "Locomotion over
    // obstacles").
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let flat = [
        "demos/east-4x4.demo",
        "demos/east-narrow.demo",
        "demos/east-small.demo",
    ];
    relative(
        lrc::demo::load(&flat.map(|f| root.join(f))).expect("the committed demonstrations check"),
    )
}

/// The demonstrations of a folder of the repository, their paths as
/// `lrc compile demos/` shows them.
fn demos_in(folder: &str) -> lrc::demo::DemoSet {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(folder);
    relative(lrc::demo::load(&[dir]).expect("the committed demonstrations check"))
}

/// Paths relative to the repository, as `lrc compile demos/` shows them.
fn relative(mut set: lrc::demo::DemoSet) -> lrc::demo::DemoSet {
    for f in &mut set.files {
        if let Some(name) = f.path.rsplit('/').next() {
            f.path = format!("demos/{name}");
        }
    }
    set
}

/// The rectangles `rects` under the sequential scheduler and the random one
/// with seeds `0..seeds`.
fn matrix(rects: &str, seeds: u64) -> RunMatrix {
    RunMatrix::builder(StartSet::rectangles(rects.parse().unwrap()).unwrap())
        .sequential_and_random(seeds)
        .build()
        .unwrap()
}

fn config(kind: ModelKind) -> CompileConfig {
    let grid = match kind {
        ModelKind::Svm => GridSettings::builder(kind)
            .c(Grid::single(1000.0, Spacing::Geometric).unwrap())
            .gamma(Grid::single(0.01, Spacing::Linear).unwrap()),
        ModelKind::Rls => GridSettings::builder(kind)
            .lambda(Grid::single(1e-3, Spacing::Geometric).unwrap())
            .gamma(Grid::single(0.05, Spacing::Linear).unwrap()),
    };
    CompileConfig::builder(kind)
        .grid(grid.build())
        .matrix(matrix("2..4x2..5", 2))
        .enumerate(
            EnumerateConfig::builder()
                .state_bound(300)
                .orders_max_modules(9)
                .build(),
        )
        .name(format!("{}-test", kind.name()))
        .build()
        .unwrap()
}

/// The checks every compiled table must pass.
fn check(c: &Compiled, cfg: &CompileConfig) {
    let table = c.table.controller();
    // The labels are a model's own decisions, not an artefact of the
    // pipeline's memoised, parallel labelling: a model fitted afresh at the
    // chosen parameters decides every collected window so.
    let data: Vec<_> = lrc::dataset::TrainingSet::from_demos(&demos())
        .samples
        .iter()
        .map(|s| (s.key, s.label))
        .collect();
    let refit = lrc::learn::fit_model(&data, c.report.chosen()).unwrap();
    // Every collected window: the table decides as that model.
    for (&k, &l) in &c.decisions {
        let refit_label = if cfg.guarded() {
            lrc::runtime::guard(k, refit.decide(k))
        } else {
            refit.decide(k)
        };
        assert_eq!(refit_label, l, "the refit model, window\n{k}");
        assert_eq!(table.decide(k), l, "window\n{k}");
    }
    assert_eq!(c.decisions.len(), c.report.enumeration.windows.len());
    // Every episode of the start set, as the enumeration ran it: the same
    // trace, move for move (other seeds are held out, and may differ).
    assert!(c.report.agreement.differing.is_empty());
    let runs: Vec<(Scheduler, u64)> = std::iter::once((Scheduler::Sequential, 0))
        .chain(
            cfg.matrix()
                .seed_range()
                .map(|seed| (Scheduler::Random, seed)),
        )
        .collect();
    for s in cfg.matrix().starts().iter() {
        for &(scheduler, seed) in &runs {
            let sim = SimConfig::builder()
                .scheduler(scheduler)
                .seed(seed)
                .record_trace(true)
                .build()
                .unwrap();
            let by_table = run_episode(&s.world, &table, &sim);
            let guarded_model = lrc::runtime::Guarded(&c.model);
            let model: &dyn lrc::runtime::Controller = if cfg.guarded() {
                &guarded_model
            } else {
                &c.model
            };
            let by_model = run_episode(&s.world, model, &sim);
            assert_eq!(by_table, by_model, "{} {scheduler} {seed}", s.name);
        }
    }
    // The text is a table: it parses back to itself.
    let source = lrc::Source::new("compiled.lr", c.text.clone());
    assert_eq!(lrc::rules::parse(&source).unwrap(), c.table);
}

/// `lrc compile demos/ -o rules.lr` with every default, on the
/// demonstrations as they stood when the minimiser and the pipeline were
/// made faster (`tests/fixtures/compile/baseline/`), gives byte for byte the
/// table the slower code wrote (`tests/fixtures/compile/baseline-rules.lr`).
/// The parameters are the ones the default grid chooses there (C = 1000,
/// γ = 0.01), fixed so that the test does not run the grid. A change meant
/// to alter the output (labelling, the model, the minimiser's choices)
/// writes the new table to that file and says why in its commit.
#[test]
fn the_default_run_is_byte_identical_to_the_baseline() {
    // Unguarded, as the baseline was written before the guard: the same
    // minimiser on the same labels, and the table the verifier's tests use
    // as one whose episodes disconnect.
    let cfg = CompileConfig::builder(ModelKind::Svm)
        .grid(config(ModelKind::Svm).grid().clone())
        .guarded(false)
        .build()
        .unwrap();
    let c = compile(
        &demos_in("tests/fixtures/compile/baseline"),
        &cfg,
        &lrc::progress::Silent,
    )
    .unwrap();
    let expected = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/compile/baseline-rules.lr"),
    )
    .unwrap();
    assert!(c.text == expected, "the table differs from the baseline");
}

#[test]
fn svm_table() {
    let cfg = config(ModelKind::Svm);
    let c = compile(&demos(), &cfg, &lrc::progress::Silent).unwrap();
    check(&c, &cfg);
    insta::assert_snapshot!(c.text);
}

#[test]
fn rls_table() {
    let cfg = config(ModelKind::Rls);
    let c = compile(&demos(), &cfg, &lrc::progress::Silent).unwrap();
    check(&c, &cfg);
    assert_eq!(
        compile(&demos(), &cfg, &lrc::progress::Silent)
            .unwrap()
            .text,
        c.text,
        "byte-identical"
    );
    insta::assert_snapshot!(c.text);
}

/// A `--select gait` compile over `gammas` values of γ (C = 1000) on the
/// rectangles `rects` (one random seed, no all-orders search), the matrix
/// the selection scores on and the training samples.
fn gait_selection(
    gammas: usize,
    rects: &str,
) -> (
    CompileConfig,
    Compiled,
    RunMatrix,
    Vec<(lrc::runtime::WindowKey, lrc::runtime::Label)>,
) {
    let cfg = config(ModelKind::Svm)
        .to_builder()
        .grid(
            GridSettings::builder(ModelKind::Svm)
                .c(Grid::single(1000.0, Spacing::Geometric).unwrap())
                .gamma(Grid::new(0.01, 0.2, gammas, Spacing::Linear).unwrap())
                .build(),
        )
        .select(lrc::compile::Select::Gait)
        .matrix(matrix(rects, 1))
        .enumerate(EnumerateConfig::builder().orders_max_modules(0).build())
        .build()
        .unwrap();
    let c = compile(&demos(), &cfg, &lrc::progress::Silent).unwrap();
    let both = RunMatrix::builder(cfg.matrix().starts().clone())
        .sequential_and_random(lrc::compile::GAIT_SELECT_SEEDS)
        .build()
        .unwrap();
    let data = lrc::dataset::TrainingSet::from_demos(&demos())
        .samples
        .iter()
        .map(|s| (s.key, s.label))
        .collect();
    (cfg, c, both, data)
}

#[test]
fn gait_selection_takes_the_grid_model_that_succeeds_most() {
    let (cfg, c, both, data) = gait_selection(2, "3..4x3..4");
    // Both schedulers weigh alike: the sequential share plus the random one.
    let successes: Vec<usize> = c
        .report
        .grid
        .points
        .iter()
        .map(|p| {
            let m = lrc::learn::fit_model(&data, p).unwrap();
            let r = lrc::sim::eval(&both, &m, &lrc::progress::Silent);
            let (mut seq, mut rnd) = ((0, 0), (0, 0));
            for e in &r.results {
                let t = if e.scheduler == lrc::sim::Scheduler::Random {
                    &mut rnd
                } else {
                    &mut seq
                };
                t.0 += usize::from(e.outcome.is_success());
                t.1 += 1;
            }
            seq.0 * rnd.1 + rnd.0 * seq.1
        })
        .collect();
    assert_eq!(successes.len(), 2);
    let best = *successes.iter().max().unwrap();
    assert_eq!(successes[c.report.chosen], best, "{successes:?}");
    assert!(c.text.contains("meta model.select \"gait\""));
    check(&c, &cfg);
}

#[test]
fn gait_selection_weighs_the_verifiers_verdicts_on_small_starts() {
    // 2x2 and 2x3 have at most 6 modules: every grid point is verified on
    // them, and the score adds the verdicts' share to the two schedulers'.
    let (cfg, c, both, data) = gait_selection(3, "2x2..4");
    let small: Vec<_> = cfg
        .matrix()
        .starts()
        .iter()
        .filter(|s| s.world.modules().len() <= 6)
        .cloned()
        .collect();
    assert_eq!(small.len(), 2, "2x2 and 2x3");
    let mut scored = Vec::new();
    for p in &c.report.grid.points {
        let m = lrc::learn::fit_model(&data, p).unwrap();
        let r = lrc::sim::eval(&both, &m, &lrc::progress::Silent);
        let v =
            lrc::verify::verify(&m, &small, &Default::default(), &lrc::progress::Silent).unwrap();
        let points: usize = v
            .starts
            .iter()
            .map(|s| {
                lrc::compile::verdict_points(s.safety) + lrc::compile::verdict_points(s.progress)
            })
            .sum();
        let with = lrc::compile::gait_score(&r, Some(&v));
        // The verdicts add their share: the score without them, scaled to
        // the common denominator, plus the points times the episodes.
        let episodes = |sched| r.results.iter().filter(|e| e.scheduler == sched).count();
        let (sn, rn) = (
            episodes(lrc::sim::Scheduler::Sequential),
            episodes(lrc::sim::Scheduler::Random),
        );
        assert_eq!(
            with,
            lrc::compile::gait_score(&r, None) * 8 + points * sn * rn
        );
        scored.push((with, std::cmp::Reverse(p.loocv_errors)));
    }
    let best = scored.iter().max().unwrap();
    assert_eq!(&scored[c.report.chosen], best, "{scored:?}");
}

/// `rules/demos.lr`, the table the example controller links, is what
/// `lrc compile demos/ -o rules/demos.lr` writes from today's `demos/`,
/// with the grid fixed at the point the file records (so the test does not
/// run the grid search; that the search picks this point is left to the
/// command). When `demos/` changes, make the file again with
/// `cargo run --release -- compile demos/ -o rules/demos.lr`.
#[test]
fn rules_demos_lr_is_compiled_from_demos() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let committed = std::fs::read_to_string(root.join("rules/demos.lr")).unwrap();
    let table = lrc::rules::parse(&lrc::Source::new("rules/demos.lr", committed.clone())).unwrap();
    let param = |k: &str| -> f64 { table.header().meta(k).unwrap().parse().unwrap() };
    let grid = GridSettings::builder(ModelKind::Svm)
        .c(Grid::single(param("model.c"), Spacing::Geometric).unwrap())
        .gamma(Grid::single(param("model.gamma"), Spacing::Linear).unwrap());
    let cfg = CompileConfig::builder(ModelKind::Svm)
        .grid(grid.build())
        .build()
        .unwrap();
    let mut set =
        lrc::demo::load(&[root.join("demos")]).expect("the committed demonstrations check");
    let prefix = format!("{}/", root.display());
    for f in &mut set.files {
        f.path = f.path.strip_prefix(&prefix).unwrap_or(&f.path).to_string();
    }
    let c = compile(&set, &cfg, &lrc::progress::Silent).unwrap();
    assert!(
        c.text == committed,
        "rules/demos.lr is stale: run `cargo run --release -- compile demos/ -o rules/demos.lr`"
    );
}
