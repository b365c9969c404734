//! Differences between controllers: semantic (what they decide on a set of
//! windows) and, for two rule tables, structural (which rules differ).
//!
//! A key design decision is that the semantic difference is taken over a
//! finite, explicit set of windows (those seen in episodes of either
//! controller and in demonstrations), not over all 2^48 windows: that set
//! is what the robots meet, and it is small enough to list. Collecting it
//! needs the simulator ([`crate::enumerate::episode_windows`] over a
//! [`crate::sim::RunMatrix`]); comparing on it does not, so this pass takes
//! the set as a value and stays a pure function. It is its own pass, not
//! part of [`crate::rules`], so the values behind `.lr` do not depend on
//! the simulator.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;

use serde::Serialize;

use crate::runtime::{Controller, Label, WindowKey};

use crate::rules::{Pattern, Table};

/// How two controllers decide on a set of windows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SemanticDiff {
    /// Windows compared.
    pub windows: usize,
    /// For each (action of A, action of B), how many windows, both alike and
    /// differing pairs.
    pub counts: BTreeMap<(Label, Label), usize>,
    /// The windows where they differ, in key order, with both actions.
    pub differing: Vec<(WindowKey, Label, Label)>,
}

impl SemanticDiff {
    /// Whether the two decide alike on every window.
    pub fn is_same(&self) -> bool {
        self.differing.is_empty()
    }
}

/// Compares `a` and `b` on every window of `windows`.
pub fn semantic(
    a: &dyn Controller,
    b: &dyn Controller,
    windows: &BTreeSet<WindowKey>,
) -> SemanticDiff {
    let mut counts = BTreeMap::new();
    let mut differing = Vec::new();
    for &key in windows {
        let (la, lb) = (a.decide(key), b.decide(key));
        *counts.entry((la, lb)).or_insert(0) += 1;
        if la != lb {
            differing.push((key, la, lb));
        }
    }
    SemanticDiff {
        windows: windows.len(),
        counts,
        differing,
    }
}

/// How two rule tables differ rule by rule. Rules are identified by their
/// pattern, not their name: a renamed rule is the same rule.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct StructuralDiff {
    /// Rules of A whose pattern no rule of B has.
    pub only_a: Vec<String>,
    /// Rules of B whose pattern no rule of A has.
    pub only_b: Vec<String>,
    /// (rule of A, rule of B, action in A, action in B): the same pattern
    /// with another action.
    pub other_action: Vec<(String, String, String, String)>,
    /// (rule of A, rule of B): rules found only in one table each whose
    /// patterns some window matches both of, with different actions.
    pub overlapping: Vec<(String, String)>,
    /// Rules present in both with the same pattern and action but at a
    /// different position relative to the others (first match wins, so the
    /// order can matter).
    pub reordered: bool,
}

impl StructuralDiff {
    pub fn is_same(&self) -> bool {
        *self == StructuralDiff::default()
    }
}

/// Compares two tables rule by rule.
pub fn structural(a: &Table, b: &Table) -> StructuralDiff {
    let find = |t: &Table, p: &Pattern| t.rules().iter().find(|r| r.pattern == *p).cloned();
    let mut out = StructuralDiff::default();
    for ra in a.rules() {
        match find(b, &ra.pattern) {
            None => out.only_a.push(ra.name.clone()),
            Some(rb) if rb.action != ra.action => out.other_action.push((
                ra.name.clone(),
                rb.name.clone(),
                ra.action.to_string(),
                rb.action.to_string(),
            )),
            Some(_) => {}
        }
    }
    for rb in b.rules() {
        if find(a, &rb.pattern).is_none() {
            out.only_b.push(rb.name.clone());
        }
    }
    for na in &out.only_a {
        let ra = a.rule(na).expect("listed from a");
        for nb in &out.only_b {
            let rb = b.rule(nb).expect("listed from b");
            if ra.action != rb.action && ra.pattern.overlaps(&rb.pattern) {
                out.overlapping.push((na.clone(), nb.clone()));
            }
        }
    }
    // The shared rules (same pattern, same action) in each table's order.
    let shared = |t: &Table, other: &Table| -> Vec<Pattern> {
        t.rules()
            .iter()
            .filter(|r| find(other, &r.pattern).is_some_and(|o| o.action == r.action))
            .map(|r| r.pattern)
            .collect()
    };
    out.reordered = shared(a, b) != shared(b, a);
    out
}

/// The whole difference of two controllers, as `lrc diff` reports it.
#[derive(Clone, Debug)]
pub struct Report {
    /// The names the controllers were given by (their paths).
    pub names: (String, String),
    pub semantic: SemanticDiff,
    /// Present when both controllers are rule tables.
    pub structural: Option<StructuralDiff>,
}

impl Report {
    /// Whether the controllers decide alike on every compared window.
    pub fn is_same(&self) -> bool {
        self.semantic.is_same()
    }

