//! Property tests of the lattice model's laws (`MODEL.md`).

use lrc::lattice::{check_move, Cell, Label, Pos, WindowKey, World};
use proptest::prelude::*;

/// A random world in a 6×6 box: each cell empty, module or obstacle; a floor
/// or not (with a floor, the box starts at y = 0).
fn world() -> impl Strategy<Value = World> {
    (any::<bool>(), proptest::collection::vec(0u8..6, 36)).prop_map(|(floor, cells)| {
        let mut modules = Vec::new();
        let mut obstacles = Vec::new();
        for (i, c) in cells.into_iter().enumerate() {
            let p = Pos::new((i % 6) as i32, (i / 6) as i32);
            match c {
                0..=2 => modules.push(p),
                3 => obstacles.push(p),
                _ => {}
            }
        }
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

    #[test]
    fn the_reverse_of_a_legal_move_is_legal_after_it(
        w in world(), pick in any::<prop::sample::Index>(), d in 1u8..9,
    ) {
        prop_assume!(!w.modules().is_empty());
        let from = **pick.get(&w.modules().iter().collect::<Vec<_>>());
        let dir = Label::from_index(d).unwrap();
        if check_move(&w, from, dir).is_ok() {
            let mut after = w.clone();
            let to = after.make_move(from, dir).unwrap();
            prop_assert_eq!(check_move(&after, to, dir.reverse()), Ok(()));
            let mut back = after.clone();
            back.make_move(to, dir.reverse()).unwrap();
            prop_assert_eq!(back, w);
        }
    }

    #[test]
    fn a_move_that_passes_connectivity_leaves_the_robot_connected(
        w in world(), pick in any::<prop::sample::Index>(), d in 1u8..9,
    ) {
        prop_assume!(!w.modules().is_empty());
        let from = **pick.get(&w.modules().iter().collect::<Vec<_>>());
        let dir = Label::from_index(d).unwrap();
        if check_move(&w, from, dir).is_ok() {
            let mut after = w.clone();
            after.make_move(from, dir).unwrap();
            prop_assert!(after.is_connected(), "{:?} {} left the robot cut", from, dir);
        }
    }
}
