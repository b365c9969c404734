//! Decisions per second on the windows the episodes of 2..8 × 2..8 meet
//! (both schedulers): the generated code (decision tree and chain shapes),
//! lrc's interpreter (`TableController` over the parsed `.lr` file) and,
//! for the compiled table, the SVM it was compiled from (C and gamma from
//! the table's provenance, fitted on `demos/`). Run with
//! `cargo bench -p lrc-example-controller`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use lrc::runtime::{Controller, Label, WindowKey};
use lrc_example_controller::{demos, eastward};

mod eastward_chain {
    include!(concat!(env!("OUT_DIR"), "/eastward_chain.rs"));
}
mod demos_chain {
    include!(concat!(env!("OUT_DIR"), "/demos_chain.rs"));
}

/// Decides every window once; the sum keeps the work from being dropped.
fn run(decide: impl Fn(WindowKey) -> Label, windows: &[WindowKey]) -> u64 {
    windows
        .iter()
        .map(|&k| u64::from(decide(black_box(k)).index()))
        .sum()
}

fn svm_of(table: &lrc::rules::Table) -> lrc::learn::SvmModel {
    let param = |k: &str| -> f64 {
        table
            .header()
            .meta(k)
            .and_then(|v| v.parse().ok())
            .expect("the compiled table records its SVM parameters")
    };
    let demos = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../demos"));
    let set = lrc::demo::load(&[demos]).expect("the demos load");
    let data: Vec<(WindowKey, Label)> = lrc::dataset::TrainingSet::from_demos(&set)
        .samples
        .iter()
        .map(|s| (s.key, s.label))
        .collect();
    let params = lrc::learn::SvmParams::builder()
        .c(param("model.c"))
        .gamma(param("model.gamma"))
        .build()
        .expect("valid parameters");
    lrc::learn::fit_svm(&data, &params).expect("the SVM fits")
}

fn decisions(c: &mut Criterion) {
    let tables: [(&str, &str, fn(WindowKey) -> Label, fn(WindowKey) -> Label); 2] = [
        (
            "eastward",
            "rules/eastward.lr",
            eastward::decide,
            eastward_chain::decide,
        ),
        (
            "demos",
            "rules/demos.lr",
            demos::decide,
            demos_chain::decide,
        ),
    ];
    for (name, path, tree, chain) in tables {
        let (table, interpreted) = common::interpreted(path);
        let windows = common::episode_windows(&interpreted);
        let mut group = c.benchmark_group(format!("decide/{name}"));
        group.throughput(Throughput::Elements(windows.len() as u64));
        group.bench_function("generated tree", |b| b.iter(|| run(tree, &windows)));
        group.bench_function("generated chain", |b| b.iter(|| run(chain, &windows)));
        group.bench_function("interpreted", |b| {
            b.iter(|| run(|k| interpreted.decide(k), &windows))
        });
        if table.header().meta("model") == Some("svm") {
            let svm = svm_of(&table);
            group.sample_size(10);
            group.bench_function("svm", |b| b.iter(|| run(|k| svm.decide(k), &windows)));
        }
        group.finish();
    }
}

criterion_group!(benches, decisions);
criterion_main!(benches);
