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
