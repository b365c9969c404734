//! `lrc verify` past 18 modules: the 256-bit configurations and keys search
//! what the 128-bit ones search, and robots of 19 to 28 modules are searched
//! level by level as a plain breadth-first search over `tests/it/plain.rs`
//! counts them.

use crate::common;
use crate::verify::{plain_levels, plain_of, table};
use lrc::lattice::World;
use lrc::sim::Start;
use lrc::verify::{self, Bounds, Decisions, Explored, U256};

fn level_sizes<B: verify::Cells>(ex: &Explored<B>) -> Vec<usize> {
    let mut ends: Vec<usize> = ex.levels.iter().skip(1).map(|&l| l as usize).collect();
    ends.push(ex.states.len());
    ex.levels
        .iter()
        .zip(ends)
        .map(|(&a, b)| b - a as usize)
        .collect()
}

/// Both widths give the same graph: states (as configurations), parents,
/// edges, levels, success states and disconnections, on the tables and a
/// world with obstacles.
#[test]
fn wide_keys_search_what_narrow_keys_search() {
    let obstacles = World::new(
        true,
        (0..3).flat_map(|x| (0..2).map(move |y| lrc::lattice::Pos::new(x, y))),
        [lrc::lattice::Pos::new(5, 0), lrc::lattice::Pos::new(4, 3)],
    )
    .unwrap();
    for name in [
        "rules/eastward.lr",
        "rules/demos.lr",
        "tests/verify/disconnection.lr",
    ] {
        let c = table(name);
        for world in [
            World::rectangle(2, 4),
            World::rectangle(3, 3),
            obstacles.clone(),
        ] {
            let d = Decisions::new(&c);
            let narrow = verify::explore(&world, &d, 5, usize::MAX, |_| {}).unwrap();
            let wide =
                verify::explore_as::<U256>(&world, &d, 5, Bounds::states(usize::MAX), |_| {})
                    .unwrap();
            assert!(narrow.complete() && wide.complete());
            assert_eq!(narrow.states.len(), wide.states.len(), "{name}");
            for i in 0..narrow.states.len() as u32 {
                assert!(narrow.config(i).positions().eq(wide.config(i).positions()));
            }
            assert_eq!(narrow.parent, wide.parent);
            assert_eq!(narrow.offsets, wide.offsets);
            assert_eq!(narrow.targets, wide.targets);
            assert_eq!(narrow.levels, wide.levels);
            assert_eq!(narrow.success, wide.success);
            assert_eq!(narrow.disconnections, wide.disconnections);
        }
    }
}

/// Robots of 20, 24 and 25 modules (2×10, 2×12, 5×5) and 19 (an L): the
/// bounded search's levels up to one past the proved depth hold what the
/// plain search finds there.
#[test]
fn robots_past_18_modules_count_what_the_plain_search_counts() {
    let c = table("rules/demos.lr");
    let mut ell: Vec<lrc::lattice::Pos> = (0..10).map(|x| lrc::lattice::Pos::new(x, 0)).collect();
    ell.extend((1..10).map(|y| lrc::lattice::Pos::new(0, y)));
    let ell = World::new(true, ell, []).unwrap();
    for world in [
        World::rectangle(2, 10),
        World::rectangle(2, 12),
        World::rectangle(5, 5),
        ell,
    ] {
        let d = Decisions::new(&c);
        let ex = verify::explore_as::<U256>(&world, &d, 5, Bounds::states(3000), |_| {}).unwrap();
        let proved = ex.proved_depth().expect("the start was expanded");
        assert!(proved >= 3, "{proved}");
        let ours = level_sizes(&ex);
        let plain = plain_levels(&c, &plain_of(&world), proved + 2);
        assert_eq!(
            ours[..proved + 2],
            plain[..],
            "{} modules",
            world.modules().len()
        );
        // The narrow search refuses what it cannot hold.
        assert!(verify::explore(&world, &d, 5, 10, |_| {}).is_err());
    }
}

/// Starts of up to 28 modules are accepted, reported like any other (bytes
/// per state included); 29 are not, and the message names the limit.
#[test]
fn the_command_takes_starts_up_to_28_modules() {
    let (code, stdout, stderr) = common::lrc(&[
        "verify",
        "rules/demos.lr",
        "--rect",
        "4x7",
        "--max-states",
        "2000",
        "--show",
        "0",
    ]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stdout.contains("4x7         28"), "{stdout}");
    assert!(stdout.contains("bytes per state"), "{stdout}");
    let report = verify::verify(
        &table("rules/demos.lr"),
        &[Start::rectangle(5, 5)],
        &verify::VerifySettings::builder()
            .max_states(2000)
            .build()
            .unwrap(),
        &lrc::progress::Silent,
    )
    .unwrap();
    let s = &report.starts[0];
    assert!(s.bound_hit && s.proved_depth.is_some() && s.modules == 25);
    let (code, _, stderr) = common::lrc(&["verify", "rules/demos.lr", "--rect", "1x29"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("29 modules: lrc verify handles at most 28"),
        "{stderr}"
    );
}
