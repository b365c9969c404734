//! Learning benchmarks. On the demo set (166 samples): one fit of each
//! model and the full default LOOCV grid (10 × 10) of each. On generated
//! sets (the first N distinct windows `rules/eastward.lr` reads in its
//! episodes, labelled by it; `lrc samples --episodes rules/eastward.lr
//! --count N` writes the same set): one SVM fit at C = 1000, γ = 0.05 for
//! N = 1,000, 4,000 and 16,000, and the 10 × 10 SVM grid on 4,000 samples
//! with 5-fold cross-validation. The scikit-learn side is
//! `scripts/sklearn_bench.py`; the README puts both side by side.
//!
//! `cargo bench --bench learn -- fit` for the quick part; the grids take
//! ten runs each.

use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use lrc::learn::{
    fit_rls, fit_svm, loocv_grid, GridSettings, ModelKind, RlsParams, SvmParams, Validation,
};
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

fn episode_data(n: usize) -> Vec<(WindowKey, Label)> {
    let table = lrc::controllers::load(concat!(env!("CARGO_MANIFEST_DIR"), "/rules/eastward.lr"))
        .expect("the rule table loads");
    let data = lrc::dataset::episode_samples(&table, n, 1000).expect("episodes run");
    assert_eq!(data.len(), n);
    data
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
    let mut g = c.benchmark_group("fit svm episodes C=1000 gamma=0.05");
    g.sample_size(10);
    for n in [1000, 4000, 16000] {
        let data = episode_data(n);
        g.bench_function(format!("{n}"), |b| b.iter(|| fit_svm(&data, &svm).unwrap()));
    }
    g.finish();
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
    let data = episode_data(4000);
    let mut g = c.benchmark_group("5-fold grid 10x10 episodes");
    g.sample_size(10);
    let svm = GridSettings::builder(ModelKind::Svm)
        .validation(Validation::KFold(5))
        .build();
    g.bench_function("svm 4000", |b| {
        b.iter(|| loocv_grid(&data, &svm, &lrc::progress::Silent).unwrap())
    });
    g.finish();
}

criterion_group!(benches, fits, grids);
criterion_main!(benches);
