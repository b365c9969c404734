//! Consistent labels over many plans: one label per window, chosen across
//! every configuration the planner searched from a set of starts, so that a
//! table taught them moves only where its move brings the goal nearer
//! wherever the window appears, and leaves no configuration without a
//! module that does.
//!
//! The planner's own answers are episode by episode: the same window gets
//! one optimal move in one configuration and another (or STAY) in the
//! next, and a table taught both learns neither. Here every searched
//! configuration (goal not reached, goal reachable) is an appearance of
//! each of its modules' windows with the set of that module's optimal moves
//! (only moves the runtime's guard lets through: a table could never make
//! the others). A window's label is, in order:
//! - a label fixed by the caller (people's labels), as it is;
//! - else the move that is optimal in every appearance ("safe": the table
//!   then never makes a move that is not optimal there), ties to the
//!   preferred order ([`super::ORDER`]);
//! - else STAY;
//!
//! then a greedy set cover repairs the configurations where no module
//! would move (a STAY window takes the move that covers the most of them
//! per appearance where it is not optimal), until no STAY window covers
//! one more. A window is repaired once, so a configuration whose usable
//! movers were all given other moves stays without one
//! ([`CoverReport::uncovered`] counts them). A key design decision is that
//! the choice is global (all starts' plans at once), not per episode:
//! consistency is what a table can learn.

use std::collections::{BTreeMap, HashMap};

use crate::lattice::{Pos, World};
use crate::runtime::{guard, Label, WindowKey};
use crate::sim::{Decider, Grid, Turns};
use crate::verify::Config;

use super::{answer, Plan, Planner, FAR, ORDER};

/// Where a window was seen: a plan (by index), one of its configurations
/// and the module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Witness {
    pub plan: usize,
    pub state: usize,
    pub at: Pos,
    /// The configuration's distance to the goal.
    pub distance: u32,
}

/// The consistent labelling of every window the plans saw.
#[derive(Clone, Debug, Default)]
pub struct Labelling {
    /// Every window's label (STAY included), with where it was first seen.
    pub labels: BTreeMap<WindowKey, (Label, Witness)>,
    pub report: CoverReport,
}

/// What the labelling found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CoverReport {
    /// Configurations labelled (goal reachable, not reached), over all plans.
    pub configurations: usize,
    pub windows: usize,
    /// Windows with a move optimal in every appearance.
    pub safe_movers: usize,
    /// Windows whose label was fixed by the caller.
    pub fixed: usize,
    /// Configurations without a mover after the safe labels.
    pub uncovered_safe: usize,
    /// STAY windows that took a move to cover configurations.
    pub repaired: usize,
    /// Appearances where a repaired window's move is not optimal.
    pub repair_misses: usize,
    /// Configurations left without a mover (no module has a usable
    /// optimal move there, or only fixed windows could give one).
    pub uncovered: usize,
}

impl CoverReport {
    pub fn text(&self) -> String {
        format!(
            "{} configurations, {} windows: {} safe movers, {} fixed by people; {} configurations without a mover, {} windows repaired ({} appearances where their move is not optimal), {} left without a mover",
            self.configurations,
            self.windows,
            self.safe_movers,
            self.fixed,
            self.uncovered_safe,
            self.repaired,
            self.repair_misses,
            self.uncovered
        )
    }
}

/// One window's appearances, counted.
struct Tally {
    key: WindowKey,
    total: u32,
    /// Appearances where each direction (bit i: `Label::DIRECTIONS[i]`)
    /// is optimal.
    good: [u32; 8],
    witness: Witness,
}

/// The configurations, each as its modules' (window index, optimal
/// usable directions).
type Appearances = Vec<Vec<(u32, u8)>>;

fn direction(i: usize) -> Label {
    Label::DIRECTIONS[i]
}

