//! Decisions per second, for every table in `rules/`, on the windows the
//! episodes of 2..8 × 2..8 meet (both schedulers, every decision in the
//! order the episodes make it) and on 100,000 uniform random valid keys:
//! the generated Rust (the chain, the lookup, the automaton where the table
//! has one within the shape's states, and for the two gaits the tree at
//! most three cells deep), the C of `lrc emit --c` in every shape
//! (compiled by the cc crate in `examples/c-controller`'s build script,
//! called through FFI), lrc's interpreter (`TableController` over the
//! parsed `.lr` file) and, for the compiled table, the SVM it was compiled
//! from (C and gamma from the table's provenance, fitted on `demos/`).
//!
//! Before measuring it prints the machine's load (`/proc/loadavg`) and the
//! code sizes: the generated Rust lookup's tables, and the C of each shape
//! compiled with the host's `cc -O2` and, when installed,
//! `arm-none-eabi-gcc -mcpu=cortex-m0 -mthumb -Os` (text: code and
//! `const` tables). After each group it prints decisions per second of
//! every subject from its own timed passes over the same windows, and how
//! many times the interpreter and the SVM the fastest generated shape is.
//! Run with `cargo bench -p lrc-example-controller`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use lrc::emit::c::{CSettings, CShape};
use lrc::runtime::{Cell, Controller, Label, WindowKey};
use lrc_example_c_controller as c;

