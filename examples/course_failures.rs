//! Draws where a controller fails on world files (the obstacle courses):
//! runs each episode and prints its last configuration, the module whose
//! decision ended a `disconnected` episode marked `A`.
//!
//! ```sh
//! cargo run --release --example course_failures -- rules.lr courses/tall-5x5.world courses/one-4x4.world:random:3
//! ```

use lrc::lattice::{render_around, Pos};
use lrc::sim::{run_episode, Scheduler, SimConfig};

fn main() {
    let mut args = std::env::args().skip(1);
    let controller = lrc::controllers::load(&args.next().expect("a controller")).unwrap();
    for arg in args {
        let mut parts = arg.split(':');
        let path = parts.next().unwrap();
        let scheduler = match parts.next() {
            Some("random") => Scheduler::Random,
            _ => Scheduler::Sequential,
        };
        let seed: u64 = parts.next().map_or(0, |s| s.parse().unwrap());
        let source = lrc::io::read_source(std::path::Path::new(path)).unwrap();
        let start = lrc::demo::load_start(&source).unwrap();
        let base = SimConfig::builder()
            .scheduler(scheduler)
            .seed(seed)
            .record_trace(true);
        let report = run_episode(&start.world, &controller, &start.sim_config(base).unwrap());
        let mut world = start.world.clone();
        let mut last = None;
        for m in &report.trace.as_ref().unwrap().moves {
            if m.disconnects {
                last = Some((m.from, m.dir));
                break;
            }
            world.make_move(m.from, m.dir).unwrap();
        }
        // The robot and the obstacles within two cells of it.
        let (lo, hi) = world.bounds().unwrap();
        let (lo, hi) = (Pos::new(lo.x.max(0), lo.y), hi);
        let modules = world.modules();
        let (mx0, mx1) = (
            modules.iter().map(|p| p.x).min().unwrap() - 2,
            modules.iter().map(|p| p.x).max().unwrap() + 2,
        );
        let (x0, x1) = (lo.x.max(mx0), hi.x.min(mx1));
        let centre = Pos::new((x0 + x1) / 2, (lo.y + hi.y) / 2);
        let margin = ((x1 - x0).max(hi.y - lo.y) / 2) + 1;
        let marks: Vec<_> = last.iter().map(|&(p, _)| (p, 'A')).collect();
        println!(
            "{arg}: {} after {} moves, com_dx {:.2} of {}{}",
            report.outcome.name(),
            report.moves,
            report.com_dx,
            start.goal_dx,
            last.map_or(String::new(), |(p, d)| format!(", A at {p} would move {d}"))
        );
        print!("{}", render_around(&world, centre, margin, &marks));
    }
}
