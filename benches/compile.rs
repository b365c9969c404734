//! `lrc compile`, stage by stage: the whole pipeline on the committed
//! demonstrations (fixed SVM parameters, the default start set; the stage
//! times of one run are printed first), then the all-orders search and the
//! minimiser alone on fixed inputs.
//!
//! ```sh
//! cargo bench --bench compile
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use lrc::compile::{compile, CompileConfig};
use lrc::enumerate::{enumerate_orders, EnumerateConfig};
use lrc::lattice::{check_local, Cell, Label, WindowKey};
use lrc::learn::{Grid, GridSettings, ModelKind, Spacing};
use lrc::minimise::{cover_problem, minimise, problems_from_json, MinimiseConfig, Problem};
use lrc::runtime::FnController;
use lrc::sim::StartSet;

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
    let demos = lrc::demo::load(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("demos")]).unwrap();
    let mut cfg = CompileConfig::new(ModelKind::Svm);
    cfg.grid = GridSettings::builder(ModelKind::Svm)
        .c(Grid::single(1000.0, Spacing::Geometric).unwrap())
        .gamma(Grid::single(0.01, Spacing::Linear).unwrap())
        .build();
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
    targets = end_to_end, stages
}
criterion_main!(benches);
