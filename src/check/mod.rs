//! Checks of a rule table: rules that can never fire, rules whose patterns
//! overlap with another action, and disconnection hazards.
//!
//! A rule is dead when the rules before it together match every window it
//! matches, or when it asks for cells no window can hold (the complete test
//! of [`cover`], over every world and, separately, over worlds with a flat
//! floor and no obstacles, where a module under the floor's top row cannot
//! be).
//!
//! A key design decision is what a hazard means. Connectivity is global, so
//! no window can prove that a move disconnects the robot; it can prove the
//! opposite. When the mover's edge neighbours are joined to each other by a
//! path of modules inside the window that avoids the mover (a graph search
//! over the window's module cells, with petgraph), the rest of the robot
//! stays one group after the move, whatever lies outside. A window where the
//! table fires a locally legal move and no such path exists is a *hazard*:
//! the move may disconnect the robot, and only the world outside the window
//! decides. The window can also prove the opposite: when one neighbour's
//! group of modules inside the window touches no border cell, nothing
//! outside can join it to the rest, and if any other module is in view the
//! move disconnects the robot in every world: a *certain* hazard. The
//! checker examines the windows it is given (those modules read in episodes
//! of the table), so its hazards are about reached situations, not all
//! 3^24 windows; its dead rules are about every window.

mod cover;

pub use cover::{covered, Covered, Domain};
use crate::cube::Cube;
pub use crate::rules::counterexample;

use std::collections::{BTreeMap, BTreeSet};

use petgraph::algo::has_path_connecting;
use petgraph::graphmap::UnGraphMap;

use crate::lattice::check_local;
use crate::rules::Table;
use crate::runtime::{Cell, Label, WindowKey};

/// What the checker found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CheckReport {
    /// The rules' names, in table order.
    pub names: Vec<String>,
    /// Rules that never fire in any world: `(rule, earlier)`, the earlier
    /// rules that overlap it and together match every window it matches
    /// (empty: the rule asks for cells no window holds).
    pub shadowed: Vec<(usize, Vec<usize>)>,
    /// Rules that fire in some world but never on a flat floor without
    /// obstacles (rules for obstacle courses, or guards made redundant by
    /// the floor), with the earlier rules that cover them there.
    pub floor_dead: Vec<(usize, Vec<usize>)>,
    /// Rules whose coverage test ran out of its budget (neither proved
    /// dead nor alive).
    pub undecided: Vec<usize>,
    /// `(first, second)`: the patterns overlap and the actions differ; where
    /// both match, the first wins.
    pub conflicts: Vec<(usize, usize)>,
    /// The rules' actions, in table order.
    pub actions: Vec<Label>,
    /// How many rules are STAY.
    pub stays: usize,
    /// Per rule, the reached windows where it is the first match and its
    /// move may disconnect the robot, with how sure each is. In a guarded
    /// table the guard stays there instead.
    pub hazards: BTreeMap<usize, Vec<(WindowKey, Hazard)>>,
    /// How many windows were examined.
    pub windows: usize,
    /// Whether the table runs behind the runtime's guard (its header has no
    /// `meta unguarded`).
    pub guarded: bool,
    /// Rules whose pattern alone does not prove their move safe, over every
    /// window it matches: `(rule, window, fires)`, a window of the pattern
    /// where the move is locally legal and the window cannot prove the
    /// robot stays connected, and whether the rule is the first match
    /// there. In a guarded table the guard stays there; in an unguarded
    /// one the move may disconnect the robot.
    pub unproved: Vec<(usize, WindowKey, bool)>,
}

impl CheckReport {
    /// Whether the table is free of dead rules and every rule is proved
    /// guarded: by the runtime's guard, or (unguarded) by its own pattern,
    /// so that no reached window is a hazard either. Conflicts are resolved
    /// by the combining rule and are only reported.
    pub fn is_clean(&self) -> bool {
        self.shadowed.is_empty()
            && (self.guarded || (self.hazards.is_empty() && self.unproved.is_empty()))
    }

    /// Hazard windows that prove a disconnection.
    pub fn certain(&self) -> usize {
        self.hazards
            .values()
            .flatten()
            .filter(|(_, h)| *h == Hazard::Certain)
            .count()
    }

