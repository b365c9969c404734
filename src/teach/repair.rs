//! The repair teacher (`builtin:repair`): where the table's episodes fail,
//! the one label that makes the most of the examination's episodes
//! succeed.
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
    extra: Option<(WindowKey, Label)>,
}

impl Controller for Overlay<'_> {
    fn decide(&self, key: WindowKey) -> Label {
        if let Some((k, l)) = self.extra {
            if k == key {
                return guard(key, l);
            }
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

/// One episode's outcome and the windows its decisions read: a label
/// changes the outcome only of the episodes that read its window.
#[derive(Clone)]
struct Seen {
    success: bool,
    windows: HashSet<WindowKey>,
}

fn seen(run: &Run<'_>, controller: &dyn Controller) -> Seen {
    let mut windows = HashSet::new();
    let report = run_episode_observed(&run.start.world, controller, &run.sim, |_, _, key, _| {
        windows.insert(key);
    });
    Seen {
        success: report.outcome.is_success(),
        windows,
    }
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

/// The repair teacher's lessons on `table` for the examination `matrix`:
/// at most `max` labels, each the one that makes the most episodes
/// succeed, found failure by failure. Windows in `human` are never
/// relabelled.
pub fn repair_lessons(
    matrix: &RunMatrix,
    table: &crate::rules::Table,
    human: &BTreeSet<WindowKey>,
    max: usize,
    progress: &dyn Progress,
) -> Vec<Lesson> {
    let base = table.controller();
    let runs = matrix.runs();
    let mut labels: HashMap<WindowKey, Label> = HashMap::new();
    let mut state: Vec<Seen> = runs.par_iter().map(|r| seen(r, &base)).collect();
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
            base: &base,
            labels: &labels,
            extra: None,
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
                let c = Overlay {
                    base: &base,
                    labels: &labels,
                    extra: Some((key, dir)),
                };
                let own = seen(&runs[i], &c);
                if !own.success {
                    return None;
                }
                let mut changed = vec![(i, own)];
                let mut gain = 1i64;
                for (k, s) in state.iter().enumerate() {
                    if k == i || !s.windows.contains(&key) {
                        continue;
                    }
                    let now = seen(&runs[k], &c);
                    gain += i64::from(now.success) - i64::from(s.success);
                    changed.push((k, now));
                }
                Some((j, gain, changed))
            })
            .collect();
        let best = judged
            .into_iter()
            .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)));
        match best {
            Some((j, gain, changed)) if gain > 0 => {
                let (key, p, dir) = cands[j];
                let mine = effective(key, current.decide(key));
                let before = score;
                score = (score as i64 + gain) as usize;
                labels.insert(key, dir);
                for (k, s) in changed {
                    state[k] = s;
                }
                lessons.push(Lesson {
                    key,
                    world: end,
                    at: p,
                    table: mine,
                    teacher: if dir == Label::Stay {
                        Step::Stay { at: p }
                    } else {
                        Step::Decide { at: p, dir }
                    },
                    episode: format!(
                        "{episode} (then {score} of {} episodes succeed, {before} before)",
                        runs.len()
                    ),
                    moves: 0,
                });
                bar.inc(1);
            }
            _ => hopeless[i] = true,
        }
    }
    lessons
}
