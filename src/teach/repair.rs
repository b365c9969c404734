//! The repair teacher (`builtin:repair`): where the table's episodes fail,
//! the one label that makes the most of the examination's episodes
//! succeed, or, where no one label mends a failure, a chain of labels
//! judged together.
//!
//! The exact planner answers from a search over every configuration of a
//! start, which stops at a dozen modules; a robot of 5×5 or 8×8 is beyond
//! it, and so is every failure of a table that only fails on big robots.
//! The repair teacher plans over the table instead of over the robot: it
//! takes a failing episode's last configuration (stuck: no module moves; a
//! timeout: the modules of the livelock keep moving), tries every label a
//! module there could be given (each legal move the runtime's guard lets
//! through, and STAY for a module that moves), each as an overlay on the
//! table, and keeps the one under which the most episodes of the
//! examination succeed, if it makes more succeed than before. Then the next
//! failure, with the labels kept so far in the overlay, until the round's
//! lesson budget or the failures run out.
//!
//! A gait the table lacks altogether (a robot lying down to pass under a
//! tunnel) takes several new labels before its episode succeeds, and no
//! one of them mends it alone. Where no single label mends a failure, the
//! teacher builds a chain: the label under which the episode's robot ends
//! furthest east, then the next one from where that episode now fails, up
//! to [`MAX_CHAIN`] labels, until the episode succeeds. The chain is then
//! judged as one repair on the whole examination, kept or refused whole.
//!
//! A key design decision is that the judge is the whole examination, not
//! the one episode: a label changes the decision of its window in every
//! configuration where it appears, so a repair that fixes one episode and
//! breaks two is refused. Its labels are a plan of what the gait lacks,
//! found by running the gait people demonstrated; no hand-written table
//! takes part. What is taught is still learned: the recompiled table need
//! not keep every label, and the next round examines it again.

use std::collections::{HashMap, HashSet};

use super::*;
use crate::runtime::guard;
use crate::sim::{run_episode, Run};

/// A controller with some windows' labels replaced (each still guarded,
/// as the runtime guards every table's move).
struct Overlay<'a> {
    base: &'a dyn Controller,
    labels: &'a HashMap<WindowKey, Label>,
    /// Labels tried on top of `labels` (a candidate, a chain), first match.
    extra: &'a [(WindowKey, Label)],
}

impl Controller for Overlay<'_> {
    fn decide(&self, key: WindowKey) -> Label {
        if let Some(&(_, l)) = self.extra.iter().find(|(k, _)| *k == key) {
            return guard(key, l);
        }
        match self.labels.get(&key) {
            Some(&l) => guard(key, l),
            None => self.base.decide(key),
        }
    }
}

pub use crate::controllers::REPAIR_TEACHER;

/// The repair teacher as the examination's [`Decider`]: it agrees with
/// every decision of the table (its lessons come from
/// [`repair_lessons`], after the examination, not from single turns).
pub struct Repair;

struct Agrees;

impl Turns for Agrees {
    fn decide(&mut self, _: &Grid, _: Pos, _: WindowKey) -> Option<Label> {
        None
    }

    fn decide_preferring(&mut self, _: &Grid, _: Pos, _: WindowKey, preferred: Label) -> Option<Label> {
        Some(preferred)
    }
}

impl Decider for Repair {
    fn begin(&self, _: &World, _: u32) -> Result<Box<dyn Turns + '_>> {
        Ok(Box::new(Agrees))
    }
}

/// The most labels a chain repair adds for one failure.
pub const MAX_CHAIN: usize = 8;

/// One episode's outcome and the windows its decisions read: a label
/// changes the outcome only of the episodes that read its window.
#[derive(Clone)]
struct Seen {
    success: bool,
    /// The centre of mass's advance at the end (how far a failure got).
    com_dx: f64,
    windows: HashSet<WindowKey>,
}

