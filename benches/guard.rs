//! What the guard costs: decisions per second of a table with and without
//! it, on the windows its episodes read and on uniform random windows.
//!
//! - `guard/…/proves_connected`: the proof alone, on every window.
//! - `guard/…/interpreted guarded` and `…/interpreted unguarded`: the
//!   interpreter (`TableController`) with the runtime's guard, as every
//!   table runs by default, and its rules alone (`decide_unguarded`).
//!
//! The generated Rust wraps its rules in the same `lrc_runtime::guard`, so
//! the difference between the two interpreter rows is its cost there too
//! (the example controller's `decide` benchmark measures the generated
//! shapes, guard included).

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use lrc::runtime::{proves_connected, Controller, Label, WindowKey};
use lrc::sim::{run_episode_observed, Scheduler, SimConfig, Start};

/// The windows the table's episodes on 2..8 × 2..8 read (sequential and
/// random seed 0), in the order read, repeats kept.
fn episode_windows(table: &lrc::rules::TableController) -> Vec<WindowKey> {
    let mut out = Vec::new();
    for rows in 2..=8 {
        for cols in 2..=8 {
            let start = Start::rectangle(rows, cols);
            for scheduler in [Scheduler::Sequential, Scheduler::Random] {
                let cfg = SimConfig::builder().scheduler(scheduler).build().unwrap();
                run_episode_observed(&start.world, table, &cfg, |_, _, key, _| out.push(key));
            }
        }
    }
    out
}

/// Uniform random valid windows: every cell empty, module or obstacle.
fn uniform(n: usize) -> Vec<WindowKey> {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    (0..n)
        .map(|_| {
            WindowKey::from_fn(|_, _| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                match state % 3 {
                    0 => lrc::runtime::Cell::Empty,
                    1 => lrc::runtime::Cell::Module,
                    _ => lrc::runtime::Cell::Obstacle,
                }
            })
        })
        .collect()
}

fn guard(c: &mut Criterion) {
    for path in ["rules/demos.lr", "rules/eastward.lr"] {
        let source = lrc::io::read_source(std::path::Path::new(path)).unwrap();
        let table = lrc::rules::parse(&source).unwrap().controller();
        let name = path.trim_start_matches("rules/").trim_end_matches(".lr");
        for (input, windows) in [
            ("episodes", episode_windows(&table)),
            ("uniform", uniform(100_000)),
        ] {
            let mut group = c.benchmark_group(format!("guard/{name}/{input}"));
            group.throughput(Throughput::Elements(windows.len() as u64));
            group.bench_function("proves_connected", |b| {
                b.iter(|| {
                    windows
                        .iter()
                        .filter(|&&k| proves_connected(black_box(k)))
                        .count()
                })
            });
            group.bench_function("interpreted guarded", |b| {
                b.iter(|| {
                    windows
                        .iter()
                        .filter(|&&k| table.decide(black_box(k)) != Label::Stay)
                        .count()
                })
            });
            group.bench_function("interpreted unguarded", |b| {
                b.iter(|| {
                    windows
                        .iter()
                        .filter(|&&k| table.decide_unguarded(black_box(k)) != Label::Stay)
                        .count()
                })
            });
            group.finish();
        }
    }
}

criterion_group!(benches, guard);
criterion_main!(benches);
