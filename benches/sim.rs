//! Simulator speed: moves per second on 8×8, 32×32 and 100×100 rectangles.
//!
//! - `episode/RxC`: whole episodes of an eastward rule set (the built-in
//!   caterpillar, run through `lrc::runtime::RuleSet` unguarded, as the
//!   builtin is), up to 2000 moves;
//!   throughput is executed moves, so it includes every module's decision
//!   in every round (a round costs one decision per module by definition).
//! - `move/RxC`: the move machinery alone (connectivity test, relocation,
//!   incremental key updates) on the robot's corner module, back and forth:
//!   this is the cost that must not grow with the robot.
//! - `plain_move/RxC`: the same move with the plain model (`World`'s flood
//!   fill and window), for comparison.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use lrc::lattice::{check_move, Label, Pos, World};
use lrc::runtime::RuleSet;
use lrc::sim::{run_episode, Grid, SimConfig};

const SIZES: [u32; 3] = [8, 32, 100];

fn episodes(c: &mut Criterion) {
    let rules = lrc::controllers::caterpillar_rules();
    let controller = RuleSet::unguarded(&rules);
    let cfg = SimConfig::builder().max_moves(2000).build().unwrap();
    let mut group = c.benchmark_group("episode");
    group.sample_size(10);
    for n in SIZES {
        let world = World::rectangle(n, n);
        let moves = run_episode(&world, &controller, &cfg).moves;
        group.throughput(Throughput::Elements(moves));
        group.bench_with_input(
            BenchmarkId::from_parameter(format!("{n}x{n}")),
            &world,
            |b, w| b.iter(|| run_episode(black_box(w), &controller, &cfg).moves),
        );
    }
    group.finish();
}

fn moves(c: &mut Criterion) {
    let mut group = c.benchmark_group("move");
    for n in SIZES {
        let world = World::rectangle(n, n);
        let corner = Pos::new(n as i32 - 1, n as i32 - 1);
        let down = corner.step(Label::SE);
        let mut grid = Grid::new(&world);
        let m = grid.module_at(corner).unwrap();
        // Two moves per iteration: SE off the corner, NW back.
        group.throughput(Throughput::Elements(2));
        group.bench_function(BenchmarkId::from_parameter(format!("{n}x{n}")), |b| {
            b.iter(|| {
                assert!(grid.connected_without(corner));
                grid.relocate(m, down);
                black_box(grid.key(m));
                assert!(grid.connected_without(down));
                grid.relocate(m, corner);
                black_box(grid.key(m))
            })
        });
    }
    group.finish();
    let mut group = c.benchmark_group("plain_move");
    group.sample_size(10);
    for n in SIZES {
        let mut world = World::rectangle(n, n);
        let corner = Pos::new(n as i32 - 1, n as i32 - 1);
        group.throughput(Throughput::Elements(2));
        group.bench_function(BenchmarkId::from_parameter(format!("{n}x{n}")), |b| {
            b.iter(|| {
                let down = world.make_move(corner, Label::SE).unwrap();
                black_box(world.window(down));
                check_move(&world, down, Label::NW).unwrap();
                world.make_move(down, Label::NW).unwrap();
                black_box(world.window(corner))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, episodes, moves);
criterion_main!(benches);