fn seen(run: &Run<'_>, controller: &dyn Controller) -> Seen {
    let mut windows = HashSet::new();
    let report = run_episode_observed(&run.start.world, controller, &run.sim, |_, _, key, _| {
        windows.insert(key);
    });
    Seen {
        success: report.outcome.is_success(),
        com_dx: report.com_dx,
        windows,
    }
}

/// Runs again, under `controller`, every episode but `own` that reads one
/// of `keys`: the gain in successes over `state` (counting `own`'s
/// change from `own_before`) and the new outcomes.
fn rejudge(
    runs: &[Run<'_>],
    state: &[Seen],
    own: (usize, Seen),
    keys: &[WindowKey],
    controller: &dyn Controller,
) -> (i64, Vec<(usize, Seen)>) {
    let i = own.0;
    let mut gain = i64::from(own.1.success) - i64::from(state[i].success);
    let mut changed = vec![own];
    for (k, s) in state.iter().enumerate() {
        if k == i || !keys.iter().any(|key| s.windows.contains(key)) {
            continue;
        }
        let now = seen(&runs[k], controller);
        gain += i64::from(now.success) - i64::from(s.success);
        changed.push((k, now));
    }
    (gain, changed)
}

/// A candidate judged: its index, its gain in successes, and the new
/// outcome of each episode that reads its window.
type Judged = (usize, i64, Vec<(usize, Seen)>);

/// The configuration a failing episode ends in, and the modules to
/// relabel there: every module when it is stuck, the livelock's movers on
/// a timeout.
fn failure_end(run: &Run<'_>, controller: &dyn Controller) -> Option<(World, Vec<Pos>, String)> {
    let (episode, sim) = traced(run);
    let report = run_episode(&run.start.world, controller, &sim);
    if report.outcome.is_success() {
        return None;
    }
    let failure = first_failure(
        &episode,
        &run.start.world,
        report.trace.as_ref()?,
        report.outcome,
    );
    let mut end = failure.before.clone();
    for &(from, dir) in &failure.lead_in {
        end.make_move(from, dir).ok()?;
    }
    let modules = match failure.kind {
        FailureKind::Stuck { .. } => end.modules().iter().copied().collect(),
        FailureKind::Timeout { movers } => movers,
        // A guarded table never disconnects; nothing to repair.
        FailureKind::Disconnect { .. } => return None,
    };
    Some((end, modules, episode))
}

/// The labels the table could be given at `at` in `world`: each legal move
/// the guard lets through and STAY, but its own decision and a window in
/// `human` or already relabelled.
fn candidates(
    world: &World,
    at: &[Pos],
    controller: &dyn Controller,
    skip: impl Fn(WindowKey) -> bool,
) -> Vec<(WindowKey, Pos, Label)> {
    let mut out = Vec::new();
    for &p in at {
        let key = world.window(p);
        if skip(key) {
            continue;
        }
        let mine = effective(key, controller.decide(key));
        for dir in crate::plan::ORDER.iter().copied().chain([Label::Stay]) {
            if dir == mine {
                continue;
            }
            if dir != Label::Stay && (check_move(world, p, dir).is_err() || guard(key, dir) != dir)
            {
                continue;
            }
            out.push((key, p, dir));
        }
    }
    out
}

/// One label of a repair: its window, the configuration and module it was
/// found at, the table's decision there, and the label.
struct Relabel {
    key: WindowKey,
    world: World,
    at: Pos,
    table: Label,
    dir: Label,
}

/// A repair: its labels, its gain in successes, the new outcomes of the
/// episodes it changes, and the failing episode it comes from.
type Repaired = (Vec<Relabel>, i64, Vec<(usize, Seen)>, String);

/// Labels for failing episode `i` that no one label mends: from where the
/// episode fails, the label under which it succeeds, else the one under
/// which its robot ends furthest east (further than before), then again
/// from where the episode now fails, at most `room` (and [`MAX_CHAIN`])
/// labels. `None` when no label takes the robot further before the
/// episode succeeds. The chain is judged whole, on every episode that
/// reads one of its windows.
fn chain_repair(
    runs: &[Run<'_>],
    state: &[Seen],
    i: usize,
    base: &dyn Controller,
    labels: &HashMap<WindowKey, Label>,
    human: &BTreeSet<WindowKey>,
    room: usize,
) -> Option<Repaired> {
    let mut chain: Vec<(WindowKey, Label)> = Vec::new();
    let mut found = Vec::new();
    let mut reach = state[i].com_dx;
    let mut from = None;
    while chain.len() < room.min(MAX_CHAIN) {
        let current = Overlay {
            base,
            labels,
            extra: &chain,
        };
        let (end, at, episode) = failure_end(&runs[i], &current)?;
        from.get_or_insert(episode);
        let cands = candidates(&end, &at, &current, |k| {
            human.contains(&k) || labels.contains_key(&k) || chain.iter().any(|c| c.0 == k)
        });
        let tried: Vec<Seen> = cands
            .par_iter()
            .map(|&(key, _, dir)| {
                let mut extra = chain.clone();
                extra.push((key, dir));
                let c = Overlay {
                    base,
                    labels,
                    extra: &extra,
                };
                seen(&runs[i], &c)
            })
            .collect();
        let pick = tried.iter().position(|s| s.success).or_else(|| {
            tried
                .iter()
                .enumerate()
                .filter(|(_, s)| s.com_dx > reach)
                .max_by(|a, b| a.1.com_dx.total_cmp(&b.1.com_dx).then(b.0.cmp(&a.0)))
                .map(|(j, _)| j)
        })?;
        let (key, at, dir) = cands[pick];
        let table = effective(key, current.decide(key));
        found.push(Relabel {
            key,
            world: end,
            at,
            table,
            dir,
        });
        chain.push((key, dir));
        let own = tried.into_iter().nth(pick).expect("a picked candidate");
        if own.success {
            let keys: Vec<WindowKey> = chain.iter().map(|c| c.0).collect();
            let c = Overlay {
                base,
                labels,
                extra: &chain,
            };
            let (gain, changed) = rejudge(runs, state, (i, own), &keys, &c);
            return Some((found, gain, changed, from.expect("set above")));
        }
        reach = own.com_dx;
    }
    None
}

/// The repair teacher's lessons on `table` for the examination `matrix`:
/// at most `max` labels, each the one that makes the most episodes
/// succeed, found failure by failure. Windows in `human` are never
/// relabelled.
pub fn repair_lessons(
    matrix: &RunMatrix,
    base: &dyn Controller,
    human: &BTreeSet<WindowKey>,
    max: usize,
    progress: &dyn Progress,
) -> Vec<Lesson> {
    let runs = matrix.runs();
    let mut labels: HashMap<WindowKey, Label> = HashMap::new();
    let mut state: Vec<Seen> = runs.par_iter().map(|r| seen(r, base)).collect();
    let mut score = state.iter().filter(|s| s.success).count();
    let mut lessons = Vec::new();
    // Failing runs already tried without a repair that helps.
    let mut hopeless = vec![false; runs.len()];
    let bar = progress.stage("repairs", max as u64);
    while lessons.len() < max {
        let Some(i) = (0..runs.len()).find(|&i| !state[i].success && !hopeless[i]) else {
            break;
        };
        let current = Overlay {
            base,
            labels: &labels,
            extra: &[],
        };
        let Some((end, at, episode)) = failure_end(&runs[i], &current) else {
            hopeless[i] = true;
            continue;
        };
        let cands = candidates(&end, &at, &current, |k| {
            human.contains(&k) || labels.contains_key(&k)
        });
        // A candidate must first mend the episode it comes from; then only
        // the episodes that read its window can change.
        let judged: Vec<Judged> = cands
            .par_iter()
            .enumerate()
            .filter_map(|(j, &(key, _, dir))| {
                let extra = [(key, dir)];
                let c = Overlay {
                    base,
                    labels: &labels,
                    extra: &extra,
                };
                let own = seen(&runs[i], &c);
                if !own.success {
                    return None;
                }
                let (gain, changed) = rejudge(&runs, &state, (i, own), &[key], &c);
                Some((j, gain, changed))
            })
            .collect();
        let none_mends = judged.is_empty();
        let best = judged
            .into_iter()
            .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))
            .map(|(j, gain, changed)| {
                let (key, at, dir) = cands[j];
                let table = effective(key, current.decide(key));
                let world = end.clone();
                let found = vec![Relabel { key, world, at, table, dir }];
                (found, gain, changed, episode.clone())
            });
        // No one label mends it: a chain, judged as one repair.
        let best = if none_mends {
            let room = max - lessons.len();
            chain_repair(&runs, &state, i, base, &labels, human, room)
        } else {
            best
        };
        match best {
            Some((found, gain, changed, episode)) if gain > 0 => {
                let before = score;
                score = (score as i64 + gain) as usize;
                for (k, s) in changed {
                    state[k] = s;
                }
                let of = if found.len() > 1 {
                    format!(", one of a chain of {}", found.len())
                } else {
                    String::new()
                };
                for r in found {
                    labels.insert(r.key, r.dir);
                    lessons.push(Lesson {
                        key: r.key,
                        world: r.world,
                        at: r.at,
                        table: r.table,
                        teacher: if r.dir == Label::Stay {
                            Step::Stay { at: r.at }
                        } else {
                            Step::Decide { at: r.at, dir: r.dir }
                        },
                        episode: format!(
                            "{episode} (then {score} of {} episodes succeed, {before} before{of})",
                            runs.len()
                        ),
                        moves: 0,
                    });
                    bar.inc(1);
                }
            }
            _ => hopeless[i] = true,
        }
    }
    lessons
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{Start, StartSet};

    /// A line of two modules rolls east only with two labels (swing NE
    /// onto the other, then SE down beyond it): no one label mends its
    /// episode, the chain of both does, and a budget of one label finds
    /// nothing.
    #[test]
    fn a_failure_no_one_label_mends_is_repaired_by_a_chain_judged_whole() {
        let table = crate::rules::Table::new(crate::rules::Header::new("no rules"), vec![]).unwrap();
        let mut starts = StartSet::new();
        starts.push(Start::rectangle(1, 2));
        let matrix = RunMatrix::builder(starts).build().unwrap();
        let none = BTreeSet::new();
        let silent = crate::progress::Silent;
        assert!(repair_lessons(&matrix, &table.controller(), &none, 1, &silent).is_empty());
        let lessons = repair_lessons(&matrix, &table.controller(), &none, 10, &silent);
        let taught: Vec<Label> = lessons
            .iter()
            .map(|l| match l.teacher {
                Step::Decide { dir, .. } => dir,
                _ => Label::Stay,
            })
            .collect();
        assert_eq!(taught, vec![Label::NE, Label::SE]);
        assert!(lessons.iter().all(|l| l.table == Label::Stay));
        assert!(lessons[0].episode.contains("one of a chain of 2"), "{}", lessons[0].episode);
        // The two labels together make the episode succeed.
        let labels: HashMap<WindowKey, Label> = lessons
            .iter()
            .zip(&taught)
            .map(|(l, &d)| (l.key, d))
            .collect();
        let base = table.controller();
        let c = Overlay {
            base: &base,
            labels: &labels,
            extra: &[],
        };
        let run = &matrix.runs()[0];
        assert!(run_episode(&run.start.world, &c, &run.sim).outcome.is_success());
        // Either label alone does not.
        for l in &lessons {
            let one = HashMap::from([(l.key, labels[&l.key])]);
            let c = Overlay {
                base: &base,
                labels: &one,
                extra: &[],
            };
            assert!(!run_episode(&run.start.world, &c, &run.sim).outcome.is_success());
        }
    }
}