    /// The report as text: counts, differing windows side by side (at most
    /// `max_drawn`), then the structural difference.
    pub fn to_text(&self, max_drawn: usize) -> String {
        let (na, nb) = &self.names;
        let s = &self.semantic;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "A = {na}\nB = {nb}\n{} windows compared, {} decided differently",
            s.windows,
            s.differing.len()
        );
        let _ = writeln!(out, "\ncount  A     B");
        for ((la, lb), n) in &s.counts {
            let line = format!("{n:>5}  {:<5} {:<5}", la.name(), lb.name());
            let mark = if la == lb { "" } else { " differ" };
            let _ = writeln!(out, "{}{mark}", line.trim_end());
        }
        if !s.differing.is_empty() {
            let shown = s.differing.len().min(max_drawn);
            let _ = writeln!(
                out,
                "\ndiffering windows ({shown} of {} drawn):",
                s.differing.len()
            );
            for chunk in s.differing[..shown].chunks(6) {
                out.push('\n');
                let heads: Vec<String> = chunk
                    .iter()
                    .map(|(_, la, lb)| format!("{:<9}", format!("{la}/{lb}")))
                    .collect();
                let _ = writeln!(out, "{}", heads.join(" ").trim_end());
                for r in 0..5 {
                    let rows: Vec<String> = chunk
                        .iter()
                        .map(|(k, _, _)| {
                            let row = k.rows()[r];
                            format!("{:<9}", String::from_utf8_lossy(&row))
                        })
                        .collect();
                    let _ = writeln!(out, "{}", rows.join(" ").trim_end());
                }
            }
        }
        if let Some(d) = &self.structural {
            let _ = writeln!(out, "\nrules:");
            if d.is_same() {
                let _ = writeln!(out, "  the same rules in the same order");
            }
            for n in &d.only_a {
                let _ = writeln!(out, "  only in A: {n}");
            }
            for n in &d.only_b {
                let _ = writeln!(out, "  only in B: {n}");
            }
            for (x, y, la, lb) in &d.other_action {
                let _ = writeln!(
                    out,
                    "  same pattern, other action: A {x} -> {la}, B {y} -> {lb}"
                );
            }
            for (x, y) in &d.overlapping {
                let _ = writeln!(out, "  overlapping patterns: A {x}, B {y}");
            }
            if d.reordered {
                let _ = writeln!(out, "  shared rules in another order");
            }
        }
        out
    }

    /// The report as one JSON object (every differing window, as its key).
    pub fn to_json(&self) -> String {
        #[derive(Serialize)]
        struct Count<'a> {
            a: &'a str,
            b: &'a str,
            count: usize,
        }
        #[derive(Serialize)]
        struct Window<'a> {
            key: u64,
            a: &'a str,
            b: &'a str,
            rows: Vec<String>,
        }
        #[derive(Serialize)]
        struct Json<'a> {
            a: &'a str,
            b: &'a str,
            same: bool,
            windows: usize,
            counts: Vec<Count<'a>>,
            differing: Vec<Window<'a>>,
            structural: Option<&'a StructuralDiff>,
        }
        let s = &self.semantic;
        let json = Json {
            a: &self.names.0,
            b: &self.names.1,
            same: self.is_same(),
            windows: s.windows,
            counts: s
                .counts
                .iter()
                .map(|((a, b), &count)| Count {
                    a: a.name(),
                    b: b.name(),
                    count,
                })
                .collect(),
            differing: s
                .differing
                .iter()
                .map(|(k, a, b)| Window {
                    key: k.bits(),
                    a: a.name(),
                    b: b.name(),
                    rows: k
                        .rows()
                        .iter()
                        .map(|r| String::from_utf8_lossy(r).into_owned())
                        .collect(),
                })
                .collect(),
            structural: self.structural.as_ref(),
        };
        serde_json::to_string_pretty(&json).expect("plain data serialises") + "\n"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn semantic_counts_every_pair() {
        use crate::runtime::FnController;
        let a = FnController(|_| Label::E);
        let b = FnController(|k: WindowKey| {
            if k == WindowKey::LONE {
                Label::E
            } else {
                Label::N
            }
        });
        let other = WindowKey::LONE.with_cell(0, crate::runtime::Cell::Module);
        let windows = BTreeSet::from([WindowKey::LONE, other]);
        let d = semantic(&a, &b, &windows);
        assert_eq!(d.windows, 2);
        assert_eq!(
            d.counts,
            BTreeMap::from([((Label::E, Label::E), 1), ((Label::E, Label::N), 1)])
        );
        assert_eq!(d.differing, [(other, Label::E, Label::N)]);
        assert!(!d.is_same());
        assert!(semantic(&a, &a, &windows).is_same());
    }

    #[test]
    fn structural_diff_of_one_changed_rule() {
        let a = crate::rules::parse(&crate::Source::new(
            "rules/eastward.lr",
            include_str!("../rules/eastward.lr"),
        ))
        .unwrap();
        let b_text = include_str!("../tests/rules/eastward_one_rule_changed.lr");
        let b = crate::rules::parse(&crate::Source::new("b.lr", b_text)).unwrap();
        assert!(structural(&a, &a).is_same());
        let d = structural(&a, &b);
        assert!(d.only_a.is_empty() && d.only_b.is_empty(), "{d:?}");
        assert_eq!(
            d.other_action,
            [(
                "travel_top".to_string(),
                "travel_top".to_string(),
                "E".to_string(),
                "NE".to_string()
            )]
        );
        // Reversing the rules keeps the set, not the order.
        let reversed = Table::new(
            a.header().clone(),
            a.rules().iter().rev().cloned().collect(),
        )
        .unwrap();
        let d = structural(&a, &reversed);
        assert!(d.reordered && d.only_a.is_empty() && d.other_action.is_empty());
    }
}
