//! Minimisation: from the model's decision on every collected window to a
//! short ordered rule table with don't-care cells.
//!
//! The input is a map from window key to label; windows not in it are
//! don't-cares. The output is a list of rules (a cube over the 48 free key
//! bits and an action) combined *first match wins, no match is STAY*, that
//! gives every collected window its label.
//!
//! A key design decision is to split the problem by label: for each label
//! but STAY, its windows are the on-set and every collected window with
//! another label the off-set, so the rules of different labels never match
//! the same collected window and their order does not matter for the
//! collected ones; STAY needs no rules at all. Each per-label problem is a
//! two-level minimisation solved Espresso-style, in three steps:
//! - **expand** ([`expand`]): each on window not yet covered seeds primes,
//!   cubes grown by merging on windows in several orders while they avoid
//!   the off-set, then stripped to a minimal set of literals;
//! - **cover** ([`cover`]): the fewest primes that cover the on-set, exactly
//!   by branch and bound when the budget allows, greedily otherwise;
//! - **shrink**: each chosen cube is replaced by the cube with the fewest
//!   constrained cells that still covers its share of the on-set and avoids
//!   the off-set, then cubes the others make redundant are dropped.
//!
//! Everything is deterministic: inputs are sorted, ties are broken by key,
//! and the shuffled orders come from a seeded portable generator.

mod cover;
mod expand;

use std::collections::BTreeMap;

use crate::cube::Cube;

use crate::runtime::{CompiledRule, Label, WindowKey};

/// How hard the minimiser works. Build with [`MinimiseConfig::default`] and
/// the setters.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MinimiseConfig {
    orders: usize,
    node_limit: u64,
    seed_all_up_to: usize,
    seed: u64,
}

impl Default for MinimiseConfig {
    fn default() -> Self {
        MinimiseConfig {
            orders: 6,
            node_limit: 200_000,
            seed_all_up_to: 2_000,
            seed: 0x6c72_635f_6d69_6e31,
        }
    }
}

impl MinimiseConfig {
    /// Visiting orders tried per seed window when growing primes (the first
    /// by distance, the rest shuffled). Default 6; at least 1.
    pub fn orders(mut self, orders: usize) -> Self {
        self.orders = orders.max(1);
        self
    }

    /// Nodes the exact set-cover search may visit per label before the
    /// greedy cover stands. Default 200 000.
    pub fn node_limit(mut self, limit: u64) -> Self {
        self.node_limit = limit;
        self
    }

    /// On-sets up to this size grow primes from every window; larger ones
    /// only from windows no earlier prime covers. Default 2 000.
    pub fn seed_all_up_to(mut self, n: usize) -> Self {
        self.seed_all_up_to = n;
        self
    }

    /// Seed of the shuffled orders. Default fixed, so that the same input
    /// gives the same table.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}

/// One label's two-level problem: cover `on`, avoid `off`; all other
/// windows are don't-cares. Both lists are sorted.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    pub label: Label,
    pub on: Vec<WindowKey>,
    pub off: Vec<WindowKey>,
}

/// The per-label problems of a decision map, in label order, one for each
/// label but STAY that some window has.
pub fn problems(decisions: &BTreeMap<WindowKey, Label>) -> Vec<Problem> {
    Label::DIRECTIONS
        .iter()
        .filter_map(|&label| {
            let (on, off): (Vec<_>, Vec<_>) = decisions.keys().partition(|k| decisions[k] == label);
            (!on.is_empty()).then_some(Problem { label, on, off })
        })
        .collect()
}

/// The problems as JSON, `{"source", "windows", "problems": [{"label",
/// "on", "off"}]}` with keys as integers: the input of
/// `scripts/espresso_reference.py`.
pub fn problems_json(decisions: &BTreeMap<WindowKey, Label>, source: &str) -> String {
    let problems: Vec<serde_json::Value> = problems(decisions)
        .iter()
        .map(|p| {
            serde_json::json!({
                "label": p.label.name(),
                "on": p.on.iter().map(|k| k.bits()).collect::<Vec<_>>(),
                "off": p.off.iter().map(|k| k.bits()).collect::<Vec<_>>(),
            })
        })
        .collect();
    let doc = serde_json::json!({
        "source": source,
        "windows": decisions.len(),
        "problems": problems,
    });
    serde_json::to_string(&doc).expect("json") + "\n"
}

/// Reads what [`problems_json`] wrote: the per-label problems of a
/// problems file (Espresso fixtures, `lrc compile --problems`). `None` when
/// the text is not such a file.
pub fn problems_from_json(text: &str) -> Option<Vec<Problem>> {
    let doc: serde_json::Value = serde_json::from_str(text).ok()?;
    let keys = |v: &serde_json::Value| -> Option<Vec<WindowKey>> {
        v.as_array()?
            .iter()
            .map(|k| WindowKey::from_bits(k.as_u64()?).ok())
            .collect()
    };
    doc["problems"]
        .as_array()?
        .iter()
        .map(|p| {
            Some(Problem {
                label: p["label"].as_str()?.parse().ok()?,
                on: keys(&p["on"])?,
                off: keys(&p["off"])?,
            })
        })
        .collect()
}

