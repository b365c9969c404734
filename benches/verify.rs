//! Verifier speed and memory: configurations per second, bytes per
//! configuration.
//!
//! - `explore/TABLE/START`: the breadth-first search alone (encoding,
//!   windows, memoised decisions, connectivity, the hash table) from a
//!   rectangle, with a fresh memo each time (so the controller's decisions
//!   are part of the cost); throughput is configurations stored.
//! - `verify/TABLE/START`: the whole verification of one start: the search,
//!   the strongly connected components, the counterexamples.
//! - Then the scale table, printed (one run each, not criterion's
//!   statistics, since the big starts take seconds to minutes): every
//!   rectangle 2..5 × 2..5 and every 2×k and k×2 up to k = 12, for
//!   `rules/eastward.lr` and `rules/demos.lr`, each searched to
//!   `LRC_BENCH_MAX_STATES` states (default 2 000 000; 0 skips the table)
//!   within `LRC_BENCH_MAX_MEMORY` bytes (default 8 GiB): states, whether
//!   complete, the proved depth, seconds, states per second on the threads
//!   rayon has, and bytes per state at the peak (16-byte keys up to 18
//!   modules, 32-byte ones past them). Starts past
//!   `lrc::verify::MAX_MODULES` (28) are listed as out of reach.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use lrc::lattice::World;
use lrc::sim::Start;
use lrc::verify::{explore, verify, Decisions, VerifySettings, MAX_MODULES};

fn table(name: &str) -> lrc::rules::TableController {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
    let source = lrc::io::read_source(&path).expect("the table reads");
    lrc::rules::parse(&source).expect("parses").controller()
}

const TABLES: [&str; 2] = ["rules/eastward.lr", "rules/demos.lr"];
const STARTS: [(u32, u32); 3] = [(3, 3), (2, 6), (3, 4)];

fn short(name: &str) -> &str {
    name.trim_start_matches("rules/").trim_end_matches(".lr")
}

fn search(c: &mut Criterion) {
    let mut group = c.benchmark_group("explore");
    group.sample_size(10);
    for name in TABLES {
        let table = table(name);
        for (rows, cols) in STARTS {
            let world = World::rectangle(rows, cols);
            let states = explore(&world, &Decisions::new(&table), 5, usize::MAX, |_| {})
                .unwrap()
                .states
                .len();
            group.throughput(Throughput::Elements(states as u64));
            group.bench_with_input(
                BenchmarkId::new(short(name), format!("{rows}x{cols}")),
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
    }
    group.finish();
}

fn whole(c: &mut Criterion) {
    let settings = VerifySettings::default();
    let mut group = c.benchmark_group("verify");
    group.sample_size(10);
    for name in TABLES {
        let table = table(name);
        for (rows, cols) in STARTS {
            let starts = [Start::rectangle(rows, cols)];
            let report = verify(&table, &starts, &settings, &lrc::progress::Silent).unwrap();
            let s = &report.starts[0];
            println!(
                "verify/{}/{rows}x{cols}: {} states, {:.1} bytes per state at the peak",
                short(name),
                s.states,
                s.bytes_per_state()
            );
            group.throughput(Throughput::Elements(s.states as u64));
            group.bench_with_input(
                BenchmarkId::new(short(name), format!("{rows}x{cols}")),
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
    }
    group.finish();
}

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The scale table (see the module's documentation).
fn scale(_: &mut Criterion) {
    let max_states = env_number("LRC_BENCH_MAX_STATES", 2_000_000) as usize;
    if max_states == 0 {
        return;
    }
    let max_memory = env_number("LRC_BENCH_MAX_MEMORY", 8 << 30);
    let settings = VerifySettings::builder()
        .max_states(max_states)
        .max_memory(max_memory)
        .counterexamples(1)
        .build()
        .expect("valid bounds");
    let mut starts: Vec<(u32, u32)> = Vec::new();
    for rows in 2..=5 {
        for cols in 2..=5 {
            starts.push((rows, cols));
        }
    }
    for k in 6..=12 {
        starts.push((2, k));
        starts.push((k, 2));
    }
    println!(
        "scale: at most {max_states} states and {max_memory} bytes per start, {} threads, load average {}",
        rayon::current_num_threads(),
        std::fs::read_to_string("/proc/loadavg")
            .map(|l| l.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
            .unwrap_or_else(|_| "unknown".to_string())
    );
    println!("table     start  modules      states  complete  proved depth  seconds   states/s  bytes/state");
    for name in TABLES {
        let table = table(name);
        for &(rows, cols) in &starts {
            let modules = (rows * cols) as usize;
            if modules > MAX_MODULES {
                println!(
                    "{:<8}  {:>5}  {modules:>7}  out of reach: more than {MAX_MODULES} modules",
                    short(name),
                    format!("{rows}x{cols}")
                );
                continue;
            }
            let report = verify(
                &table,
                &[Start::rectangle(rows, cols)],
                &settings,
                &lrc::progress::Silent,
            )
            .expect("verifies");
            let s = &report.starts[0];
            println!(
                "{:<8}  {:>5}  {modules:>7}  {:>10}  {:<8}  {:>12}  {:>7.2}  {:>9.0}  {:>11.1}",
                short(name),
                format!("{rows}x{cols}"),
                s.states,
                if s.complete { "yes" } else { "no" },
                s.proved_depth.map_or("-".to_string(), |d| d.to_string()),
                s.seconds,
                s.states as f64 / s.seconds.max(1e-9),
                s.bytes_per_state()
            );
        }
    }
}

criterion_group!(benches, search, whole, scale);
criterion_main!(benches);