#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod eastward {
    include!(concat!(env!("OUT_DIR"), "/eastward.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod demos {
    include!(concat!(env!("OUT_DIR"), "/demos.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod obstacles {
    include!(concat!(env!("OUT_DIR"), "/eastward_obstacles.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod eastward_lookup {
    include!(concat!(env!("OUT_DIR"), "/eastward_lookup.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod demos_lookup {
    include!(concat!(env!("OUT_DIR"), "/demos_lookup.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod obstacles_lookup {
    include!(concat!(env!("OUT_DIR"), "/eastward_obstacles_lookup.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod eastward_automaton {
    include!(concat!(env!("OUT_DIR"), "/eastward_automaton.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod obstacles_automaton {
    include!(concat!(env!("OUT_DIR"), "/eastward_obstacles_automaton.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide_many`, not `Rules`")]
mod eastward_sliced {
    include!(concat!(env!("OUT_DIR"), "/eastward_sliced.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide_many`, not `Rules`")]
mod demos_sliced {
    include!(concat!(env!("OUT_DIR"), "/demos_sliced.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide_many`, not `Rules`")]
mod obstacles_sliced {
    include!(concat!(env!("OUT_DIR"), "/eastward_obstacles_sliced.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod eastward_tree3 {
    include!(concat!(env!("OUT_DIR"), "/eastward_tree3.rs"));
}
#[allow(dead_code, reason = "the benchmark calls `decide` itself, not `Rules`")]
mod demos_tree3 {
    include!(concat!(env!("OUT_DIR"), "/demos_tree3.rs"));
}

/// A table, with the `.lr` file its generated forms were made from.
struct Subject {
    name: &'static str,
    path: &'static str,
}

/// A generated `decide`, passed as its function item (not a pointer, so the
/// compiler may inline it into the loop as it inlines the interpreter) or,
/// for the C, called through FFI.
trait Decide: Fn(WindowKey) -> Label + Copy {}
impl<F: Fn(WindowKey) -> Label + Copy> Decide for F {}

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

/// A batch decision, `out[j]` for `keys[j]` (the sliced shape's
/// `decide_many`).
type Many = fn(&[WindowKey], &mut [Label]);

/// Decides every window once in one call of `many` (as a host deciding for
/// all its modules at once would), then sums the labels as [`run`] does.
fn run_many(many: Many, windows: &[WindowKey], out: &mut [Label]) -> u64 {
    many(black_box(windows), out);
    out.iter().map(|&l| u64::from(l.index())).sum()
}

/// Decisions per second of `many` on `windows`, timed as [`rate`] times.
fn rate_many(many: Many, windows: &[WindowKey]) -> f64 {
    let mut out = vec![Label::Stay; windows.len()];
    timed(|| run_many(many, windows, &mut out), windows.len())
}

/// Decides every window once; the sum keeps the work from being dropped.
fn run(decide: impl Fn(WindowKey) -> Label, windows: &[WindowKey]) -> u64 {
    windows
        .iter()
        .map(|&k| u64::from(decide(black_box(k)).index()))
        .sum()
}

/// Decisions per second of `decide` on `windows`: the best of timed passes
/// (at least 0.2 s in all, and three passes unless they take 2 s: the
/// SVM's take seconds each).
fn rate(decide: impl Fn(WindowKey) -> Label, windows: &[WindowKey]) -> f64 {
    timed(|| run(&decide, windows), windows.len())
}

/// `n` over the best time of `pass`, timed as [`rate`] says.
fn timed(mut pass: impl FnMut() -> u64, n: usize) -> f64 {
    let (mut best, mut spent, mut passes) = (Duration::MAX, Duration::ZERO, 0);
    while passes == 0
        || spent < Duration::from_millis(200)
        || (passes < 3 && spent < Duration::from_secs(2))
    {
        let start = Instant::now();
        black_box(pass());
        let took = start.elapsed();
        best = best.min(took);
        spent += took;
        passes += 1;
    }
    n as f64 / best.as_secs_f64()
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

/// The text size (code and `const` tables) of `source` compiled by
/// `compiler` with `flags`, from the `size` tool `size`; `None` when
/// either is missing.
fn object_text(dir: &Path, compiler: &str, size: &str, flags: &[&str]) -> Option<u64> {
    let ok = Command::new(compiler)
        .current_dir(dir)
        .args(["-std=c99", "-c", "rules.c", "-o", "rules.o"])
        .args(flags)
        .status()
        .ok()?
        .success();
    if !ok {
        return None;
    }
    let out = Command::new(size)
        .current_dir(dir)
        .arg("rules.o")
        .output()
        .ok()?;
    let text = String::from_utf8(out.stdout).ok()?;
    text.lines().nth(1)?.split_whitespace().next()?.parse().ok()
}

/// Prints the machine's load and every table's code sizes.
fn sizes(subjects: &[Subject]) {
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_else(|_| "unknown".into());
    println!("load average (1, 5, 15 min): {}", load.trim());
    let dir = std::env::temp_dir().join(format!("lrc-bench-sizes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("the temporary folder is writable");
    for s in subjects {
        let (table, _) = common::interpreted(s.path);
        let rules = table.compile();
        let words = rules.len().div_ceil(64);
        let guarded = table.header().guarded()
            && table
                .self_guarded()
                .iter()
                .zip(&rules)
                .any(|(&proved, r)| !proved && r.action != Label::Stay);
        let carries = lrc::runtime::lookup::carries_block(rules.len(), words, guarded);
        let chunks = lrc::runtime::lookup::chunk_count(&rules, carries);
        println!(
            "{}: {} rules, {} constrained key bits in {chunks} chunks{}; Rust lookup tables {} bytes",
            s.name,
            rules.len(),
            lrc::runtime::lookup::constrained_bits(&rules).count_ones(),
            if carries { " (with the guard's 3x3 block)" } else { "" },
            chunks * 256 * words * 8 + words * 88 + chunks * 4
        );
        match lrc::emit::automaton::automaton(&table) {
            Ok(d) => {
                let bytes = d.rust_table_bytes();
                println!(
                    "  automaton: {} chunks, states per layer {:?} ({} in all), guard {}; Rust tables {bytes} bytes",
                    d.shifts.len(),
                    d.widths(),
                    d.states(),
                    if d.flagged() { "called after it" } else { "folded in or not needed" },
                );
            }
            Err(e) => println!("  automaton: none ({e})"),
        }
        for (shape, shape_name) in [
            (CShape::Chain, "chain"),
            (CShape::Lookup, "lookup"),
            (CShape::Packed, "packed"),
            (CShape::Automaton, "automaton"),
            (CShape::Sliced, "sliced"),
        ] {
            let settings = CSettings::builder().shape(shape).build().expect("valid");
            let Ok(code) = lrc::emit::c::generate_with(&table, s.path, "rules.h", &settings) else {
                continue;
            };
            std::fs::write(dir.join("rules.h"), &code.header).expect("writable");
            std::fs::write(dir.join("rules.c"), &code.source).expect("writable");
            let show = |n: Option<u64>| n.map_or("-".to_string(), |n| format!("{n} bytes"));
            let host = object_text(&dir, "cc", "size", &["-O2"]);
            let m0 = object_text(
                &dir,
                "arm-none-eabi-gcc",
                "arm-none-eabi-size",
                &["-mcpu=cortex-m0", "-mthumb", "-Os"],
            );
            println!(
                "  C {shape_name:9}: text {} (cc -O2), {} (Cortex-M0 -Os)",
                show(host),
                show(m0)
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The batch columns: the sliced shape's `decide_many`, Rust and C, each
/// deciding all the windows in one call.
const BATCHED: [&str; 2] = ["generated sliced (batch)", "generated C sliced (batch)"];

const SUBJECTS: [Subject; 3] = [
    Subject {
        name: "eastward",
        path: "rules/eastward.lr",
    },
    Subject {
        name: "demos",
        path: "rules/demos.lr",
    },
    Subject {
        name: "eastward-obstacles",
        path: "rules/eastward-obstacles.lr",
    },
];

fn decisions(c: &mut Criterion) {
    sizes(&SUBJECTS);
    let [east, demo, obst] = &SUBJECTS;
    let none = None::<fn(WindowKey) -> Label>;
    table(
        c,
        east,
        eastward::decide,
        eastward_lookup::decide,
        Some(eastward_tree3::decide),
        Some((eastward_automaton::decide, c::eastward_automaton)),
        c::eastward,
        c::eastward_lookup,
        c::eastward_packed,
        [eastward_sliced::decide_many, c::eastward_sliced_many],
    );
    // No automaton: its diagram is far past the shape's states.
    table(
        c,
        demo,
        demos::decide,
        demos_lookup::decide,
        Some(demos_tree3::decide),
        none.zip(none),
        c::demos,
        c::demos_lookup,
        c::demos_packed,
        [demos_sliced::decide_many, c::demos_sliced_many],
    );
    table(
        c,
        obst,
        obstacles::decide,
        obstacles_lookup::decide,
        none,
        Some((obstacles_automaton::decide, c::obstacles_automaton)),
        c::obstacles,
        c::obstacles_lookup,
        c::obstacles_packed,
        [obstacles_sliced::decide_many, c::obstacles_sliced_many],
    );
}

/// One table's groups (episodes, uniform) and their summaries. Each
/// subject is its own generic argument, so every call is as direct as a
/// firmware's.
#[allow(clippy::too_many_arguments)]
fn table(
    c: &mut Criterion,
    s: &Subject,
    chain: impl Decide,
    lookup: impl Decide,
    tree3: Option<impl Decide>,
    automaton: Option<(impl Decide, impl Decide)>,
    c_chain: impl Decide,
    c_lookup: impl Decide,
    c_packed: impl Decide,
    sliced: [Many; 2],
) {
    let (table, interpreted) = common::interpreted(s.path);
    let svm = (table.header().meta("model") == Some("svm")).then(|| svm_of(&table));
    let inputs = [
        ("episodes", common::episode_stream(&interpreted)),
        ("uniform", uniform_keys(100_000)),
    ];
    for (input, windows) in inputs {
        let mut generated: Vec<(&str, &dyn Fn(WindowKey) -> Label)> = vec![
            ("generated chain", &chain),
            ("generated lookup", &lookup),
            ("generated C chain", &c_chain),
            ("generated C lookup", &c_lookup),
            ("generated C packed", &c_packed),
        ];
        if let Some(tree3) = &tree3 {
            generated.push(("generated tree depth 3", tree3));
        }
        if let Some((rust, c)) = &automaton {
            generated.push(("generated automaton", rust));
            generated.push(("generated C automaton", c));
        }
        // Like with like: every generated form decides every window as
        // the interpreter.
        for &k in &windows {
            let want = interpreted.decide(k);
            for (what, decide) in &generated {
                assert_eq!(decide(k), want, "{}: {what} differs on\n{k}", s.name);
            }
        }
        let mut out = vec![Label::Stay; windows.len()];
        for (what, many) in BATCHED.iter().zip(sliced) {
            many(&windows, &mut out);
            for (&k, &got) in windows.iter().zip(&out) {
                assert_eq!(
                    got,
                    interpreted.decide(k),
                    "{}: {what} differs on\n{k}",
                    s.name
                );
            }
        }
        let mut group = c.benchmark_group(format!("decide/{}/{input}", s.name));
        group.throughput(Throughput::Elements(windows.len() as u64));
        group.bench_function("generated chain", |b| b.iter(|| run(chain, &windows)));
        group.bench_function("generated lookup", |b| b.iter(|| run(lookup, &windows)));
        group.bench_function("generated C chain", |b| b.iter(|| run(c_chain, &windows)));
        group.bench_function("generated C lookup", |b| b.iter(|| run(c_lookup, &windows)));
        group.bench_function("generated C packed", |b| b.iter(|| run(c_packed, &windows)));
        if let Some(tree3) = tree3 {
            group.bench_function("generated tree depth 3", |b| {
                b.iter(|| run(tree3, &windows))
            });
        }
        if let Some((rust, c)) = automaton {
            group.bench_function("generated automaton", |b| b.iter(|| run(rust, &windows)));
            group.bench_function("generated C automaton", |b| b.iter(|| run(c, &windows)));
        }
        for (what, many) in BATCHED.iter().zip(sliced) {
            group.bench_function(*what, |b| b.iter(|| run_many(many, &windows, &mut out)));
        }
        group.bench_function("interpreted", |b| {
            b.iter(|| run(|k| interpreted.decide(k), &windows))
        });
        if let Some(svm) = &svm {
            group.sample_size(10);
            group.bench_function("svm", |b| b.iter(|| run(|k| svm.decide(k), &windows)));
        }
        group.finish();
        // The summary: every subject timed again on the same windows, in
        // this run, so the ratios compare like with like.
        println!(
            "summary decide/{}/{input} ({} windows), decisions/s:",
            s.name,
            windows.len()
        );
        let mut rates = vec![
            ("generated chain", rate(chain, &windows)),
            ("generated lookup", rate(lookup, &windows)),
            ("generated C chain", rate(c_chain, &windows)),
            ("generated C lookup", rate(c_lookup, &windows)),
            ("generated C packed", rate(c_packed, &windows)),
        ];
        if let Some(tree3) = tree3 {
            rates.push(("generated tree depth 3", rate(tree3, &windows)));
        }
        if let Some((rust, c)) = automaton {
            rates.push(("generated automaton", rate(rust, &windows)));
            rates.push(("generated C automaton", rate(c, &windows)));
        }
        for (what, many) in BATCHED.iter().zip(sliced) {
            rates.push((*what, rate_many(many, &windows)));
        }
        let mut fastest = ("", 0.0f64);
        for &(what, r) in &rates {
            println!("  {what:24} {:8.1} M/s", r / 1e6);
            if r > fastest.1 {
                fastest = (what, r);
            }
        }
        let interpreter = rate(|k| interpreted.decide(k), &windows);
        println!("  {:24} {:8.1} M/s", "interpreted", interpreter / 1e6);
        print!(
            "  fastest, {}: {:.2}x the interpreter",
            fastest.0,
            fastest.1 / interpreter
        );
        if let Some(svm) = &svm {
            let r = rate(|k| svm.decide(k), &windows);
            print!(", {:.0}x the svm ({:.3} M/s)", fastest.1 / r, r / 1e6);
        }
        println!();
    }
}

criterion_group!(benches, decisions);
criterion_main!(benches);
