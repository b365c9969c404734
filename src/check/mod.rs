//! Checks of a rule table: rules that can never fire, rules whose patterns
//! overlap with another action, and disconnection hazards.
//!
//! A key design decision is what a hazard means. Connectivity is global, so
//! no window can prove that a move disconnects the robot; it can prove the
//! opposite. When the mover's edge neighbours are joined to each other by a
//! path of modules inside the window that avoids the mover (a graph search
//! over the window's module cells, with petgraph), the rest of the robot
//! stays one group after the move, whatever lies outside. A window where the
//! table fires a locally legal move and no such path exists is a *hazard*:
//! the move may disconnect the robot, and only the world outside the window
//! decides. The checker examines the windows it is given (those modules
//! read in episodes of the table), so its verdicts are about reached
//! situations, not all 3^24 windows.

use std::collections::{BTreeMap, BTreeSet};

use petgraph::algo::has_path_connecting;
use petgraph::graphmap::UnGraphMap;

use crate::lattice::check_local;
use crate::rules::Table;
use crate::runtime::{Cell, Controller, Label, WindowKey};

/// What the checker found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CheckReport {
    /// The rules' names, in table order.
    pub names: Vec<String>,
    /// `(rule, earlier)`: every window the rule matches is matched by the
    /// earlier rule first, so the rule never fires.
    pub shadowed: Vec<(usize, usize)>,
    /// `(first, second)`: the patterns overlap and the actions differ; where
    /// both match, the first wins.
    pub conflicts: Vec<(usize, usize)>,
    /// Per rule, the hazard windows where it fires.
    pub hazards: BTreeMap<usize, Vec<WindowKey>>,
    /// How many windows were examined.
    pub windows: usize,
}

impl CheckReport {
    /// Whether the table is free of dead rules and hazards (conflicts are
    /// resolved by the combining rule and are only reported).
    pub fn is_clean(&self) -> bool {
        self.shadowed.is_empty() && self.hazards.is_empty()
    }

    /// The report as text, drawing at most `max_drawn` hazard windows per
    /// rule.
    pub fn to_text(&self, max_drawn: usize) -> String {
        let mut out = format!(
            "{} rules, {} windows examined\nshadowed rules: {}\noverlapping rules with other actions: {}\nhazard windows: {}\n",
            self.names.len(),
            self.windows,
            self.shadowed.len(),
            self.conflicts.len(),
            self.hazards.values().map(Vec::len).sum::<usize>()
        );
        for &(rule, by) in &self.shadowed {
            out.push_str(&format!(
                "  {} never fires: {} matches first\n",
                self.names[rule], self.names[by]
            ));
        }
        for (&rule, keys) in &self.hazards {
            out.push_str(&format!(
                "\nrule {}: {} windows where its move may disconnect the robot\n",
                self.names[rule],
                keys.len()
            ));
            let drawn: Vec<_> = keys.iter().take(max_drawn).map(|k| k.to_string()).collect();
            if !drawn.is_empty() {
                out.push_str(&side_by_side(&drawn));
            }
        }
        out
    }
}

fn side_by_side(pictures: &[String]) -> String {
    let mut out = String::new();
    for row in 0..5 {
        let parts: Vec<&str> = pictures
            .iter()
            .map(|p| p.lines().nth(row).unwrap_or(""))
            .collect();
        out.push_str(&parts.join("   "));
        out.push('\n');
    }
    out
}

/// Checks `table` on `windows`.
pub fn check(table: &Table, windows: &BTreeSet<WindowKey>) -> CheckReport {
    let rules = table.rules();
    let compiled = table.compile();
    let mut shadowed = Vec::new();
    let mut conflicts = Vec::new();
    for j in 0..rules.len() {
        let (mj, vj) = (compiled[j].mask, compiled[j].value);
        // The first earlier rule whose constraints are a subset of j's.
        if let Some(i) = (0..j).find(|&i| {
            let (mi, vi) = (compiled[i].mask, compiled[i].value);
            mi & !mj == 0 && vj & mi == vi
        }) {
            shadowed.push((j, i));
        }
        for i in 0..j {
            if rules[i].action != rules[j].action && rules[i].pattern.overlaps(&rules[j].pattern) {
                conflicts.push((i, j));
            }
        }
    }
    let controller = table.controller();
    let mut hazards: BTreeMap<usize, Vec<WindowKey>> = BTreeMap::new();
    for &key in windows {
        let Some(rule) = controller.deciding_rule(key) else {
            continue;
        };
        let action = rules[rule].action;
        if action != Label::Stay && may_disconnect(key, action) {
            hazards.entry(rule).or_default().push(key);
        }
    }
    CheckReport {
        names: rules.iter().map(|r| r.name.clone()).collect(),
        shadowed,
        conflicts,
        hazards,
        windows: windows.len(),
    }
}

