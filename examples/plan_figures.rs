//! The planner's figures for README: the tunnel cases (moves,
//! configurations searched, bytes per configuration) and, on small
//! rectangles with goal 5, how many windows get more than one distinct
//! answer, over every searched configuration and over the planner's own
//! episodes (sequential, random seeds 0..10), without a preferred
//! controller and preferring `rules/eastward.lr`.
//! Run: cargo run --release --example plan_figures

use lrc::lattice::{Pos, World};
use lrc::plan::{window_answers, Plan, PlanSettings, Planner, WindowAnswers};
use lrc::runtime::Controller;
use lrc::sim::{run_decided_observed, Scheduler, SimConfig};

fn tunnel(rows: i32) -> World {
    let modules = (0..2).flat_map(|x| (0..rows).map(move |y| Pos::new(x, y)));
    let rock = (3..6).flat_map(|x| (2..=rows + 1).map(move |y| Pos::new(x, y)));
    World::new(true, modules, rock).expect("a world")
}

fn main() -> lrc::Result<()> {
    let settings = PlanSettings::default();
    for rows in [2, 3] {
        let plan =
            Plan::search(&tunnel(rows), 6, &settings).map_err(|e| e.into_error(&settings))?;
        println!(
            "tunnel {rows}x2 (2 high, 3 long, goal 6): {} moves, {} configurations, {:.1} bytes/configuration",
            plan.start_distance(),
            plan.len(),
            plan.bytes_per_state()
        );
    }
    let source = lrc::io::read_source(std::path::Path::new("rules/eastward.lr"))?;
    let eastward = lrc::rules::parse(&source)?.controller();
    println!("rectangle  prefer    configurations  windows(all)  contradicted  windows(episodes)  contradicted");
    for (rows, cols) in [(2, 2), (2, 3), (3, 2), (3, 3), (2, 4), (3, 4)] {
        let w = World::rectangle(rows, cols);
        for (name, preferred) in [
            ("none", None),
            ("eastward", Some(&eastward as &dyn Controller)),
        ] {
            let plan = Plan::search(&w, 5, &settings).map_err(|e| e.into_error(&settings))?;
            let all = window_answers(&plan, preferred);
            let boxed: Option<Box<dyn Controller + Send + Sync>> =
                preferred.map(|_| Box::new(eastward.clone()) as Box<dyn Controller + Send + Sync>);
            let planner = Planner::new(settings.clone(), boxed);
            let mut episodes = WindowAnswers::default();
            let mut runs = vec![(Scheduler::Sequential, 0)];
            runs.extend((0..10).map(|s| (Scheduler::Random, s)));
            for (scheduler, seed) in runs {
                let cfg = SimConfig::builder()
                    .scheduler(scheduler)
                    .seed(seed)
                    .build()?;
                run_decided_observed(&w, &planner, &cfg, |_, _, key, label| {
                    episodes.record(key, label)
                })?;
            }
            println!(
                "{rows}x{cols}        {name:<9} {:>14}  {:>12}  {:>12}  {:>17}  {:>12}",
                plan.len(),
                all.windows(),
                all.contradicted(),
                episodes.windows(),
                episodes.contradicted()
            );
        }
    }
    Ok(())
}
