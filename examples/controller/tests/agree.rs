//! Generated code decides exactly as lrc's interpreter (`TableController`,
//! first match wins, no match STAY): on every window the episodes of
//! 2..8 × 2..8 meet under both schedulers, and on random valid keys
//! (proptest, 128 × 1000 per table: uniform windows, and windows drawn to
//! match a chosen rule so that every rule and its order are exercised),
//! for both linked tables, both shapes, and the tables with no rule, one
//! rule and overlapping rules; the small tables in the default shape (the
//! chain) and the two gaits in both shapes (the tree unbounded and at most
//! three cells deep), and every table in `rules/` and the small tables in
//! the lookup shape, and every table whose automaton fits (all but
//! `rules/demos.lr`) as an automaton, and every table in the sliced shape,
//! whose `decide_many` (Rust and C) is run on batches of several sizes; the
//! generated C (the chain, the lookup and the packed string of every table
//! in `rules/`, and the automaton of the two hand gaits) on the episode
//! windows.

mod common;

use std::collections::BTreeSet;

use lrc::rules::{Table, TableController};
use lrc::runtime::{Cell, Controller, Label, WindowKey};
use lrc_example_controller::{demos, eastward};
use proptest::prelude::*;

mod eastward_tree {
    include!(concat!(env!("OUT_DIR"), "/eastward_tree.rs"));
}
mod demos_tree {
    include!(concat!(env!("OUT_DIR"), "/demos_tree.rs"));
}
mod eastward_tree3 {
    include!(concat!(env!("OUT_DIR"), "/eastward_tree3.rs"));
}
mod demos_tree3 {
    include!(concat!(env!("OUT_DIR"), "/demos_tree3.rs"));
}
mod obstacles {
    include!(concat!(env!("OUT_DIR"), "/eastward_obstacles.rs"));
}
mod eastward_lookup {
    include!(concat!(env!("OUT_DIR"), "/eastward_lookup.rs"));
}
mod demos_lookup {
    include!(concat!(env!("OUT_DIR"), "/demos_lookup.rs"));
}
mod obstacles_lookup {
    include!(concat!(env!("OUT_DIR"), "/eastward_obstacles_lookup.rs"));
}
mod no_rules_lookup {
    include!(concat!(env!("OUT_DIR"), "/no_rules_lookup.rs"));
}
mod one_rule_lookup {
    include!(concat!(env!("OUT_DIR"), "/one_rule_lookup.rs"));
}
mod overlapping_lookup {
    include!(concat!(env!("OUT_DIR"), "/overlapping_lookup.rs"));
}
mod no_rules {
    include!(concat!(env!("OUT_DIR"), "/no_rules.rs"));
}
mod eastward_automaton {
    include!(concat!(env!("OUT_DIR"), "/eastward_automaton.rs"));
}
mod obstacles_automaton {
    include!(concat!(env!("OUT_DIR"), "/eastward_obstacles_automaton.rs"));
}
mod no_rules_automaton {
    include!(concat!(env!("OUT_DIR"), "/no_rules_automaton.rs"));
}
mod one_rule_automaton {
    include!(concat!(env!("OUT_DIR"), "/one_rule_automaton.rs"));
}
mod overlapping_automaton {
    include!(concat!(env!("OUT_DIR"), "/overlapping_automaton.rs"));
}
mod eastward_sliced {
    include!(concat!(env!("OUT_DIR"), "/eastward_sliced.rs"));
}
mod demos_sliced {
    include!(concat!(env!("OUT_DIR"), "/demos_sliced.rs"));
}
mod obstacles_sliced {
    include!(concat!(env!("OUT_DIR"), "/eastward_obstacles_sliced.rs"));
}
mod no_rules_sliced {
    include!(concat!(env!("OUT_DIR"), "/no_rules_sliced.rs"));
}
mod one_rule_sliced {
    include!(concat!(env!("OUT_DIR"), "/one_rule_sliced.rs"));
}
mod overlapping_sliced {
    include!(concat!(env!("OUT_DIR"), "/overlapping_sliced.rs"));
}
mod one_rule {
    include!(concat!(env!("OUT_DIR"), "/one_rule.rs"));
}
mod overlapping {
    include!(concat!(env!("OUT_DIR"), "/overlapping.rs"));
}