/// How one label's cover came out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LabelCover {
    pub label: Label,
    /// The chosen cubes, most on windows first.
    pub cubes: Vec<Cube>,
    /// On- and off-set sizes.
    pub on: usize,
    pub off: usize,
    /// Distinct primes the cover chose from.
    pub candidates: usize,
    /// Whether the set-cover search proved the number of cubes minimum over
    /// the candidates (false: the node budget ran out and greedy stands).
    pub exact: bool,
}

/// Covers one problem's on-set with few cubes of few constrained cells
/// that avoid its off-set.
pub fn cover_problem(problem: &Problem, cfg: &MinimiseConfig) -> LabelCover {
    let on: Vec<u64> = problem.on.iter().map(|k| k.bits()).collect();
    let off: Vec<u64> = problem.off.iter().map(|k| k.bits()).collect();
    // Expand: every on window seeds primes when the on-set is small enough,
    // otherwise every one that no candidate covers yet.
    // The seeds are independent when all of them grow primes, so they run
    // in parallel; the sort below makes the order of their results moot.
    let mut sorted_on = on.clone();
    sorted_on.sort_unstable();
    let off_groups = expand::OffGroups::new(&off);
    let primes = |m: u64| expand::primes(m, &sorted_on, &off_groups, cfg.orders, cfg.seed);
    let mut candidates: Vec<Cube> = if on.len() <= cfg.seed_all_up_to {
        use rayon::prelude::*;
        on.par_iter().flat_map_iter(|&m| primes(m)).collect()
    } else {
        let mut candidates = Vec::new();
        for &m in &on {
            if !candidates.iter().any(|c: &Cube| c.contains(m)) {
                candidates.extend(primes(m));
            }
        }
        candidates
    };
    candidates.sort();
    candidates.dedup();
    // Cover: the fewest candidates, ties to fewer cells.
    let sets: Vec<cover::Bits> = candidates.iter().map(|c| covered(*c, &on)).collect();
    let cost: Vec<u32> = candidates
        .iter()
        .map(|c| c.cells() * 64 + c.literals())
        .collect();
    let chosen = cover::solve(on.len(), &sets, &cost, cfg.node_limit);
    // Shrink: each cube to the fewest cells that still cover the windows
    // assigned to it (each on window to the first chosen cube holding it).
    let mut cubes: Vec<Cube> = chosen.picks.iter().map(|&i| candidates[i]).collect();
    if !chosen.exact {
        cubes = expand::absorb(cubes, &on, &off);
    }
    let mut assigned = vec![Vec::new(); cubes.len()];
    for &p in &on {
        if let Some(i) = cubes.iter().position(|c| c.contains(p)) {
            assigned[i].push(p);
        }
    }
    for (cube, points) in cubes.iter_mut().zip(&assigned) {
        *cube = expand::fewest_cells(points, &off, *cube);
    }
    let sets: Vec<cover::Bits> = cubes.iter().map(|c| covered(*c, &on)).collect();
    let keep = cover::remove_redundant(on.len(), &sets, (0..cubes.len()).collect());
    let mut cubes: Vec<(usize, Cube)> = keep
        .into_iter()
        .map(|i| (sets[i].len(), cubes[i]))
        .collect();
    cubes.sort_by_key(|&(n, c)| (std::cmp::Reverse(n), c));
    LabelCover {
        label: problem.label,
        cubes: cubes.into_iter().map(|(_, c)| c).collect(),
        on: on.len(),
        off: off.len(),
        candidates: candidates.len(),
        exact: chosen.exact,
    }
}

fn covered(cube: Cube, on: &[u64]) -> cover::Bits {
    let mut b = cover::Bits::empty(on.len());
    for (i, &p) in on.iter().enumerate() {
        if cube.contains(p) {
            b.insert(i);
        }
    }
    b
}

/// The minimised table of a decision map.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Minimised {
    /// The rules, label by label in label order; first match wins, no
    /// match is STAY.
    pub rules: Vec<CompiledRule>,
    /// The per-label covers the rules came from.
    pub labels: Vec<LabelCover>,
}

impl Minimised {
    /// Constrained cells over all rules.
    pub fn constrained_cells(&self) -> u32 {
        self.labels
            .iter()
            .flat_map(|l| &l.cubes)
            .map(|c| c.cells())
            .sum()
    }
}

