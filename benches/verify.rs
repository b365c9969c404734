//! Verifier speed: configurations per second.
//!
//! - `explore/START`: the breadth-first search alone (encoding, windows,
//!   memoised decisions, connectivity, the hash set) of `rules/eastward.lr`
//!   from a rectangle, with a fresh memo each time (so the controller's
//!   decisions are part of the cost); throughput is configurations stored.
//! - `verify/START`: the whole verification of one start: the search, the
//!   strongly connected components, the counterexamples.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use lrc::lattice::World;
use lrc::sim::Start;
use lrc::verify::{explore, verify, Decisions, VerifySettings};

fn eastward() -> lrc::rules::TableController {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("rules/eastward.lr");
    let source = lrc::io::read_source(&path).expect("rules/eastward.lr reads");
    lrc::rules::parse(&source).expect("parses").controller()
}

const STARTS: [(u32, u32); 3] = [(3, 3), (2, 6), (3, 4)];

fn search(c: &mut Criterion) {
    let table = eastward();
    let mut group = c.benchmark_group("explore");
    group.sample_size(10);
    for (rows, cols) in STARTS {
        let world = World::rectangle(rows, cols);
        let states = explore(&world, &Decisions::new(&table), 5, usize::MAX, |_| {})
            .unwrap()
            .states
            .len();
        group.throughput(Throughput::Elements(states as u64));
        group.bench_with_input(
            BenchmarkId::from_parameter(format!("{rows}x{cols}")),
            &world,
            |b, w| {
                b.iter(|| {
                    let d = Decisions::new(&table);
                    explore(black_box(w), &d, 5, usize::MAX, |_| {})
                        .unwrap()
                        .states
                        .len()
                })
            },
        );
    }
    group.finish();
}

fn whole(c: &mut Criterion) {
    let table = eastward();
    let settings = VerifySettings::default();
    let mut group = c.benchmark_group("verify");
    group.sample_size(10);
    for (rows, cols) in STARTS {
        let starts = [Start::rectangle(rows, cols)];
        let states = verify(&table, &starts, &settings, &lrc::progress::Silent)
            .unwrap()
            .states();
        group.throughput(Throughput::Elements(states as u64));
        group.bench_with_input(
            BenchmarkId::from_parameter(format!("{rows}x{cols}")),
            &starts,
            |b, s| {
                b.iter(|| {
                    verify(&table, black_box(s), &settings, &lrc::progress::Silent)
                        .unwrap()
                        .states()
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, search, whole);
criterion_main!(benches);