/// A generated module: its `decide`, and its `Rules` as a `Controller`.
type Linked = (
    &'static str,
    fn(WindowKey) -> Label,
    &'static dyn Controller,
);

/// Each generated table with the path of its `.lr` file.
fn linked() -> Vec<Linked> {
    vec![
        ("rules/eastward.lr", eastward::decide, &eastward::Rules),
        (
            "rules/eastward.lr",
            eastward_tree::decide,
            &eastward_tree::Rules,
        ),
        ("rules/demos.lr", demos::decide, &demos::Rules),
        ("rules/demos.lr", demos_tree::decide, &demos_tree::Rules),
        (
            "rules/eastward.lr",
            eastward_tree3::decide,
            &eastward_tree3::Rules,
        ),
        ("rules/demos.lr", demos_tree3::decide, &demos_tree3::Rules),
        (
            "examples/controller/tests/tables/no_rules.lr",
            no_rules::decide,
            &no_rules::Rules,
        ),
        (
            "examples/controller/tests/tables/one_rule.lr",
            one_rule::decide,
            &one_rule::Rules,
        ),
        (
            "examples/controller/tests/tables/overlapping.lr",
            overlapping::decide,
            &overlapping::Rules,
        ),
        (
            "rules/eastward-obstacles.lr",
            obstacles::decide,
            &obstacles::Rules,
        ),
        (
            "rules/eastward.lr",
            eastward_lookup::decide,
            &eastward_lookup::Rules,
        ),
        ("rules/demos.lr", demos_lookup::decide, &demos_lookup::Rules),
        (
            "rules/eastward-obstacles.lr",
            obstacles_lookup::decide,
            &obstacles_lookup::Rules,
        ),
        (
            "examples/controller/tests/tables/no_rules.lr",
            no_rules_lookup::decide,
            &no_rules_lookup::Rules,
        ),
        (
            "examples/controller/tests/tables/one_rule.lr",
            one_rule_lookup::decide,
            &one_rule_lookup::Rules,
        ),
        (
            "examples/controller/tests/tables/overlapping.lr",
            overlapping_lookup::decide,
            &overlapping_lookup::Rules,
        ),
        (
            "rules/eastward.lr",
            eastward_automaton::decide,
            &eastward_automaton::Rules,
        ),
        (
            "rules/eastward-obstacles.lr",
            obstacles_automaton::decide,
            &obstacles_automaton::Rules,
        ),
        (
            "examples/controller/tests/tables/no_rules.lr",
            no_rules_automaton::decide,
            &no_rules_automaton::Rules,
        ),
        (
            "examples/controller/tests/tables/one_rule.lr",
            one_rule_automaton::decide,
            &one_rule_automaton::Rules,
        ),
        (
            "examples/controller/tests/tables/overlapping.lr",
            overlapping_automaton::decide,
            &overlapping_automaton::Rules,
        ),
        (
            "rules/eastward.lr",
            eastward_sliced::decide,
            &eastward_sliced::Rules,
        ),
        ("rules/demos.lr", demos_sliced::decide, &demos_sliced::Rules),
        (
            "rules/eastward-obstacles.lr",
            obstacles_sliced::decide,
            &obstacles_sliced::Rules,
        ),
        (
            "examples/controller/tests/tables/no_rules.lr",
            no_rules_sliced::decide,
            &no_rules_sliced::Rules,
        ),
        (
            "examples/controller/tests/tables/one_rule.lr",
            one_rule_sliced::decide,
            &one_rule_sliced::Rules,
        ),
        (
            "examples/controller/tests/tables/overlapping.lr",
            overlapping_sliced::decide,
            &overlapping_sliced::Rules,
        ),
    ]
}

/// A batch decision: `out[j]` for `keys[j]`.
type Many = fn(&[WindowKey], &mut [Label]);

/// Each generated `decide_many` (the sliced shape, Rust and C) with the
/// path of its `.lr` file.
fn batched() -> Vec<(&'static str, Many)> {
    use lrc_example_c_controller as c;
    vec![
        ("rules/eastward.lr", eastward_sliced::decide_many),
        ("rules/demos.lr", demos_sliced::decide_many),
        ("rules/eastward-obstacles.lr", obstacles_sliced::decide_many),
        (
            "examples/controller/tests/tables/no_rules.lr",
            no_rules_sliced::decide_many,
        ),
        (
            "examples/controller/tests/tables/one_rule.lr",
            one_rule_sliced::decide_many,
        ),
        (
            "examples/controller/tests/tables/overlapping.lr",
            overlapping_sliced::decide_many,
        ),
        ("rules/eastward.lr", c::eastward_sliced_many),
        ("rules/demos.lr", c::demos_sliced_many),
        ("rules/eastward-obstacles.lr", c::obstacles_sliced_many),
    ]
}

