//! The examination: the table's episodes on a start set (both schedulers,
//! seeds), each failing one's first wrong decision, the hazard windows, and,
//! given a teacher, every visited decision where the teacher would do
//! otherwise.

use super::*;

/// What went wrong first in a failing episode.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FailureKind {
    /// The module at `at` decided `dir`, which would disconnect the robot.
    Disconnect { at: Pos, dir: Label },
    /// No module moved in a round; `movable` are the modules that had a
    /// legal move there (one of them should have made it).
    Stuck { movable: Vec<Pos> },
    /// The move budget ran out; `movers` are the modules moving in the
    /// last moves (the oscillation of a livelock).
    Timeout { movers: Vec<Pos> },
}

/// One failing episode and its first wrong decision.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure {
    /// `4x4 random seed 3`.
    pub episode: String,
    pub kind: FailureKind,
    /// Executed moves before the failure.
    pub moves: u64,
    /// The world a few moves before the failure, the stub's start.
    pub before: World,
    /// The moves the table made from `before` (position at the time, dir).
    pub lead_in: Vec<(Pos, Label)>,
    /// The modules concerned, where they stand in `before`.
    pub concerned: Vec<Pos>,
    /// What distinguishes failures: the kind and the concerned windows.
    pub signature: (u8, Vec<WindowKey>),
}

impl Failure {
    /// One line for people.
    pub fn describe(&self) -> String {
        match &self.kind {
            FailureKind::Disconnect { at, dir } => format!(
                "{}: after {} moves the module at {at} decides {dir}, which would disconnect the robot",
                self.episode, self.moves
            ),
            FailureKind::Stuck { movable } => format!(
                "{}: stuck after {} moves: no module moves, though {} could",
                self.episode,
                self.moves,
                movable.len()
            ),
            FailureKind::Timeout { movers } => format!(
                "{}: timeout after {} moves: {} modules keep moving without advancing (a livelock)",
                self.episode,
                self.moves,
                movers.len()
            ),
        }
    }
}

/// A visited decision where the teacher would do otherwise.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Lesson {
    pub key: WindowKey,
    pub world: World,
    pub at: Pos,
    /// What the table did (its decision, STAY when blocked).
    pub table: Label,
    /// The teacher's answer.
    pub teacher: Step,
    pub episode: String,
    /// Executed moves before the decision.
    pub moves: u64,
}

/// A label the teaching proposes every round wherever the table decides
/// otherwise, whatever its episodes visit: the consistent labels of a
/// covering run (`plan::consistent_labels`, `lrc teach --cover`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Standing {
    pub key: WindowKey,
    /// A configuration where the module at `at` sees `key`.
    pub world: World,
    pub at: Pos,
    pub label: Label,
    /// Where it was seen, for the taught file's comment.
    pub source: String,
}

/// The examination of a table on a start set.
#[derive(Clone, Debug, Default)]
pub struct Examination {
    pub sequential: (usize, usize),
    pub random: (usize, usize),
    /// Reached windows where the table fires a move the window cannot
    /// prove safe.
    pub hazards: usize,
    /// Every failing episode's first wrong decision, in job order.
    pub failures: Vec<Failure>,
    /// The teacher's lessons, one per window, in job order.
    pub lessons: Vec<Lesson>,
    /// Visited decisions where the teacher's own move would disconnect.
    pub teacher_cuts: usize,
    /// Visited decisions the teacher has no answer for (the planner,
    /// asked about a configuration its search never reached).
    pub teacher_silent: usize,
    /// Every window a module read in the episodes.
    pub windows: BTreeSet<WindowKey>,
}

/// How many moves before a failure a stub starts.
pub const LEAD_IN: usize = 3;

/// What the table's effective decision is: a blocked move moves nothing.
pub(super) fn effective(key: WindowKey, label: Label) -> Label {
    if label == Label::Stay
        || check_local(|dx, dy| key.at(dx, dy).unwrap_or(Cell::Empty), label).is_err()
    {
        Label::Stay
    } else {
        label
    }
}

/// What the teacher says of one decision of the table.
pub(super) enum Answer {
    /// The same effective decision.
    Agrees,
    /// No answer here (a configuration the planner never reached).
    Silent,
    /// Another move, which would disconnect the robot (not taught).
    Cuts,
    /// Another decision, as the step to record.
    Lesson(Step),
}

