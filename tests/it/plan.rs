//! The planner against a plain breadth-first search of `MODEL.md` written
//! here (on `tests/plain`, which imports nothing from lrc): the same
//! configurations, the same distance for each, on small rectangles and a
//! tunnel; its answers never disconnect; its bound is named when hit; and
//! the tunnel figures of issue 19 under this planner's bounds.

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use crate::plain::{Plain, DELTAS, P};
use lrc::lattice::{check_move, Pos, World};
use lrc::plan::{answer, window_answers, Plan, PlanError, PlanSettings, Planner, FAR};
use lrc::runtime::Label;
use lrc::sim::{run_decided_observed, Outcome, Scheduler, SimConfig};
use lrc::verify::Config;

/// A rows × cols rectangle on the floor, south-west corner at (0, 0).
fn rectangle(rows: i32, cols: i32) -> Plain {
    Plain {
        floor: true,
        modules: (0..cols)
            .flat_map(|x| (0..rows).map(move |y| (x, y)))
            .collect(),
        obstacles: BTreeSet::new(),
    }
}

/// A rows × cols robot, a one-cell gap, then a tunnel `len` long whose
/// passage is `high` rows high under rock reaching `rock_top` (inclusive).
fn tunnel(rows: i32, cols: i32, len: i32, high: i32, rock_top: i32) -> Plain {
    let mut w = rectangle(rows, cols);
    for x in cols + 1..cols + 1 + len {
        for y in high..=rock_top {
            w.obstacles.insert((x, y));
        }
    }
    w
}

fn world(p: &Plain) -> World {
    World::new(
        p.floor,
        p.modules.iter().map(|&(x, y)| Pos::new(x, y)),
        p.obstacles.iter().map(|&(x, y)| Pos::new(x, y)),
    )
    .unwrap()
}

/// The plain search: every configuration reached by legal moves whose
/// target stays within x ≥ x_lo and y ≤ y_hi (the planner's bounds over a
/// floor), goal configurations not expanded; then each one's distance to a
/// goal by a breadth-first search over the *reversed* recorded edges.
fn plain_distances(start: &Plain, goal_dx: i64, x_lo: i32, y_hi: i32) -> BTreeMap<Vec<P>, u32> {
    let n = start.modules.len() as i64;
    let goal = start.sum_x() + goal_dx * n;
    let key = |w: &Plain| w.modules.iter().copied().collect::<Vec<P>>();
    let mut ids: BTreeMap<Vec<P>, usize> = BTreeMap::from([(key(start), 0)]);
    let mut worlds = vec![start.clone()];
    let mut back: Vec<Vec<usize>> = vec![Vec::new()];
    let mut queue = VecDeque::from([0usize]);
    while let Some(i) = queue.pop_front() {
        let w = worlds[i].clone();
        if w.sum_x() >= goal {
            continue;
        }
        for &p in &w.modules {
            for (dir, d) in DELTAS.iter().enumerate().skip(1) {
                let t = (p.0 + d.0, p.1 + d.1);
                if t.0 < x_lo || t.1 > y_hi || !w.legal_local(p, dir) || !w.connected_without(p) {
                    continue;
                }
                let mut next = w.clone();
                next.modules.remove(&p);
                next.modules.insert(t);
                let k = key(&next);
                let j = match ids.get(&k) {
                    Some(&j) => j,
                    None => {
                        ids.insert(k, worlds.len());
                        worlds.push(next);
                        back.push(Vec::new());
                        queue.push_back(worlds.len() - 1);
                        worlds.len() - 1
                    }
                };
                back[j].push(i);
            }
        }
    }
    let mut dist = vec![u32::MAX; worlds.len()];
    let mut queue = VecDeque::new();
    for (i, w) in worlds.iter().enumerate() {
        if w.sum_x() >= goal {
            dist[i] = 0;
            queue.push_back(i);
        }
    }
    while let Some(j) = queue.pop_front() {
        for &i in &back[j] {
            if dist[i] == u32::MAX {
                dist[i] = dist[j] + 1;
                queue.push_back(i);
            }
        }
    }
    ids.into_iter().map(|(k, i)| (k, dist[i])).collect()
}

fn settings(height: u32, west: u32) -> PlanSettings {
    PlanSettings::builder()
        .height(height)
        .west(west)
        .build()
        .unwrap()
}

/// The planner's distances equal the plain search's, configuration for
/// configuration (and it searched the same configurations).
fn same_distances(start: &Plain, goal_dx: u32, height: u32, west: u32) -> Plan {
    let top = start.modules.iter().map(|p| p.1).max().unwrap();
    let plain = plain_distances(start, goal_dx as i64, -(west as i32), top + height as i32);
    let plan = Plan::search(&world(start), goal_dx, &settings(height, west)).unwrap();
    assert_eq!(plan.len(), plain.len(), "configurations searched");
    for (modules, &d) in &plain {
        let ps: Vec<Pos> = modules.iter().map(|&(x, y)| Pos::new(x, y)).collect();
        let got = plan.distance(Config::encode(&ps).unwrap());
        let want = if d == u32::MAX { FAR } else { d };
        assert_eq!(got, Some(want), "{modules:?}");
    }
    plan
}

