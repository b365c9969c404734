//! Planner speed and memory: configurations per second and bytes per
//! configuration.
//!
//! - `plan/START`: one whole search (forward breadth first, then the
//!   distances back from the goal) from a rectangle with goal 5, or through
//!   the tunnel of `tests/plan.rs`; throughput is configurations searched.
//!   Each search's bytes per configuration (the states, their index and
//!   their distances, `Plan::bytes_per_state`) are printed before its
//!   timing, since criterion measures time only.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use lrc::lattice::{Pos, World};
use lrc::plan::{Plan, PlanSettings};

/// A rows × 2 robot, a gap, then a passage 2 high and 3 long under rock
/// as high as the height bound.
fn tunnel(rows: i32) -> World {
    let modules = (0..2).flat_map(|x| (0..rows).map(move |y| Pos::new(x, y)));
    let rock = (3..6).flat_map(|x| (2..=rows + 1).map(move |y| Pos::new(x, y)));
    World::new(true, modules, rock).expect("the tunnel is a world")
}

fn search(c: &mut Criterion) {
    let settings = PlanSettings::default();
    let mut group = c.benchmark_group("plan");
    group.sample_size(10);
    let starts = [
        ("3x3".to_string(), World::rectangle(3, 3), 5),
        ("2x5".to_string(), World::rectangle(2, 5), 5),
        ("3x4".to_string(), World::rectangle(3, 4), 5),
        ("tunnel-3x2".to_string(), tunnel(3), 6),
    ];
    for (name, world, goal) in starts {
        let plan = Plan::search(&world, goal, &settings).expect("the bench's starts plan");
        println!(
            "plan/{name}: {} configurations, {} moves, {:.1} bytes per configuration",
            plan.len(),
            plan.start_distance(),
            plan.bytes_per_state()
        );
        group.throughput(Throughput::Elements(plan.len() as u64));
        group.bench_with_input(BenchmarkId::from_parameter(&name), &world, |b, w| {
            b.iter(|| Plan::search(black_box(w), goal, &settings).unwrap().len())
        });
    }
    group.finish();
}

criterion_group!(benches, search);
criterion_main!(benches);