/// `keys` decided by `many` in batches of 1, 63, 64, 65, 255, 256, 257
/// keys and then the rest, each label the interpreter's.
fn check_many(
    many: Many,
    interpreted: &TableController,
    keys: &[WindowKey],
    path: &str,
) -> Result<(), TestCaseError> {
    let mut out = vec![Label::NW; keys.len()];
    let mut done = 0;
    for size in [1, 63, 64, 65, 255, 256, 257, usize::MAX] {
        let size = size.min(keys.len() - done);
        many(&keys[done..done + size], &mut out[done..done + size]);
        done += size;
    }
    for (&key, &got) in keys.iter().zip(&out) {
        prop_assert_eq!(got, interpreted.decide(key), "{}:\n{}", path, key);
    }
    Ok(())
}

#[test]
fn batches_agree_on_every_episode_window() {
    let mut gait_windows = BTreeSet::new();
    for path in ["rules/eastward.lr", "rules/demos.lr"] {
        gait_windows.extend(common::episode_windows(&common::interpreted(path).1));
    }
    for (path, many) in batched() {
        let (_, interpreted) = common::interpreted(path);
        let keys: Vec<WindowKey> = common::episode_windows(&interpreted)
            .into_iter()
            .chain(gait_windows.iter().copied())
            .collect();
        check_many(many, &interpreted, &keys, path).unwrap();
        // An empty batch writes nothing.
        many(&[], &mut []);
    }
}

#[test]
fn generated_code_agrees_on_every_episode_window() {
    // The small tables barely move, so they are also checked on the
    // windows the two gaits' episodes meet.
    let mut gait_windows = BTreeSet::new();
    for path in ["rules/eastward.lr", "rules/demos.lr"] {
        gait_windows.extend(common::episode_windows(&common::interpreted(path).1));
    }
    assert!(
        gait_windows.len() > 1000,
        "{} gait windows",
        gait_windows.len()
    );
    for (path, decide, rules) in linked() {
        let (_, interpreted) = common::interpreted(path);
        let own = common::episode_windows(&interpreted);
        assert!(!own.is_empty(), "{path}: its episodes meet no window");
        let mut moves = 0;
        for &key in own.iter().chain(&gait_windows) {
            let want = interpreted.decide(key);
            assert_eq!(decide(key), want, "{path}:\n{key}");
            assert_eq!(rules.decide(key), want, "{path} as a Controller:\n{key}");
            moves += usize::from(want != Label::Stay);
        }
        if !path.ends_with("no_rules.lr") {
            assert!(moves > 0, "{path}: every window stays");
        }
    }
}

fn cell_of(v: u8) -> Cell {
    match v {
        0 => Cell::Empty,
        1 => Cell::Module,
        _ => Cell::Obstacle,
    }
}

/// A valid key: every cell uniform over empty, module, obstacle.
fn uniform_key() -> impl Strategy<Value = WindowKey> {
    proptest::collection::vec(0u8..3, 25)
        .prop_map(|cells| WindowKey::from_fn(|c, r| cell_of(cells[5 * c + r])))
}

/// A valid key that rule `rule % rules` of `table` matches: its
/// constrained cells get a value the pattern admits (`seed` picks which),
/// the others are uniform.
fn witness(table: &Table, rule: usize, cells: &[u8]) -> WindowKey {
    let Some(rule) = table.rules().get(rule % table.rules().len().max(1)) else {
        return WindowKey::from_fn(|c, r| cell_of(cells[5 * c + r]));
    };
    WindowKey::from_fn(|c, r| {
        let drawn = cell_of(cells[5 * c + r]);
        match rule.pattern.get(c, r) {
            Some(p) if !p.admits(drawn) => [Cell::Empty, Cell::Module, Cell::Obstacle]
                .into_iter()
                .find(|&x| p.admits(x))
                .expect("every cell pattern admits a cell"),
            _ => drawn,
        }
    })
}