    /// The report as text, drawing at most `max_drawn` hazard windows per
    /// rule.
    pub fn to_text(&self, max_drawn: usize) -> String {
        let hazards = self.hazards.values().map(Vec::len).sum::<usize>();
        let mut out = String::new();
        if !self.guarded {
            out.push_str("warning: the table is unguarded (meta unguarded): its moves are executed even where the window cannot prove the robot stays connected\n");
        }
        out.push_str(&format!(
            "{} rules, {} windows examined\nshadowed rules: {}\noverlapping rules with other actions: {}\n",
            self.names.len(),
            self.windows,
            self.shadowed.len(),
            self.conflicts.len(),
        ));
        let moves = self.names.len() - self.stays;
        let proved = moves - self.unproved.len();
        if self.guarded {
            out.push_str(&format!(
                "guard: every rule proved guarded; {proved} of {moves} move rules by their own pattern, {} by the runtime's guard\n",
                self.unproved.len()
            ));
            out.push_str(&format!(
                "hazard windows: 0 (the guard stays in {} reached windows where a rule's move may disconnect the robot, {} certain)\n",
                hazards,
                self.certain()
            ));
        } else {
            out.push_str(&format!(
                "guard: none; {proved} of {moves} move rules proved guarded by their own pattern, {} can disconnect the robot\n",
                self.unproved.len()
            ));
            out.push_str(&format!(
                "hazard windows: {} ({} certain: a disconnection in every world)\n",
                hazards,
                self.certain()
            ));
        }
        let list = |rules: &[usize]| -> String {
            rules
                .iter()
                .map(|&i| self.names[i].as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        for (rule, by) in &self.shadowed {
            if by.is_empty() {
                out.push_str(&format!(
                    "  {} never fires: no window holds what it asks\n",
                    self.names[*rule]
                ));
            } else {
                out.push_str(&format!(
                    "  {} never fires: {} match every window it matches first\n",
                    self.names[*rule],
                    list(by)
                ));
            }
        }
        if !self.floor_dead.is_empty() {
            out.push_str(&format!(
                "never fire on a flat floor without obstacles (alive with obstacles): {}\n",
                list(&self.floor_dead.iter().map(|d| d.0).collect::<Vec<_>>())
            ));
        }
        if !self.undecided.is_empty() {
            out.push_str(&format!(
                "coverage undecided (search budget): {}\n",
                list(&self.undecided)
            ));
        }
        if !self.unproved.is_empty() {
            out.push_str(if self.guarded {
                "\nrules the guard protects (a window of each where its move, unguarded, may disconnect the robot):\n"
            } else {
                "\nrules that can disconnect the robot (a window of each where its move may):\n"
            });
            for chunk in self.unproved.chunks(4) {
                let names: Vec<String> = chunk
                    .iter()
                    .map(|(r, _, fires)| {
                        format!(
                            "{} -> {}{}",
                            self.names[*r],
                            self.actions[*r].name(),
                            if *fires { "" } else { " (*)" }
                        )
                    })
                    .collect();
                out.push_str(&format!("  {}\n", names.join(", ")));
                let drawn: Vec<String> = chunk.iter().map(|(_, k, _)| k.to_string()).collect();
                out.push_str(&side_by_side(&drawn));
            }
            if self.unproved.iter().any(|u| !u.2) {
                out.push_str("  (*) an earlier rule matches the window drawn; the pattern alone does not prove the move\n");
            }
        }
        for (&rule, keys) in &self.hazards {
            let certain = keys.iter().filter(|(_, h)| *h == Hazard::Certain).count();
            out.push_str(&format!(
                "\nrule {}: {} windows where its move may disconnect the robot, {} where it certainly does\n",
                self.names[rule],
                keys.len(),
                certain
            ));
            // Certain ones first.
            let mut sorted: Vec<&(WindowKey, Hazard)> = keys.iter().collect();
            sorted.sort_by_key(|(k, h)| (std::cmp::Reverse(*h), *k));
            let drawn: Vec<_> = sorted
                .iter()
                .take(max_drawn)
                .map(|(k, _)| k.to_string())
                .collect();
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
    let mut floor_dead = Vec::new();
    let mut undecided = Vec::new();
    let mut conflicts = Vec::new();
    let cubes: Vec<Option<Cube>> = compiled
        .iter()
        .map(|r| Cube::try_new(r.mask, r.value))
        .collect();
    for j in 0..rules.len() {
        for i in 0..j {
            if rules[i].action != rules[j].action && rules[i].pattern.overlaps(&rules[j].pattern) {
                conflicts.push((i, j));
            }
        }
        let Some(cube) = cubes[j] else {
            shadowed.push((j, Vec::new()));
            continue;
        };
        let earlier: Vec<(usize, Cube)> = (0..j)
            .filter_map(|i| cubes[i].and_then(|c| c.meet(cube).map(|_| (i, c))))
            .collect();
        let only: Vec<Cube> = earlier.iter().map(|e| e.1).collect();
        let by: Vec<usize> = earlier.iter().map(|e| e.0).collect();
        match covered(cube, &only, Domain::AnyWorld, COVER_BUDGET) {
            Covered::Yes => shadowed.push((j, by)),
            Covered::Unknown => undecided.push(j),
            Covered::No => {
                if covered(cube, &only, Domain::FlatFloor, COVER_BUDGET) == Covered::Yes {
                    floor_dead.push((j, by));
                }
            }
        }
    }
    let controller = table.controller();
    let mut hazards: BTreeMap<usize, Vec<(WindowKey, Hazard)>> = BTreeMap::new();
    for &key in windows {
        let Some(rule) = controller.deciding_rule(key) else {
            continue;
        };
        let action = rules[rule].action;
        if action == Label::Stay {
            continue;
        }
        if let Some(h) = hazard(key, action) {
            hazards.entry(rule).or_default().push((key, h));
        }
    }
    let unproved = compiled
        .iter()
        .enumerate()
        .filter_map(|(i, rule)| {
            let fires = |k: WindowKey| controller.deciding_rule(k) == Some(i);
            counterexample(rule, fires).map(|k| (i, k, fires(k)))
        })
        .collect();
    CheckReport {
        names: rules.iter().map(|r| r.name.clone()).collect(),
        actions: rules.iter().map(|r| r.action).collect(),
        stays: rules.iter().filter(|r| r.action == Label::Stay).count(),
        guarded: table.header().guarded(),
        unproved,
        shadowed,
        floor_dead,
        undecided,
        conflicts,
        hazards,
        windows: windows.len(),
    }
}

/// Whether the centre's move `dir` is locally legal in `key` and the
/// window cannot show that the other modules stay connected.
pub fn may_disconnect(key: WindowKey, dir: Label) -> bool {
    hazard(key, dir).is_some()
}

/// How sure a hazard is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Hazard {
    /// No path of modules inside the window joins the mover's edge
    /// neighbours without it: only the world outside can keep the robot
    /// connected.
    Possible,
    /// A neighbour's group inside the window reaches no border cell, so
    /// nothing outside can join it, and another module is outside it: the
    /// move disconnects the robot in every world where this window occurs.
    Certain,
}

/// The hazard of the centre's move `dir` in `key`, if any: `None` when the
/// move is blocked, or when a path inside the window proves the robot stays
/// connected.
pub fn hazard(key: WindowKey, dir: Label) -> Option<Hazard> {
    let cell = |dx: i32, dy: i32| key.at(dx, dy).unwrap_or(Cell::Empty);
    if check_local(cell, dir).is_err() {
        return None; // blocked: nothing moves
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
    let split = neighbours
        .windows(2)
        .any(|w| !has_path_connecting(&graph, w[0], w[1], None));
    if !split {
        return None;
    }
    let others = graph.node_count();
    let certain = neighbours.iter().any(|&n| {
        let mut group = Vec::new();
        let mut dfs = petgraph::visit::Dfs::new(&graph, n);
        while let Some(v) = dfs.next(&graph) {
            group.push(v);
        }
        let closed = group.iter().all(|&(x, y)| x.abs() < 2 && y.abs() < 2);
        closed && group.len() < others
    });
    Some(if certain {
        Hazard::Certain
    } else {
        Hazard::Possible
    })
}

/// Expansion nodes the dead-rule test may spend per rule.
const COVER_BUDGET: usize = 200_000;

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
    fn a_rule_under_a_more_general_earlier_one_is_shadowed() {
        let text =
            "lrc-rules 1\nname \"t\"\nwindow 5x5\ncombine first match wins, no match: STAY\n\n\
            rule general -> E\n  ? ? ? ? ?\n  ? ? ? ? ?\n  ? ? @ . ?\n  ? ? o o ?\n  ? ? ? ? ?\n\n\
            rule special -> N\n  ? ? ? ? ?\n  ? ? . o ?\n  ? ? @ . ?\n  ? ? o o ?\n  ? ? ? ? ?\n";
        let table = crate::rules::parse(&crate::Source::new("t.lr", text)).expect("parses");
        let report = check(&table, &BTreeSet::new());
        assert_eq!(report.shadowed, vec![(1, vec![0])]);
        assert_eq!(report.conflicts, vec![(0, 1)]);
        assert!(!report.is_clean());
    }

    fn table(rules: &[(&str, &str, [&str; 5])]) -> Table {
        let mut text =
            "lrc-rules 1\nname \"t\"\nwindow 5x5\ncombine first match wins, no match: STAY\n"
                .to_string();
        for (name, action, rows) in rules {
            text.push_str(&format!("\nrule {name} -> {action}\n"));
            for row in rows {
                let spaced: Vec<String> = row.chars().map(String::from).collect();
                text.push_str(&format!("  {}\n", spaced.join(" ")));
            }
        }
        crate::rules::parse(&crate::Source::new("t.lr", text)).expect("parses")
    }

    #[test]
    fn a_rule_covered_by_several_earlier_ones_together_is_dead() {
        // E neighbour a module, or not a module: every window. Neither
        // earlier rule alone covers the third.
        let t = table(&[
            (
                "east_module",
                "E",
                ["?????", "?????", "??@o?", "?????", "?????"],
            ),
            (
                "east_other",
                "N",
                ["?????", "?????", "??@x?", "?????", "?????"],
            ),
            (
                "north_empty",
                "S",
                ["?????", "??.??", "??@??", "?????", "?????"],
            ),
        ]);
        let report = check(&t, &BTreeSet::new());
        assert_eq!(report.shadowed, vec![(2, vec![0, 1])]);
        // Without the second rule the third fires where E is empty.
        let t = table(&[
            (
                "east_module",
                "E",
                ["?????", "?????", "??@o?", "?????", "?????"],
            ),
            (
                "north_empty",
                "S",
                ["?????", "??.??", "??@??", "?????", "?????"],
            ),
        ]);
        assert!(check(&t, &BTreeSet::new()).shadowed.is_empty());
    }

    #[test]
    fn a_module_under_the_floor_row_is_dead_on_a_flat_floor_only() {
        // A full row of obstacles under the centre with a module below it:
        // an obstacle course can hold it, a flat floor cannot.
        let t = table(&[("under", "N", ["?????", "?????", "??@??", "#####", "??o??"])]);
        let report = check(&t, &BTreeSet::new());
        assert!(report.shadowed.is_empty());
        assert_eq!(report.floor_dead, vec![(0, vec![])]);
    }

    #[test]
    fn a_group_closed_inside_the_window_is_a_certain_hazard() {
        // The west neighbour touches nothing else in view and no border
        // cell: nothing outside can hold it once the mover swings NE.
        let alone = key([".....", ".....", ".o@o.", ".....", "....."]);
        assert_eq!(hazard(alone, Label::NE), Some(Hazard::Certain));
        // The bridge's west half reaches the border: only possible.
        let bridge = key([".....", ".....", "oo@o.", "oo.oo", "#####"]);
        assert_eq!(hazard(bridge, Label::NE), Some(Hazard::Possible));
        // One neighbour only: the rest stays one group.
        let tip = key([".....", ".....", "..@o.", ".....", "....."]);
        assert_eq!(hazard(tip, Label::NE), None);
    }
}