/// Asks the teacher's turns about the module at `at` in `grid` (window
/// `key`; `world` the same configuration), where the table's effective
/// decision is `mine`, which a teacher with several equally good answers
/// prefers (`Turns::decide_preferring`).
pub(super) fn ask(
    teacher: &mut dyn Turns,
    grid: &Grid,
    key: WindowKey,
    world: &World,
    at: Pos,
    mine: Label,
) -> Answer {
    let Some(said) = teacher.decide_preferring(grid, at, key, mine) else {
        return Answer::Silent;
    };
    let theirs = effective(key, said);
    if mine == theirs {
        Answer::Agrees
    } else if theirs == Label::Stay {
        Answer::Lesson(Step::Stay { at })
    } else if check_move(world, at, theirs).is_err() {
        Answer::Cuts
    } else {
        Answer::Lesson(Step::Decide { at, dir: theirs })
    }
}

/// Runs `table` on every episode of `matrix`; with a teacher, collects its
/// lessons (skipping windows in `human`, which people have labelled). An
/// error when the teacher refuses a start (the planner: beyond its bound,
/// or a goal it cannot reach), the first in job order.
pub fn examine(
    matrix: &RunMatrix,
    table: &crate::rules::Table,
    teacher: Option<&dyn Decider>,
    human: &BTreeSet<WindowKey>,
    progress: &dyn Progress,
) -> Result<Examination> {
    let mut ex = episodes(matrix, &table.controller(), teacher, human, progress)?;
    ex.hazards = crate::check::check(table, &ex.windows)
        .hazards
        .values()
        .map(Vec::len)
        .sum();
    Ok(ex)
}

/// [`examine`] of any controller (a learned model's gait, for a round that
/// examines the model). Its hazard windows are those where `moves_of` (the
/// model before the guard) fires a move the window cannot prove keeps the
/// robot connected.
pub fn examine_controller(
    matrix: &RunMatrix,
    controller: &dyn Controller,
    moves_of: &dyn Controller,
    teacher: Option<&dyn Decider>,
    human: &BTreeSet<WindowKey>,
    progress: &dyn Progress,
) -> Result<Examination> {
    let mut ex = episodes(matrix, controller, teacher, human, progress)?;
    ex.hazards = ex
        .windows
        .iter()
        .filter(|&&k| {
            let label = moves_of.decide(k);
            crate::runtime::guard(k, label) != label
        })
        .count();
    Ok(ex)
}

/// The examination of `controller` but its hazard windows, which each
/// caller counts its own way.
fn episodes(
    matrix: &RunMatrix,
    controller: &dyn Controller,
    teacher: Option<&dyn Decider>,
    human: &BTreeSet<WindowKey>,
    progress: &dyn Progress,
) -> Result<Examination> {
    let jobs = matrix.runs();
    struct Job {
        scheduler: Scheduler,
        success: bool,
        windows: BTreeSet<WindowKey>,
        failure: Option<Failure>,
        lessons: Vec<Lesson>,
        teacher_cuts: usize,
        teacher_silent: usize,
    }
    let bar = progress.stage("episodes", jobs.len() as u64);
    let done: Vec<Result<Job>> = jobs
        .par_iter()
        .map(|run| {
            let start = run.start;
            let scheduler = run.sim.scheduler();
            let (episode, cfg) = traced(run);
            let mut windows = BTreeSet::new();
            let mut lessons = Vec::new();
            let mut asked = BTreeSet::new();
            let (mut teacher_cuts, mut teacher_silent) = (0, 0);
            let mut turns = match teacher {
                Some(t) => Some(
                    t.begin(&start.world, start.goal_dx)
                        .map_err(|e| for_start(e, &start.name))?,
                ),
                None => None,
            };
            let report =
                run_episode_observed(&start.world, controller, &cfg, |grid, at, key, label| {
                    windows.insert(key);
                    let Some(teacher) = turns.as_deref_mut() else {
                        return;
                    };
                    if human.contains(&key) || !asked.insert(key) {
                        return;
                    }
                    let mine = effective(key, label);
                    let world = grid.to_world();
                    let step = match ask(teacher, grid, key, &world, at, mine) {
                        Answer::Agrees => return,
                        Answer::Silent => {
                            teacher_silent += 1;
                            return;
                        }
                        Answer::Cuts => {
                            teacher_cuts += 1;
                            return;
                        }
                        Answer::Lesson(step) => step,
                    };
                    lessons.push(Lesson {
                        key,
                        world,
                        at,
                        table: mine,
                        teacher: step,
                        episode: episode.clone(),
                        moves: grid.moves(),
                    });
                });
            bar.inc(1);
            let failure = (!report.outcome.is_success()).then(|| {
                first_failure(
                    &episode,
                    &start.world,
                    report.trace.as_ref().expect("traced"),
                    report.outcome,
                )
            });
            Ok(Job {
                scheduler,
                success: report.outcome.is_success(),
                windows,
                failure,
                lessons,
                teacher_cuts,
                teacher_silent,
            })
        })
        .collect();
    drop(bar);
    let mut ex = Examination::default();
    let mut windows = BTreeSet::new();
    let mut taught = BTreeSet::new();
    for job in done {
        let job = job?;
        let tally = match job.scheduler {
            Scheduler::Sequential => &mut ex.sequential,
            Scheduler::Random => &mut ex.random,
        };
        tally.0 += usize::from(job.success);
        tally.1 += 1;
        windows.extend(job.windows);
        ex.failures.extend(job.failure);
        ex.teacher_cuts += job.teacher_cuts;
        ex.teacher_silent += job.teacher_silent;
        for l in job.lessons {
            if taught.insert(l.key) {
                ex.lessons.push(l);
            }
        }
    }
    ex.windows = windows;
    Ok(ex)
}

