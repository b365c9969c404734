//! Emission: the compiled rule table as a `.lr` file with its provenance,
//! and any table as generated Rust ([`rust`]) or C ([`c`]).
//!
//! The header records what the table was made from, so that a reader can
//! rebuild it: the demonstration files and their SHA-256, the model and its
//! parameters, its LOOCV error, the numbers of windows and states explored,
//! and the lrc version. A key design decision is that nothing in it depends
//! on the run (no date, no timing, no absolute path the user did not give),
//! so the same input gives a byte-identical file; timings go to the report.

pub mod automaton;
pub mod c;
pub mod rust;
pub mod sliced;

#[cfg(feature = "full")]
use std::collections::BTreeMap;

#[cfg(feature = "full")]
use crate::cube::Cube;
#[cfg(feature = "full")]
use crate::diag::Result;
#[cfg(feature = "full")]
use crate::minimise::Minimised;
#[cfg(feature = "full")]
use crate::rules::{CellPattern, Header, Pattern, Rule, Table};
#[cfg(feature = "full")]
use crate::runtime::{Label, WindowKey};

/// Where a compiled table came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Provenance {
    /// The demonstration files as the user named them, with the SHA-256 of
    /// their bytes (lower-case hex).
    pub demos: Vec<(String, String)>,
    /// `svm` or `rls`.
    pub model: String,
    /// The model's parameters, in a fixed order (`c`, `gamma` or `lambda`,
    /// `gamma`), with their values as text.
    pub params: Vec<(String, String)>,
    /// How the parameters were chosen (`loocv` or `gait`, as `compile::Select::name`).
    pub select: String,
    /// LOOCV error: wrong / total.
    pub loocv: (usize, usize),
    /// Collected windows and all-orders states explored.
    pub windows: usize,
    pub states: usize,
    /// Start worlds whose all-orders search hit the state bound.
    pub bound_hit: usize,
    /// Whether the table opts out of the runtime's guard
    /// (`compile --unguarded`): then a `meta unguarded` line says so.
    pub unguarded: bool,
}

/// The provenance as `meta` lines (key, value), in the order the header
/// shows them.
pub fn meta(p: &Provenance) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (i, (path, sha256)) in p.demos.iter().enumerate() {
        out.push((format!("demo.{}", i + 1), format!("{path} sha256:{sha256}")));
    }
    out.push(("model".into(), p.model.clone()));
    for (k, v) in &p.params {
        out.push((format!("model.{k}"), v.clone()));
    }
    out.push(("model.select".into(), p.select.clone()));
    if p.unguarded {
        out.push((
            crate::rules::UNGUARDED.into(),
            "compiled with --unguarded: moves the window cannot prove safe are not checked".into(),
        ));
    }
    let (wrong, total) = p.loocv;
    let rate = if total == 0 {
        0.0
    } else {
        wrong as f64 / total as f64
    };
    out.push(("loocv".into(), format!("{rate:.4} ({wrong}/{total})")));
    out.push(("windows".into(), p.windows.to_string()));
    out.push((
        "states".into(),
        if p.bound_hit == 0 {
            p.states.to_string()
        } else {
            format!("{} (state bound hit on {} starts)", p.states, p.bound_hit)
        },
    ));
    out.push(("lrc".into(), env!("CARGO_PKG_VERSION").into()));
    out
}

/// The pattern of a minimiser cube, cell by cell.
#[cfg(feature = "full")]
pub fn pattern(cube: Cube) -> Pattern {
    Pattern::from_fn(|dx, dy| {
        let k = WindowKey::offset_index(dx, dy).expect("a pattern cell is in the window");
        match cube.symbol(k) {
            'o' => CellPattern::Module,
            '.' => CellPattern::Empty,
            '#' => CellPattern::Obstacle,
            'x' => CellPattern::NotModule,
            '+' => CellPattern::NotObstacle,
            _ => CellPattern::Any,
        }
    })
}

/// The rule table of a minimisation: one rule per cube, label by label,
/// named after its action (`ne_1`, `ne_2`, …) and commented with the share
/// of the label's collected windows it decides; the provenance as `meta`.
#[cfg(feature = "full")]
pub fn table(
    name: &str,
    minimised: &Minimised,
    decisions: &BTreeMap<WindowKey, Label>,
    provenance: &Provenance,
) -> Result<Table> {
    let mut header = Header::new(name);
    for (k, v) in meta(provenance) {
        header = header.with_meta(k, v);
    }
    let mut rules = Vec::new();
    for cover in &minimised.labels {
        let total = decisions.values().filter(|&&l| l == cover.label).count();
        for (i, cube) in cover.cubes.iter().enumerate() {
            let decides = decisions
                .iter()
                .filter(|&(k, &l)| l == cover.label && cube.contains(k.bits()))
                .count();
            let rule = Rule::new(
                format!("{}_{}", cover.label.name().to_lowercase(), i + 1),
                pattern(*cube),
                cover.label,
            )
            .with_comment([format!(
                "Matches {decides} of the {total} collected windows the model sends {}; {} constrained cells.",
                cover.label,
                cube.cells()
            )]);
            rules.push(rule);
        }
    }
    let comment = [
        format!(
            "Compiled by lrc {} from demonstrations: first match wins,",
            env!("CARGO_PKG_VERSION")
        ),
        "no match means STAY; each rule reproduces the learned model on the".to_string(),
        "collected windows it matches, and never matches one the model decides".to_string(),
        "otherwise.".to_string(),
    ];
    Table::with_comment(header, rules, comment)
}

/// Per rule, whether its answer must pass the runtime's guard: a guarded
/// table guards only the rules whose pattern does not prove their move
/// safe (`Table::self_guarded`); elsewhere the guard could never change the
/// answer, so it costs nothing there. Shared by the Rust, C and
/// automaton emitters.
pub(crate) fn needs_guard(table: &crate::rules::Table) -> Vec<bool> {
    if table.header().guarded() {
        table
            .self_guarded()
            .iter()
            .zip(table.rules())
            .map(|(proved, rule)| !proved && rule.action != crate::runtime::Label::Stay)
            .collect()
    } else {
        vec![false; table.rules().len()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn provenance_lines_are_fixed_by_the_input() {
        let p = Provenance {
            demos: vec![("demos/2x2.demo".into(), "ba78".into())],
            model: "svm".into(),
            params: vec![("c".into(), "1000".into()), ("gamma".into(), "0.05".into())],
            select: "loocv".into(),
            loocv: (3, 170),
            windows: 1234,
            states: 56,
            bound_hit: 1,
            unguarded: false,
        };
        let m = meta(&p);
        assert_eq!(
            m[0],
            (
                "demo.1".to_string(),
                "demos/2x2.demo sha256:ba78".to_string()
            )
        );
        assert_eq!(m, meta(&p));
        let keys: Vec<&str> = m.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(
            keys,
            [
                "demo.1",
                "model",
                "model.c",
                "model.gamma",
                "model.select",
                "loocv",
                "windows",
                "states",
                "lrc"
            ]
        );
        assert_eq!(m[5].1, "0.0176 (3/170)");
        assert_eq!(m[7].1, "56 (state bound hit on 1 starts)");
    }
}
