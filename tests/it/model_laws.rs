//! Property tests of the lattice model's laws (`MODEL.md`).
//!
//! The move laws only say something about legal moves, and most random
//! worlds have none to test (a random 6×6 world is disconnected before any
//! move). So the move laws grow connected robots ([`robot`]), try every
//! module and direction, count the robots that had a legal move, and
//! assert that most did.

use lrc::lattice::{check_move, Cell, Label, Pos, WindowKey, World};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

/// A connected robot of 1 to 12 modules grown in a 6×6 box (each module
/// next to an earlier one by an edge), a few obstacles in free cells, and
/// a floor or not.
fn robot() -> impl Strategy<Value = World> {
    (
        any::<bool>(),
        proptest::collection::vec((any::<prop::sample::Index>(), 0usize..4), 1..12),
        proptest::collection::vec(0u8..36, 0..4),
    )
        .prop_map(|(floor, growth, obstacle_cells)| {
            let inside = |p: Pos| (0..6).contains(&p.x) && (0..6).contains(&p.y);
            let mut modules = vec![Pos::new(2, 0)];
            for (from, side) in growth {
                let p = modules[from.index(modules.len())].edge_neighbours()[side];
                if inside(p) && !modules.contains(&p) {
                    modules.push(p);
                }
            }
            let obstacles: Vec<Pos> = obstacle_cells
                .into_iter()
                .map(|i| Pos::new((i % 6) as i32, (i / 6) as i32))
                .filter(|p| !modules.contains(p))
                .collect::<std::collections::BTreeSet<_>>()
                .into_iter()
                .collect();
            World::new(floor, modules, obstacles).expect("disjoint by construction")
        })
}

fn cell() -> impl Strategy<Value = Cell> {
    prop_oneof![Just(Cell::Empty), Just(Cell::Module), Just(Cell::Obstacle)]
}

proptest! {
    #[test]
    fn window_key_round_trip(cells in proptest::collection::vec(cell(), 25)) {
        let key = WindowKey::from_fn(|c, r| cells[5 * c + r]);
        prop_assert_eq!(WindowKey::from_bits(key.bits()), Ok(key));
        for c in 0..5 {
            for r in 0..5 {
                let want = if (c, r) == (2, 2) { Cell::Module } else { cells[5 * c + r] };
                prop_assert_eq!(key.cell(c, r), want);
            }
        }
        let again = WindowKey::from_fn(|c, r| key.cell(c, r));
        prop_assert_eq!(again, key);
    }
}

