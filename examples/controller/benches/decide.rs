//! Decisions per second on the windows the episodes of 2..8 × 2..8 meet
//! (both schedulers, every decision in the order the episodes make it),
//! and on 100,000 uniform random valid keys: the generated code (the chain,
//! the decision tree, and the tree at most three cells deep), the C of
//! `lrc emit --c` (compiled by the cc crate in `examples/c-controller`'s
//! build script, called through FFI), lrc's interpreter (`TableController` over the parsed `.lr` file) and,
//! for the compiled table, the SVM it was compiled from (C and gamma from
//! the table's provenance, fitted on `demos/`). Run with
//! `cargo bench -p lrc-example-controller`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use lrc::runtime::{Cell, Controller, Label, WindowKey};
use lrc_example_controller::{demos, eastward};

#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod eastward_tree {
    include!(concat!(env!("OUT_DIR"), "/eastward_tree.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod demos_tree {
    include!(concat!(env!("OUT_DIR"), "/demos_tree.rs"));
}

#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod eastward_tree3 {
    include!(concat!(env!("OUT_DIR"), "/eastward_tree3.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod demos_tree3 {
    include!(concat!(env!("OUT_DIR"), "/demos_tree3.rs"));
}

/// A linked table in both shapes, with the `.lr` file it was made from.
struct Subject {
    name: &'static str,
    path: &'static str,
    tree: fn(WindowKey) -> Label,
    chain: fn(WindowKey) -> Label,
    /// The tree at most three cells deep, then chains.
    tree3: fn(WindowKey) -> Label,
    /// The generated C's `lrc_decide`.
    c: fn(WindowKey) -> Label,
}

/// `n` valid keys, every cell uniform over empty, module and obstacle
/// (the centre a module), from a fixed seed (splitmix64).
fn uniform_keys(n: usize) -> Vec<WindowKey> {
    let mut state = 0x5eed_u64;
    let mut next = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let cells = [Cell::Empty, Cell::Module, Cell::Obstacle];
    (0..n)
        .map(|_| WindowKey::from_fn(|_, _| cells[(next() % 3) as usize]))
        .collect()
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
    let subjects = [
        Subject {
            name: "eastward",
            path: "rules/eastward.lr",
            tree: eastward_tree::decide,
            chain: eastward::decide,
            tree3: eastward_tree3::decide,
            c: lrc_example_c_controller::eastward,
        },
        Subject {
            name: "demos",
            path: "rules/demos.lr",
            tree: demos_tree::decide,
            chain: demos::decide,
            tree3: demos_tree3::decide,
            c: lrc_example_c_controller::demos,
        },
    ];
    for Subject {
        name,
        path,
        tree,
        chain,
        tree3,
        c: c_decide,
    } in subjects
    {
        let (table, interpreted) = common::interpreted(path);
        let svm = (table.header().meta("model") == Some("svm")).then(|| svm_of(&table));
        let inputs = [
            ("episodes", common::episode_stream(&interpreted)),
            ("uniform", uniform_keys(100_000)),
        ];
        for (input, windows) in inputs {
            // Like with like: the C decides every window as the chain.
            for &k in &windows {
                assert_eq!(c_decide(k), chain(k), "{name}: C and Rust differ on\n{k}");
            }
            let mut group = c.benchmark_group(format!("decide/{name}/{input}"));
            group.throughput(Throughput::Elements(windows.len() as u64));
            group.bench_function("generated tree", |b| b.iter(|| run(tree, &windows)));
            group.bench_function("generated chain", |b| b.iter(|| run(chain, &windows)));
            group.bench_function("generated tree depth 3", |b| {
                b.iter(|| run(tree3, &windows))
            });
            group.bench_function("generated C", |b| b.iter(|| run(c_decide, &windows)));
            group.bench_function("interpreted", |b| {
                b.iter(|| run(|k| interpreted.decide(k), &windows))
            });
            if let Some(svm) = &svm {
                group.sample_size(10);
                group.bench_function("svm", |b| b.iter(|| run(|k| svm.decide(k), &windows)));
            }
            group.finish();
        }
    }
}

criterion_group!(benches, decisions);
criterion_main!(benches);