/// A controller made safe by the hazard criterion: it decides as `inner`
/// does, except that a move [`may_disconnect`] says the window cannot prove
/// safe becomes STAY (`lrc compile --safe`). Its moves never cut the robot
/// as far as any window can tell; the price is STAY where the move was
/// needed, which may leave the robot stuck.
pub struct Safe<C>(pub C);

impl<C: Controller> Controller for Safe<C> {
    fn decide(&self, key: WindowKey) -> Label {
        match self.0.decide(key) {
            Label::Stay => Label::Stay,
            dir if may_disconnect(key, dir) => Label::Stay,
            dir => dir,
        }
    }
}

/// Whether the centre's move `dir` is locally legal in `key` and the
/// window cannot show that the other modules stay connected.
pub fn may_disconnect(key: WindowKey, dir: Label) -> bool {
    let cell = |dx: i32, dy: i32| key.at(dx, dy).unwrap_or(Cell::Empty);
    if check_local(cell, dir).is_err() {
        return false; // blocked: nothing moves
    }
    let mut graph: UnGraphMap<(i32, i32), ()> = UnGraphMap::new();
    for dx in -2..=2 {
        for dy in -2..=2 {
            if (dx, dy) != (0, 0) && cell(dx, dy) == Cell::Module {
                graph.add_node((dx, dy));
                for (ex, ey) in [(dx - 1, dy), (dx, dy - 1)] {
                    if graph.contains_node((ex, ey)) {
                        graph.add_edge((dx, dy), (ex, ey), ());
                    }
                }
            }
        }
    }
    let neighbours: Vec<(i32, i32)> = [(0, 1), (1, 0), (0, -1), (-1, 0)]
        .into_iter()
        .filter(|&(dx, dy)| cell(dx, dy) == Cell::Module)
        .collect();
    neighbours
        .windows(2)
        .any(|w| !has_path_connecting(&graph, w[0], w[1], None))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(rows: [&str; 5]) -> WindowKey {
        WindowKey::from_fn(|c, r| match rows[r].as_bytes()[c] {
            b'o' | b'@' => Cell::Module,
            b'#' => Cell::Obstacle,
            _ => Cell::Empty,
        })
    }

    #[test]
    fn a_bridge_module_is_a_hazard_and_a_tread_is_not() {
        // The mover is the only link between its west and east halves.
        let bridge_ne = key([".....", ".....", "oo@o.", "oo.oo", "#####"]);
        assert!(
            may_disconnect(bridge_ne, Label::NE),
            "W and E neighbours are joined only through the mover"
        );
        // A module on top of a row moving east: its W and S neighbours are
        // joined through the south-west cell.
        let tread = key([".....", ".....", ".o@..", "oooo.", "#####"]);
        assert!(!may_disconnect(tread, Label::E));
        // A blocked move is never a hazard.
        assert!(!may_disconnect(tread, Label::W));
    }

    #[test]
    fn the_safe_controller_stays_where_the_move_may_cut() {
        let bridge = key([".....", ".....", "oo@o.", "oo.oo", "#####"]);
        let tread = key([".....", ".....", ".o@..", "oooo.", "#####"]);
        let ne = Safe(crate::runtime::FnController(|_| Label::NE));
        assert_eq!(ne.decide(bridge), Label::Stay);
        let e = Safe(crate::runtime::FnController(|_| Label::E));
        assert_eq!(e.decide(tread), Label::E);
        // A blocked move is kept: it moves nothing, so it cuts nothing.
        let w = Safe(crate::runtime::FnController(|_| Label::W));
        assert_eq!(w.decide(tread), Label::W);
    }

    #[test]
    fn a_rule_under_a_more_general_earlier_one_is_shadowed() {
        let text =
            "lrc-rules 1\nname \"t\"\nwindow 5x5\ncombine first match wins, no match: STAY\n\n\
            rule general -> E\n  ? ? ? ? ?\n  ? ? ? ? ?\n  ? ? @ . ?\n  ? ? o o ?\n  ? ? ? ? ?\n\n\
            rule special -> N\n  ? ? ? ? ?\n  ? ? . o ?\n  ? ? @ . ?\n  ? ? o o ?\n  ? ? ? ? ?\n";
        let table = crate::rules::parse(&crate::Source::new("t.lr", text)).expect("parses");
        let report = check(&table, &BTreeSet::new());
        assert_eq!(report.shadowed, vec![(1, 0)]);
        assert_eq!(report.conflicts, vec![(0, 1)]);
        assert!(!report.is_clean());
    }
}