/// Runs `law` on every module and direction of 256 connected robots; the
/// law returns whether the move reached it (was legal). Asserts that at
/// least three quarters of the robots had a legal move, so the law is
/// tested, not assumed.
fn check_on_legal_moves(law: impl Fn(&World, Pos, Label) -> Result<bool, TestCaseError>) {
    let reached = std::cell::Cell::new(0usize);
    let cases = 256;
    let mut runner = TestRunner::new(Config::with_cases(cases));
    runner
        .run(&robot(), |w| {
            let mut any = false;
            for &from in w.modules() {
                for dir in &Label::ALL[1..] {
                    any |= law(&w, from, *dir)?;
                }
            }
            if any {
                reached.set(reached.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    assert!(
        reached.get() * 4 >= cases as usize * 3,
        "only {} of {cases} robots had a legal move",
        reached.get()
    );
}

#[test]
fn the_reverse_of_a_legal_move_is_legal_after_it() {
    check_on_legal_moves(|w, from, dir| {
        if check_move(w, from, dir).is_err() {
            return Ok(false);
        }
        let mut after = w.clone();
        let to = after.make_move(from, dir).unwrap();
        prop_assert_eq!(check_move(&after, to, dir.reverse()), Ok(()));
        let mut back = after.clone();
        back.make_move(to, dir.reverse()).unwrap();
        prop_assert_eq!(&back, w);
        Ok(true)
    });
}

#[test]
fn a_move_that_passes_connectivity_leaves_the_robot_connected() {
    check_on_legal_moves(|w, from, dir| {
        if check_move(w, from, dir).is_err() {
            return Ok(false);
        }
        let mut after = w.clone();
        after.make_move(from, dir).unwrap();
        prop_assert!(
            after.is_connected(),
            "{:?} {} left the robot cut",
            from,
            dir
        );
        Ok(true)
    });
}

/// A connected robot of up to `max` modules grown in a `side` × `side` box,
/// obstacles in up to a fifth of the box's cells, a floor or not: large
/// enough that a module's window often misses part of the robot.
fn large_robot(side: i32, max: usize) -> impl Strategy<Value = World> {
    (
        any::<bool>(),
        proptest::collection::vec((any::<prop::sample::Index>(), 0usize..4), 1..max),
        proptest::collection::vec(0..side * side, 0..(side * side / 5) as usize),
    )
        .prop_map(move |(floor, growth, obstacle_cells)| {
            let inside = |p: Pos| (0..side).contains(&p.x) && (0..side).contains(&p.y);
            let mut modules = vec![Pos::new(side / 2, 0)];
            for (from, dir) in growth {
                let p = modules[from.index(modules.len())].edge_neighbours()[dir];
                if inside(p) && !modules.contains(&p) {
                    modules.push(p);
                }
            }
            let obstacles: std::collections::BTreeSet<Pos> = obstacle_cells
                .into_iter()
                .map(|i| Pos::new(i % side, i / side))
                .filter(|p| !modules.contains(p))
                .collect();
            World::new(floor, modules, obstacles).expect("disjoint by construction")
        })
}

proptest! {
    /// The runtime's guard is `lrc check`'s criterion: on every window and
    /// every locally legal move, it lets the move through exactly when the
    /// petgraph search finds no hazard.
    #[test]
    fn the_guard_is_the_hazard_criterion(cells in proptest::collection::vec(cell(), 25)) {
        let key = WindowKey::from_fn(|c, r| cells[5 * c + r]);
        for dir in &Label::ALL[1..] {
            let guarded = lrc::runtime::guard(key, *dir);
            prop_assert!(guarded == *dir || guarded == Label::Stay);
            let cell = |dx: i32, dy: i32| key.at(dx, dy).unwrap_or(Cell::Empty);
            if lrc::lattice::check_local(cell, *dir).is_ok() {
                prop_assert_eq!(
                    guarded == *dir,
                    lrc::check::hazard(key, *dir).is_none(),
                    "{}\n{}", dir, key
                );
            }
        }
        prop_assert_eq!(lrc::runtime::guard(key, Label::Stay), Label::Stay);
    }
}

/// No decision of a guarded table disconnects the robot: tables that send
/// every module the same way (each of the eight directions) decide on
/// every module of random robots among obstacles, with and without a
/// floor, and no move they let through cuts the robot. The same tables
/// unguarded cut some robots, so the law is tested, not assumed.
#[test]
fn no_decision_of_a_guarded_table_disconnects_the_robot() {
    use lrc::lattice::Illegal;
    use lrc::rules::{Header, Pattern, Rule, Table, UNGUARDED};
    use lrc::runtime::Controller;
    let tables = |guarded: bool| -> Vec<lrc::rules::TableController> {
        Label::ALL[1..]
            .iter()
            .map(|&dir| {
                let mut header = Header::new("everyone");
                if !guarded {
                    header = header.with_meta(UNGUARDED, "for the test");
                }
                let rule = Rule::new("all", Pattern::ANY, dir);
                Table::new(header, vec![rule]).unwrap().controller()
            })
            .collect()
    };
    let (guarded, unguarded) = (tables(true), tables(false));
    let cut_unguarded = std::cell::Cell::new(0usize);
    let moved_guarded = std::cell::Cell::new(0usize);
    for (side, max) in [(6, 12), (12, 60)] {
        let mut runner = TestRunner::new(Config::with_cases(256));
        runner
            .run(&large_robot(side, max), |w| {
                for &p in w.modules() {
                    let key = w.window(p);
                    for (g, u) in guarded.iter().zip(&unguarded) {
                        let dir = g.decide(key);
                        if dir != Label::Stay {
                            let verdict = check_move(&w, p, dir);
                            prop_assert_ne!(
                                verdict,
                                Err(Illegal::Disconnects),
                                "{:?} {} cut the robot\n{}",
                                p,
                                dir,
                                key
                            );
                            if verdict.is_ok() {
                                moved_guarded.set(moved_guarded.get() + 1);
                            }
                        }
                        let dir = u.decide(key);
                        if check_move(&w, p, dir) == Err(Illegal::Disconnects) {
                            cut_unguarded.set(cut_unguarded.get() + 1);
                        }
                    }
                }
                Ok(())
            })
            .unwrap();
    }
    assert!(
        moved_guarded.get() > 1000,
        "{} guarded moves",
        moved_guarded.get()
    );
    assert!(
        cut_unguarded.get() > 100,
        "{} unguarded cuts",
        cut_unguarded.get()
    );
}
