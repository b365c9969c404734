//! `lrc compile`, stage by stage: the whole pipeline on the committed
//! demonstrations (fixed SVM parameters, the default start set; the stage
//! times of one run are printed first), then each stage of the default
//! `lrc compile demos/` alone on the inputs the stage before it gave
//! (train: the default LOOCV grid and the fit; enumerate; label; minimise;
//! evaluate: the table and the model on the start set, without the
//! held-out episodes `compile` adds; the model behind one memo, as
//! `compile` shares it), then the
//! all-orders search and the minimiser on fixed inputs.
//!
//! ```sh
//! cargo bench --bench compile
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use lrc::compile::{compile, default_matrix, CompileConfig};
use lrc::enumerate::{enumerate, enumerate_orders, label_all, EnumerateConfig};
use lrc::lattice::{check_local, Cell, Label, WindowKey};
use lrc::learn::{fit_model, loocv_grid, Grid, GridSettings, ModelKind, Spacing};
use lrc::memo::Memoized;
use lrc::minimise::{cover_problem, minimise, problems_from_json, MinimiseConfig, Problem};
use lrc::progress::Silent;
use lrc::runtime::FnController;
use lrc::sim::{eval, StartSet};

fn eastward(key: WindowKey) -> Label {
    let cell = |dx, dy| key.at(dx, dy).unwrap_or(Cell::Empty);
    for dir in [Label::NE, Label::E, Label::SE] {
        if cell(0, 1) == Cell::Empty && check_local(cell, dir).is_ok() {
            return dir;
        }
    }
    Label::Stay
}

fn fixture(name: &str) -> Vec<Problem> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/minimise")
        .join(name);
    problems_from_json(&std::fs::read_to_string(path).unwrap()).expect("a problems file")
}

fn end_to_end(c: &mut Criterion) {
    // The flat demonstrations, whose default compile the README times
    // (`demos/` also holds the obstacle one, 648 more samples).
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let flat = ["demos/east-4x4.demo", "demos/east-small.demo"];
    let demos = lrc::demo::load(&flat.map(|f| root.join(f))).unwrap();
    let cfg = CompileConfig::builder(ModelKind::Svm)
        .grid(
            GridSettings::builder(ModelKind::Svm)
                .c(Grid::single(1000.0, Spacing::Geometric).unwrap())
                .gamma(Grid::single(0.01, Spacing::Linear).unwrap())
                .build(),
        )
        .build()
        .unwrap();
    let once = compile(&demos, &cfg, &lrc::progress::Silent).unwrap();
    for s in &once.report.stages {
        eprintln!("stage {:>10}: {:.3}s", s.name, s.time.as_secs_f64());
    }
    c.bench_function(
        "compile/end to end (svm C=1000 gamma=0.01, 2..8x2..8)",
        |b| {
            b.iter(|| {
                compile(&demos, &cfg, &lrc::progress::Silent)
                    .unwrap()
                    .text
                    .len()
            })
        },
    );
}

/// Each stage of the default `lrc compile demos/` on the output of the one
/// before (as `compile` chains them).
fn demos_stages(c: &mut Criterion) {
    let demos = lrc::demo::load(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("demos")]).unwrap();
    let set = lrc::dataset::TrainingSet::from_demos(&demos);
    let data: Vec<(WindowKey, Label)> = set.samples.iter().map(|s| (s.key, s.label)).collect();
    let settings = GridSettings::builder(ModelKind::Svm).build();
    c.bench_function("demos/train (default LOOCV grid and fit)", |b| {
        b.iter(|| {
            let grid = loocv_grid(&data, &settings, &lrc::progress::Silent).unwrap();
            fit_model(&data, &grid.points[grid.chosen]).unwrap()
        })
    });
    let grid = loocv_grid(&data, &settings, &lrc::progress::Silent).unwrap();
    let model = fit_model(&data, &grid.points[grid.chosen]).unwrap();
    let matrix = default_matrix();
    let training: Vec<WindowKey> = data.iter().map(|&(k, _)| k).collect();
    let cfg = EnumerateConfig::default();
    // As `compile` runs them: the model behind one memo, which the
    // enumeration fills (fresh each iteration here) and the later stages
    // read.
    c.bench_function("demos/enumerate (2..8x2..8, 8 seeds)", |b| {
        b.iter(|| {
            let memo = Memoized::new(&model);
            enumerate(&matrix, &memo, &training, &cfg, &lrc::progress::Silent)
                .windows
                .len()
        })
    });
    let memo = Memoized::new(&model);
    let enumeration = enumerate(&matrix, &memo, &training, &cfg, &lrc::progress::Silent);
    c.bench_function("demos/label", |b| {
        b.iter(|| label_all(&enumeration.windows, &memo).len())
    });
    let decisions = label_all(&enumeration.windows, &memo);
    c.bench_function("demos/minimise", |b| {
        b.iter(|| minimise(&decisions, &MinimiseConfig::default()).rules.len())
    });
    let minimised = minimise(&decisions, &MinimiseConfig::default());
    // The table's rules as the runtime runs them (what `Table::controller`
    // gives).
    let table = lrc::runtime::RuleSet::new(&minimised.rules);
    c.bench_function("demos/evaluate (table and model)", |b| {
        b.iter(|| {
            (
                eval(&matrix, &table, &Silent).success,
                eval(&matrix, &memo, &Silent).success,
            )
        })
    });
}

fn stages(c: &mut Criterion) {
    let controller = FnController(eastward);
    let starts = StartSet::default_rectangles();
    let cfg = EnumerateConfig::default();
    c.bench_function("enumerate/all-orders 2..8x2..8 (toy eastward)", |b| {
        b.iter(|| enumerate_orders(&starts, &controller, &[], &cfg))
    });
    let e = enumerate_orders(&starts, &controller, &[], &cfg);
    let decisions: BTreeMap<WindowKey, Label> =
        e.windows.iter().map(|&k| (k, eastward(k))).collect();
    c.bench_function("minimise/toy eastward windows", |b| {
        b.iter(|| minimise(&decisions, &MinimiseConfig::default()))
    });
    for name in ["toy_problems.json", "scrambled_problems.json"] {
        let problems = fixture(name);
        c.bench_function(&format!("minimise/fixture {name}"), |b| {
            b.iter(|| {
                problems
                    .iter()
                    .map(|p| cover_problem(p, &MinimiseConfig::default()).cubes.len())
                    .sum::<usize>()
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = end_to_end, demos_stages, stages
}
criterion_main!(benches);