#[test]
fn distances_equal_a_plain_search_on_small_rectangles() {
    for (rows, cols) in [(2, 2), (2, 3), (3, 2)] {
        for (height, west) in [(1, 1), (2, 0)] {
            let plan = same_distances(&rectangle(rows, cols), 3, height, west);
            assert!(plan.start_distance() >= 3 * (rows * cols) as u32);
        }
    }
}

#[test]
fn distances_equal_a_plain_search_through_a_tunnel() {
    // A 2×2 robot, a passage 2 high and 2 long under rock as high as the
    // height bound lets a module stand.
    let start = tunnel(2, 2, 2, 2, 3);
    let plan = same_distances(&start, 5, 1, 1);
    assert!(plan.start_distance() < FAR);
}

#[test]
fn the_tunnel_figures() {
    // Issue 19: a 2×2 robot passes a tunnel 2 high and 3 long in 24
    // moves, a 3×2 in 36. Here: the robot at x = 0, one empty column, the
    // tunnel, rock up to the height bound (1 row over the robot), the goal
    // the robot's west column just past the tunnel (6 cells).
    let two = Plan::search(&world(&tunnel(2, 2, 3, 2, 3)), 6, &settings(1, 1)).unwrap();
    assert_eq!((two.start_distance(), two.len()), (24, TWO_BY_TWO_STATES));
    let three = Plan::search(&world(&tunnel(3, 2, 3, 2, 4)), 6, &settings(1, 1)).unwrap();
    assert_eq!(
        (three.start_distance(), three.len()),
        (36, THREE_BY_TWO_STATES)
    );
}

// The moves are the issue's; the configurations differ (860 and 8,981
// there): the issue does not say its bounds, and under these (height 1,
// west 1, rock to the height bound, the goal a sink) the search is
// smaller. No sweep of the height, west, gap, goal and rock bounds
// reproduced 860 for the 2×2 (its counts stay below 300 here).
const TWO_BY_TWO_STATES: usize = 142;
const THREE_BY_TWO_STATES: usize = 998;

#[test]
fn answers_never_disconnect_and_bring_the_goal_nearer() {
    for start in [rectangle(2, 3), rectangle(3, 2), tunnel(2, 2, 2, 2, 3)] {
        let plan = Plan::search(&world(&start), 3, &PlanSettings::default()).unwrap();
        for (i, &c) in plan.states().iter().enumerate() {
            let d = plan.distances_in_order()[i];
            let w = c.world(plan.space());
            let mut some_move = false;
            for p in c.positions() {
                let l = answer(&plan, c, p, None).unwrap();
                if l == Label::Stay {
                    continue;
                }
                some_move = true;
                assert!(check_move(&w, p, l).is_ok(), "{p} {l}");
                let mut after = w.clone();
                let to = after.make_move(p, l).unwrap();
                let moved: Vec<Pos> = after.modules().iter().copied().collect();
                assert_eq!(plan.distance(Config::encode(&moved).unwrap()), Some(d - 1));
                assert_ne!(to, p);
            }
            assert_eq!(some_move, d != 0 && d != FAR, "state {i} at distance {d}");
        }
    }
}

#[test]
fn episodes_succeed_in_the_planned_moves_under_both_schedulers() {
    let planner = Planner::new(PlanSettings::default(), None);
    for (rows, cols) in [(2, 2), (2, 3), (3, 2), (3, 3)] {
        let w = World::rectangle(rows, cols);
        let best = planner.plan(&w, 5).unwrap().start_distance() as u64;
        for (scheduler, seed) in [(Scheduler::Sequential, 0), (Scheduler::Random, 7)] {
            let cfg = SimConfig::builder()
                .scheduler(scheduler)
                .seed(seed)
                .build()
                .unwrap();
            let r = run_decided_observed(&w, &planner, &cfg, |_, _, _, _| {}).unwrap();
            assert_eq!((r.outcome, r.moves), (Outcome::Success, best));
        }
    }
}

#[test]
fn the_bound_is_named_when_hit() {
    let w = World::rectangle(3, 3);
    let small = PlanSettings::builder().max_states(50).build().unwrap();
    let err = Plan::search(&w, 5, &small).unwrap_err();
    assert_eq!(err, PlanError::Bound { max_states: 50 });
    let e = err.into_error(&small);
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("bound of 50 configurations"), "{e}");
}

#[test]
fn an_unreachable_goal_is_a_found_failure() {
    // A 2×2 robot boxed in by rock: no way east.
    let mut start = rectangle(2, 2);
    for y in 0..4 {
        start.obstacles.insert((3, y));
    }
    let err = Plan::search(&world(&start), 5, &PlanSettings::default()).unwrap_err();
    assert!(matches!(err, PlanError::Unreachable { .. }), "{err:?}");
    assert_eq!(err.into_error(&PlanSettings::default()).exit_code(), 1);
}

#[test]
fn contradictions_per_window_are_counted() {
    let plan = Plan::search(&World::rectangle(2, 3), 3, &PlanSettings::default()).unwrap();
    let answers = window_answers(&plan, None);
    assert!(answers.windows() > 0);
    assert!(answers.contradicted() <= answers.windows());
    for (_, labels) in answers.contradictions() {
        assert!(labels.len() > 1);
    }
}
