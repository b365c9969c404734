//! Draws where the compiled gait fails: compiles the committed flat
//! demonstrations (SVM, C = 1000, γ = 0.01, the default start set) and
//! prints the last configuration of failing episodes.
//!
//! ```sh
//! cargo run --release --example compile_failures -- 3x2 4x4:random:0
//! ```

use std::path::Path;

use lrc::compile::{compile, CompileConfig};
use lrc::lattice::{render_around, World};
use lrc::learn::{Grid, GridSettings, ModelKind, Spacing};
use lrc::sim::{run_episode, Scheduler, SimConfig};

fn main() {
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
    let compiled = compile(&demos, &cfg, &lrc::progress::Silent).unwrap();
    let table = compiled.table.controller();
    for arg in std::env::args().skip(1) {
        let mut parts = arg.split(':');
        let (r, c) = parts.next().unwrap().split_once('x').unwrap();
        let scheduler = match parts.next() {
            Some("random") => Scheduler::Random,
            _ => Scheduler::Sequential,
        };
        let seed: u64 = parts.next().map_or(0, |s| s.parse().unwrap());
        let start = World::rectangle(r.parse().unwrap(), c.parse().unwrap());
        let sim = SimConfig::builder()
            .scheduler(scheduler)
            .seed(seed)
            .record_trace(true)
            .build()
            .unwrap();
        let report = run_episode(&start, &table, &sim);
        let mut world = start.clone();
        let trace = report.trace.as_ref().unwrap();
        let mut last = None;
        for m in &trace.moves {
            if m.disconnects {
                last = Some((m.from, m.dir));
                break;
            }
            world.make_move(m.from, m.dir).unwrap();
        }
        let (lo, hi) = world.bounds().unwrap();
        let centre = lrc::lattice::Pos::new((lo.x + hi.x) / 2, (lo.y + hi.y) / 2);
        let margin = ((hi.x - lo.x).max(hi.y - lo.y) / 2) + 1;
        let marks: Vec<_> = last.iter().map(|&(p, _)| (p, 'A')).collect();
        println!(
            "{arg}: {} after {} moves{}",
            report.outcome.name(),
            report.moves,
            last.map_or(String::new(), |(p, d)| format!(", A at {p} would move {d}"))
        );
        print!("{}", render_around(&world, centre, margin, &marks));
    }
}