/// Labels every window of `plans` consistently (see the module's text);
/// `fixed` are labels kept as they are (people's).
pub fn consistent_labels(plans: &[&Plan], fixed: &BTreeMap<WindowKey, Label>) -> Labelling {
    let mut ids: HashMap<WindowKey, u32> = HashMap::new();
    let mut tallies: Vec<Tally> = Vec::new();
    let mut configs: Appearances = Vec::new();
    for (pi, plan) in plans.iter().enumerate() {
        for (si, &c) in plan.states().iter().enumerate() {
            let d = plan.distances_in_order()[si];
            if d == 0 || d == FAR {
                continue;
            }
            let mut modules = Vec::with_capacity(c.len());
            for at in c.positions() {
                let key = plan.space().window(c, at);
                let mut opt = plan.nearer(c, at);
                for i in 0..8 {
                    if opt >> i & 1 == 1 && guard(key, direction(i)) != direction(i) {
                        opt &= !(1 << i);
                    }
                }
                let id = *ids.entry(key).or_insert_with(|| {
                    tallies.push(Tally {
                        key,
                        total: 0,
                        good: [0; 8],
                        witness: Witness {
                            plan: pi,
                            state: si,
                            at,
                            distance: d,
                        },
                    });
                    (tallies.len() - 1) as u32
                });
                let t = &mut tallies[id as usize];
                t.total += 1;
                for i in 0..8 {
                    t.good[i] += u32::from(opt >> i & 1);
                }
                modules.push((id, opt));
            }
            configs.push(modules);
        }
    }
    let mut report = CoverReport {
        configurations: configs.len(),
        windows: tallies.len(),
        ..CoverReport::default()
    };
    let order_index = |l: Label| ORDER.iter().position(|&o| o == l).unwrap_or(ORDER.len());
    // The safe labels, people's fixed ones, STAY elsewhere.
    let mut label: Vec<Label> = tallies
        .iter()
        .map(|t| {
            if let Some(&l) = fixed.get(&t.key) {
                return l;
            }
            ORDER
                .iter()
                .copied()
                .find(|&l| t.good[l.index() as usize - 1] == t.total)
                .unwrap_or(Label::Stay)
        })
        .collect();
    let is_fixed: Vec<bool> = tallies.iter().map(|t| fixed.contains_key(&t.key)).collect();
    report.fixed = is_fixed.iter().filter(|&&f| f).count();
    report.safe_movers = tallies
        .iter()
        .zip(&label)
        .zip(&is_fixed)
        .filter(|((t, &l), &f)| !f && l != Label::Stay && t.good[l.index() as usize - 1] == t.total)
        .count();
    let moves = |label: &[Label], m: &[(u32, u8)]| {
        m.iter().any(|&(id, opt)| {
            let l = label[id as usize];
            l != Label::Stay && opt >> (l.index() - 1) & 1 == 1
        })
    };
    let mut uncovered: Vec<usize> = (0..configs.len())
        .filter(|&c| !moves(&label, &configs[c]))
        .collect();
    report.uncovered_safe = uncovered.len();
    // Greedy set cover: a STAY window that is not fixed takes the move
    // that covers the most uncovered configurations per appearance where
    // it is not optimal (then fewer misses, then the tie order).
    loop {
        let mut gain: BTreeMap<(u32, usize), u32> = BTreeMap::new();
        for &c in &uncovered {
            for &(id, opt) in &configs[c] {
                if is_fixed[id as usize] || label[id as usize] != Label::Stay {
                    continue;
                }
                for i in 0..8 {
                    if opt >> i & 1 == 1 {
                        *gain.entry((id, i)).or_default() += 1;
                    }
                }
            }
        }
        let best = gain.iter().max_by(|(&(a, ai), &ga), (&(b, bi), &gb)| {
            let miss = |id: u32, i: usize| {
                let t = &tallies[id as usize];
                (t.total - t.good[i]).max(1) as f64
            };
            (ga as f64 / miss(a, ai))
                .total_cmp(&(gb as f64 / miss(b, bi)))
                .then(miss(b, bi).total_cmp(&miss(a, ai)))
                .then(order_index(direction(bi)).cmp(&order_index(direction(ai))))
                .then(b.cmp(&a))
        });
        let Some((&(id, i), _)) = best else { break };
        let t = &tallies[id as usize];
        label[id as usize] = direction(i);
        report.repaired += 1;
        report.repair_misses += (t.total - t.good[i]) as usize;
        uncovered.retain(|&c| !moves(&label, &configs[c]));
    }
    report.uncovered = uncovered.len();
    Labelling {
        labels: tallies
            .iter()
            .zip(label)
            .map(|(t, l)| (t.key, (l, t.witness)))
            .collect(),
        report,
    }
}

/// The world of a witness: the configuration in its plan's space.
pub fn witness_world(plans: &[&Plan], w: Witness) -> World {
    let plan = plans[w.plan];
    let c: Config = plan.states()[w.state];
    c.world(plan.space())
}