fn check_batch(
    decide: fn(WindowKey) -> Label,
    interpreted: &TableController,
    keys: &[WindowKey],
    path: &str,
) -> Result<(), TestCaseError> {
    for &key in keys {
        prop_assert_eq!(decide(key), interpreted.decide(key), "{}:\n{}", path, key);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn generated_code_agrees_on_random_keys(
        uniform in proptest::collection::vec(uniform_key(), 500),
        drawn in proptest::collection::vec((0usize..1000, proptest::collection::vec(0u8..3, 25)), 500),
    ) {
        for (path, decide, _) in linked() {
            let (table, interpreted) = common::interpreted(path);
            let witnesses: Vec<WindowKey> =
                drawn.iter().map(|(rule, cells)| witness(&table, *rule, cells)).collect();
            check_batch(decide, &interpreted, &uniform, path)?;
            check_batch(decide, &interpreted, &witnesses, path)?;
        }
        for (path, many) in batched() {
            let (table, interpreted) = common::interpreted(path);
            let witnesses: Vec<WindowKey> =
                drawn.iter().map(|(rule, cells)| witness(&table, *rule, cells)).collect();
            check_many(many, &interpreted, &uniform, path)?;
            check_many(many, &interpreted, &witnesses, path)?;
        }
    }
}

#[test]
fn the_small_tables_decide_as_written() {
    let north = WindowKey::offset_index(0, 1).unwrap();
    let east = WindowKey::offset_index(1, 0).unwrap();
    let west = WindowKey::offset_index(-1, 0).unwrap();
    let full = WindowKey::from_fn(|_, _| Cell::Module);
    // No rules: everything stays.
    assert_eq!(no_rules::decide(WindowKey::LONE), Label::Stay);
    assert_eq!(no_rules::decide(full), Label::Stay);
    // One rule: east onto the row below.
    let on_row = WindowKey::LONE
        .with_cell(WindowKey::offset_index(0, -1).unwrap(), Cell::Module)
        .with_cell(WindowKey::offset_index(1, -1).unwrap(), Cell::Module);
    assert_eq!(one_rule::decide(on_row), Label::E);
    assert_eq!(one_rule::decide(WindowKey::LONE), Label::Stay);
    // Overlapping: the first match wins, the catch-all shadows the last.
    let free = full
        .with_cell(north, Cell::Empty)
        .with_cell(east, Cell::Empty);
    assert_eq!(
        overlapping::decide(free),
        Label::N,
        "north_free comes first"
    );
    let east_only = free.with_cell(north, Cell::Obstacle);
    assert_eq!(overlapping::decide(east_only), Label::E);
    let west_only = full.with_cell(west, Cell::Empty);
    assert_eq!(
        overlapping::decide(west_only),
        Label::S,
        "anything shadows never"
    );
    assert_eq!(overlapping::decide(WindowKey::LONE), Label::N);
}

#[test]
fn the_generated_c_linked_into_rust_agrees_on_every_episode_window() {
    // `examples/c-controller`'s C (the cc crate); tests/emit_c.rs checks
    // the same C through the host's cc on 100,000-window probes.
    use lrc_example_c_controller as c;
    type Decide = fn(WindowKey) -> Label;
    let linked: [(&str, Decide); 11] = [
        ("rules/eastward.lr", c::eastward),
        ("rules/eastward.lr", c::eastward_lookup),
        ("rules/eastward.lr", c::eastward_packed),
        ("rules/demos.lr", c::demos),
        ("rules/demos.lr", c::demos_lookup),
        ("rules/demos.lr", c::demos_packed),
        ("rules/eastward-obstacles.lr", c::obstacles),
        ("rules/eastward-obstacles.lr", c::obstacles_lookup),
        ("rules/eastward-obstacles.lr", c::obstacles_packed),
        ("rules/eastward.lr", c::eastward_automaton),
        ("rules/eastward-obstacles.lr", c::obstacles_automaton),
    ];
    for (path, decide) in linked {
        let (_, interpreted) = common::interpreted(path);
        let windows = common::episode_windows(&interpreted);
        assert!(!windows.is_empty());
        for key in windows {
            assert_eq!(decide(key), interpreted.decide(key), "{path}:\n{key}");
        }
    }
}