/// Minimises the decision map: a rule table that decides every key of
/// `decisions` as the map says. Labels are minimised in parallel.
pub fn minimise(decisions: &BTreeMap<WindowKey, Label>, cfg: &MinimiseConfig) -> Minimised {
    use rayon::prelude::*;
    let labels: Vec<LabelCover> = problems(decisions)
        .par_iter()
        .map(|p| cover_problem(p, cfg))
        .collect();
    let rules = labels
        .iter()
        .flat_map(|l| l.cubes.iter().map(|c| c.rule(l.label)))
        .collect();
    Minimised { rules, labels }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::{check_local, Cell, Pos, World};
    use crate::runtime::{Controller, RuleSet};
    use proptest::prelude::*;

    /// A toy eastward controller: slide east on a substrate, climb NE
    /// around an east pivot, drop SE, else stay.
    fn toy(key: WindowKey) -> Label {
        let cell = |dx, dy| key.at(dx, dy).unwrap_or(Cell::Empty);
        for dir in [Label::E, Label::NE, Label::SE] {
            if check_local(cell, dir).is_ok() && cell(0, 1) == Cell::Empty {
                return dir;
            }
        }
        Label::Stay
    }

    #[test]
    fn problems_files_read_back_as_written() {
        let decisions = rectangle_windows();
        let back = problems_from_json(&problems_json(&decisions, "toy")).expect("reads");
        assert_eq!(back, problems(&decisions));
        assert_eq!(
            problems_from_json("{\"problems\": [{\"label\": \"NNE\"}]}"),
            None
        );
    }

    fn rectangle_windows() -> BTreeMap<WindowKey, Label> {
        let mut map = BTreeMap::new();
        for rows in 2..=5 {
            for cols in 2..=5 {
                let w = World::rectangle(rows, cols);
                for &p in w.modules() {
                    let k = w.window(p);
                    map.insert(k, toy(k));
                }
            }
        }
        map
    }

    fn assert_reproduces(decisions: &BTreeMap<WindowKey, Label>, m: &Minimised) {
        let set = RuleSet::unguarded(&m.rules);
        for (&k, &l) in decisions {
            assert_eq!(set.decide(k), l, "window\n{k}");
        }
    }

    #[test]
    fn rectangles_under_the_toy_controller() {
        let map = rectangle_windows();
        let m = minimise(&map, &MinimiseConfig::default());
        assert_reproduces(&map, &m);
        assert!(m.labels.iter().all(|l| l.exact));
        assert_eq!(
            m,
            minimise(&map, &MinimiseConfig::default()),
            "deterministic"
        );
        let table: Vec<String> = m
            .labels
            .iter()
            .flat_map(|l| {
                l.cubes
                    .iter()
                    .map(move |c| format!("{}\n{}", l.label, c.rows().join("\n")))
            })
            .collect();
        insta::assert_snapshot!(table.join("\n\n"));
    }

    #[test]
    fn empty_and_all_stay_maps_give_no_rules() {
        let m = minimise(&BTreeMap::new(), &MinimiseConfig::default());
        assert!(m.rules.is_empty());
        let map = BTreeMap::from([(WindowKey::LONE, Label::Stay)]);
        assert!(minimise(&map, &MinimiseConfig::default()).rules.is_empty());
    }

    fn cell() -> impl Strategy<Value = Cell> {
        prop_oneof![3 => Just(Cell::Empty), 2 => Just(Cell::Module), 1 => Just(Cell::Obstacle)]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn the_table_decides_every_collected_window_as_the_map(
            windows in proptest::collection::vec(
                (proptest::collection::vec(cell(), 25), 0u8..4), 1..60),
            small_budget in any::<bool>(),
        ) {
            let mut map = BTreeMap::new();
            for (cells, label) in windows {
                let key = WindowKey::from_fn(|c, r| cells[WindowKey::cell_index(c, r)]);
                map.insert(key, Label::from_index(label).unwrap());
            }
            let cfg = MinimiseConfig::default().node_limit(if small_budget { 3 } else { 10_000 });
            let m = minimise(&map, &cfg);
            let set = RuleSet::unguarded(&m.rules);
            for (&k, &l) in &map {
                prop_assert_eq!(set.decide(k), l);
            }
        }
    }

    #[test]
    fn windows_of_a_world_are_reproduced() {
        // A staircase, so that more than one label occurs.
        let w = World::new(
            true,
            [(0, 0), (1, 0), (2, 0), (0, 1), (1, 1), (0, 2)].map(|(x, y)| Pos::new(x, y)),
            [],
        )
        .unwrap();
        let map: BTreeMap<_, _> = w
            .modules()
            .iter()
            .map(|&p| (w.window(p), toy(w.window(p))))
            .collect();
        assert!(map.values().any(|&l| l != Label::Stay));
        assert_reproduces(&map, &minimise(&map, &MinimiseConfig::default()));
    }
}