/// A run's episode name (`4x4 random seed 3`) and its settings with the
/// trace recorded, as the examination runs it.
pub(super) fn traced(run: &crate::sim::Run<'_>) -> (String, SimConfig) {
    let (start, scheduler, seed) = (run.start, run.sim.scheduler(), run.sim.seed());
    let episode = match scheduler {
        Scheduler::Sequential => format!("{} sequential", start.name),
        Scheduler::Random => format!("{} random seed {seed}", start.name),
    };
    let cfg = start
        .sim_config(
            SimConfig::builder()
                .scheduler(scheduler)
                .seed(seed)
                .record_trace(true),
        )
        .expect("the default budget and the start's goal are valid");
    (episode, cfg)
}

/// The first wrong decision of a failing episode, from its trace.
pub(super) fn first_failure(
    episode: &str,
    start: &World,
    trace: &crate::sim::Trace,
    outcome: Outcome,
) -> Failure {
    let executed: Vec<(Pos, Pos, Label)> = trace
        .moves
        .iter()
        .filter(|m| !m.disconnects)
        .map(|m| (m.from, m.to, m.dir))
        .collect();
    let mut worlds = vec![start.clone()];
    let mut w = start.clone();
    for &(from, _, dir) in &executed {
        // The simulator executed these moves, so they are legal.
        if w.make_move(from, dir).is_err() {
            break;
        }
        worlds.push(w.clone());
    }
    let n = worlds.len() - 1;
    let lead = n.saturating_sub(LEAD_IN);
    let before = worlds[lead].clone();
    let lead_in: Vec<(Pos, Label)> = executed[lead..].iter().map(|&(f, _, d)| (f, d)).collect();
    // Where a module that stands at `p` at the end stood at `lead`.
    let back = |mut p: Pos| {
        for &(from, to, _) in executed[lead..].iter().rev() {
            if p == to {
                p = from;
            }
        }
        p
    };
    let end = &worlds[n];
    let (kind, concerned_end, tag) = match outcome {
        Outcome::Disconnected { from, dir } => {
            (FailureKind::Disconnect { at: from, dir }, vec![from], 0)
        }
        Outcome::Stuck => {
            let movable = crate::lattice::movable(end);
            (
                FailureKind::Stuck {
                    movable: movable.clone(),
                },
                movable,
                1,
            )
        }
        _ => {
            let tail = n.saturating_sub(12);
            let mut movers: Vec<Pos> = executed[tail..].iter().map(|&(_, to, _)| to).collect();
            movers.sort();
            movers.dedup();
            movers.retain(|p| end.modules().contains(p));
            (
                FailureKind::Timeout {
                    movers: movers.clone(),
                },
                movers,
                2,
            )
        }
    };
    let mut concerned: Vec<Pos> = concerned_end.iter().map(|&p| back(p)).collect();
    concerned.extend(lead_in.iter().map(|&(f, _)| f));
    concerned.sort();
    concerned.dedup();
    concerned.truncate(26);
    let mut sig: Vec<WindowKey> = concerned_end.iter().map(|&p| end.window(p)).collect();
    sig.sort();
    Failure {
        episode: episode.to_string(),
        kind,
        moves: n as u64,
        before,
        lead_in,
        concerned,
        signature: (tag, sig),
    }
}