/// The teacher of a covering run: a window the labelling gives a move gets
/// that move (whatever the world around it, so every episode hears the
/// same answer there); a table's STAY elsewhere stands; any other move is
/// judged by the planner's answer (the move when it is optimal) on a start of at
/// most `plan_modules` modules the planner can search, and no answer
/// elsewhere: a robot beyond the planner's reach is still taught the
/// windows it shares with the small ones, and no search is begun that
/// would only hit the bound.
pub struct Covered {
    labels: BTreeMap<WindowKey, Label>,
    planner: Planner,
    plan_modules: usize,
}

impl Covered {
    pub fn new(labelling: &Labelling, planner: Planner, plan_modules: usize) -> Covered {
        Covered {
            labels: labelling.labels.iter().map(|(&k, &(l, _))| (k, l)).collect(),
            planner,
            plan_modules,
        }
    }
}

impl Decider for Covered {
    fn begin(&self, start: &World, goal_dx: u32) -> crate::Result<Box<dyn Turns + '_>> {
        let plan = (start.modules().len() <= self.plan_modules)
            .then(|| self.planner.plan(start, goal_dx).ok())
            .flatten();
        Ok(Box::new(CoveredTurns {
            labels: &self.labels,
            plan,
        }))
    }
}

struct CoveredTurns<'a> {
    labels: &'a BTreeMap<WindowKey, Label>,
    plan: Option<std::sync::Arc<Plan>>,
}

impl Turns for CoveredTurns<'_> {
    fn decide(&mut self, grid: &Grid, at: Pos, key: WindowKey) -> Option<Label> {
        self.decide_preferring(grid, at, key, Label::Stay)
    }

    fn decide_preferring(
        &mut self,
        grid: &Grid,
        at: Pos,
        key: WindowKey,
        preferred: Label,
    ) -> Option<Label> {
        // A move of the labelling is its answer wherever the window is.
        // Its STAY only says the window's move was not optimal in every
        // configuration, so there the plan judges this configuration, and
        // the table's STAY stands (a STAY never takes the goal further).
        if let Some(&l) = self.labels.get(&key).filter(|&&l| l != Label::Stay) {
            return Some(l);
        }
        if preferred == Label::Stay {
            return Some(Label::Stay);
        }
        let plan = self.plan.as_deref()?;
        let c = Config::encode(grid.positions()).ok()?;
        answer(plan, c, at, Some(preferred))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::PlanSettings;

    fn plan(rows: u32, cols: u32, goal: u32) -> Plan {
        let world = World::rectangle(rows, cols);
        Plan::search(&world, goal, &PlanSettings::default()).unwrap()
    }

    #[test]
    fn the_cover_keeps_a_mover_in_all_but_the_configurations_it_reports(
    ) {
        let plans = [plan(2, 2, 3), plan(2, 3, 3), plan(3, 2, 3)];
        let refs: Vec<&Plan> = plans.iter().collect();
        let l = consistent_labels(&refs, &BTreeMap::new());
        let r = &l.report;
        assert!(r.windows > 100 && r.configurations > 100, "{r:?}");
        assert!(r.safe_movers > 0);
        // The repairs leave no configuration without a mover where a module
        // has an optimal move the guard lets through.
        let mut without = 0;
        for plan in &refs {
            for (si, &c) in plan.states().iter().enumerate() {
                let d = plan.distances_in_order()[si];
                if d == 0 || d == FAR {
                    continue;
                }
                let mut any_usable = false;
                let mut mover = false;
                for at in c.positions() {
                    let key = plan.space().window(c, at);
                    let opt = plan.nearer(c, at);
                    let (label, _) = l.labels[&key];
                    for i in 0..8 {
                        let d = direction(i);
                        if opt >> i & 1 == 1 && guard(key, d) == d {
                            any_usable = true;
                            mover |= label == d;
                        }
                    }
                }
                if any_usable && !mover {
                    without += 1;
                }
            }
        }
        // Those left are exactly what the report counts: configurations
        // whose usable movers the repairs all gave another move (a window
        // is repaired once, so the greedy never undoes a cover), and the
        // repairs cover most of what the safe labels left.
        assert_eq!(without, r.uncovered, "{r:?}");
        assert!(r.uncovered * 5 < r.uncovered_safe, "{r:?}");
        // A fixed label is kept as it is.
        let (&key, _) = l.labels.iter().next().unwrap();
        let fixed = BTreeMap::from([(key, Label::Stay)]);
        let again = consistent_labels(&refs, &fixed);
        assert_eq!(again.labels[&key].0, Label::Stay);
        assert_eq!(again.report.fixed, 1);
    }
}
