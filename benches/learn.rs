//! Learning benchmarks on the demo set: one fit of each model, and the full
//! default LOOCV grid (10 × 10) of each. The scikit-learn side is
//! `scripts/sklearn_bench.py`; the README puts both side by side.
//!
//! `cargo bench --bench learn` (the SVM grid takes minutes per sample; run
//! `cargo bench --bench learn -- fit` for the quick part).

use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use lrc::learn::{fit_rls, fit_svm, loocv_grid, GridSettings, ModelKind, RlsParams, SvmParams};
use lrc::runtime::{Label, WindowKey};

fn demo_data() -> Vec<(WindowKey, Label)> {
    let set = lrc::demo::load(&[PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/demos"))])
        .expect("the demos load");
    lrc::dataset::TrainingSet::from_demos(&set)
        .samples
        .iter()
        .map(|s| (s.key, s.label))
        .collect()
}

fn fits(c: &mut Criterion) {
    let data = demo_data();
    let svm = SvmParams::builder().c(1000.0).gamma(0.05).build().unwrap();
    let rls = RlsParams::builder()
        .lambda(1e-3)
        .gamma(0.05)
        .build()
        .unwrap();
    c.bench_function("fit svm C=1000 gamma=0.05", |b| {
        b.iter(|| fit_svm(&data, &svm).unwrap())
    });
    c.bench_function("fit rls lambda=1e-3 gamma=0.05", |b| {
        b.iter(|| fit_rls(&data, &rls).unwrap())
    });
}

fn grids(c: &mut Criterion) {
    let data = demo_data();
    let mut g = c.benchmark_group("loocv grid 10x10");
    g.sample_size(10);
    let rls = GridSettings::builder(ModelKind::Rls).build();
    g.bench_function("rls", |b| {
        b.iter(|| loocv_grid(&data, &rls, &lrc::progress::Silent).unwrap())
    });
    let svm = GridSettings::builder(ModelKind::Svm).build();
    g.bench_function("svm", |b| {
        b.iter(|| loocv_grid(&data, &svm, &lrc::progress::Silent).unwrap())
    });
    g.finish();
}

criterion_group!(benches, fits, grids);
criterion_main!(benches);
