//! Teaching: demonstrations where the compiled table fails (the idea of
//! DAgger, Ross, Gordon and Bagnell 2011, with demonstration files as the
//! data set, so that every label stays readable and reviewable).
//!
//! - [`record`]: an episode of any controller, or a teacher's answer, as
//!   demonstration text.
//! - [`examine`]: the table's episodes on a start set (both schedulers,
//!   seeds), each failing one's first wrong decision, the hazard windows,
//!   and, given a teacher, every visited decision where the teacher would
//!   do otherwise.
//! - [`stubs`]: one demonstration stub per distinct failure, for a person.
//! - [`teach`]: the loop: compile, examine, record the teacher's answers as
//!   demonstrations, recompile, round after round.
//!
//! A key design decision is that the teacher never overrides a person: a
//! window a human demonstration labels is never taught, and where the
//! teacher's decision differs from the human label the disagreement is
//! reported as a conflict (a teacher must be consistent with the
//! demonstrations it extends, or the mixture walks neither gait).

pub mod record;

use std::collections::{BTreeMap, BTreeSet};

use rayon::prelude::*;

use crate::compile::{CompileConfig, Compiled};
use crate::dataset::TrainingSet;
use crate::demo::DemoSet;
use crate::diag::{Result, Source};
use crate::lattice::{check_local, check_move, Cell, Label, Pos, World};
use crate::progress::Progress;
use crate::runtime::{Controller, WindowKey};
use crate::sim::{
    for_start, run_episode_observed, Decider, Grid, Outcome, RunMatrix, Scheduler, SimConfig,
    Turns,
};

use record::{Recording, Step};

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
}

/// How many moves before a failure a stub starts.
pub const LEAD_IN: usize = 3;

/// What the table's effective decision is: a blocked move moves nothing.
fn effective(key: WindowKey, label: Label) -> Label {
    if label == Label::Stay
        || check_local(|dx, dy| key.at(dx, dy).unwrap_or(Cell::Empty), label).is_err()
    {
        Label::Stay
    } else {
        label
    }
}

/// What the teacher says of one decision of the table.
enum Answer {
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
fn ask(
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
    let controller = table.controller();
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
            let (scheduler, seed) = (run.sim.scheduler(), run.sim.seed());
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
                run_episode_observed(&start.world, &controller, &cfg, |grid, at, key, label| {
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
    ex.hazards = crate::check::check(table, &windows)
        .hazards
        .values()
        .map(Vec::len)
        .sum();
    Ok(ex)
}

/// What the verifier says of the table on the small starts, and the
/// teacher's lessons there.
#[derive(Clone, Debug, Default)]
pub struct Verified {
    /// Starts where safety and progress are both proved.
    pub clean: usize,
    pub starts: usize,
    /// Lessons on the configurations where the table goes wrong under some
    /// turn order, one per window.
    pub lessons: Vec<Lesson>,
    /// Decisions there where the teacher's own move would disconnect.
    pub teacher_cuts: usize,
    /// Decisions there the teacher has no answer for.
    pub teacher_silent: usize,
}

/// Every turn order on `starts` (as `lrc verify`): the verdicts, and the
/// teacher's answers for every module of each configuration where the table
/// goes wrong first: one from which success is still reachable but a
/// decision disconnects the robot or leads to a configuration from which it
/// is not, and every deadlocked configuration. Windows in `human` are not
/// asked.
pub fn verify_lessons(
    starts: &[crate::sim::Start],
    table: &crate::rules::Table,
    teacher: &dyn Decider,
    human: &BTreeSet<WindowKey>,
    max_states: usize,
) -> Result<Verified> {
    use crate::verify::{explore, properties, Decisions, TrapKind};
    crate::verify::check_starts(starts)?;
    let controller = table.controller();
    let decisions = Decisions::new(&controller);
    // Per start: clean, the lessons, the teacher's cuts and silences.
    type PerStart = (bool, Vec<Lesson>, usize, usize);
    let per_start: Vec<Result<PerStart>> = starts
        .par_iter()
        .map(|start| {
            let mut turns = teacher
                .begin(&start.world, start.goal_dx)
                .map_err(|e| for_start(e, &start.name))?;
            let ex = explore(&start.world, &decisions, start.goal_dx, max_states, |_| {})
                .expect("check_starts refused starts that do not encode");
            let props = properties(&ex);
            let clean = ex.complete() && ex.disconnections.is_empty() && props.doomed() == 0;
            // The configurations where the table goes wrong first.
            let mut wrong: BTreeSet<u32> = ex
                .disconnections
                .iter()
                .map(|d| d.state)
                .filter(|&s| props.can_succeed[s as usize])
                .collect();
            for i in 0..ex.expanded {
                if props.can_succeed[i]
                    && ex.edges(i).iter().any(|&t| !props.can_succeed[t as usize])
                {
                    wrong.insert(i as u32);
                }
            }
            for t in props.traps.iter().filter(|t| t.kind == TrapKind::Deadlock) {
                wrong.extend(t.states.iter().copied());
            }
            let mut lessons = Vec::new();
            let (mut cuts, mut silent) = (0, 0);
            let mut asked = BTreeSet::new();
            for &i in &wrong {
                let config = ex.config(i);
                let world = config.world(&ex.space);
                let grid = Grid::new(&world);
                for at in config.positions() {
                    let key = ex.space.window(config, at);
                    if human.contains(&key) || !asked.insert(key) {
                        continue;
                    }
                    let mine = effective(key, controller.decide(key));
                    let step = match ask(&mut *turns, &grid, key, &world, at, mine) {
                        Answer::Agrees => continue,
                        Answer::Silent => {
                            silent += 1;
                            continue;
                        }
                        Answer::Cuts => {
                            cuts += 1;
                            continue;
                        }
                        Answer::Lesson(step) => step,
                    };
                    lessons.push(Lesson {
                        key,
                        world: world.clone(),
                        at,
                        table: mine,
                        teacher: step,
                        episode: format!("{} (every turn order, configuration {i})", start.name),
                        moves: 0,
                    });
                }
            }
            Ok((clean, lessons, cuts, silent))
        })
        .collect();
    let mut out = Verified {
        starts: starts.len(),
        ..Verified::default()
    };
    let mut seen = BTreeSet::new();
    for one in per_start {
        let (clean, lessons, cuts, silent) = one?;
        out.clean += usize::from(clean);
        out.teacher_cuts += cuts;
        out.teacher_silent += silent;
        out.lessons
            .extend(lessons.into_iter().filter(|l| seen.insert(l.key)));
    }
    Ok(out)
}

/// The first wrong decision of a failing episode, from its trace.
fn first_failure(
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

/// One stub per distinct failure (by kind and the concerned modules'
/// windows), as `(file name, text)`: the world a few moves before the
/// failure as the start, letters on the modules concerned, the failure and
/// the table's moves from there in comments, no moves: a person completes
/// it with the right ones.
pub fn stubs(failures: &[Failure], table_name: &str) -> Result<Vec<(String, String)>> {
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    for f in failures {
        if !seen.insert(f.signature.clone()) {
            continue;
        }
        let k = out.len() + 1;
        let names: BTreeMap<char, Pos> = f
            .concerned
            .iter()
            .enumerate()
            .map(|(i, &p)| ((b'A' + i as u8) as char, p))
            .collect();
        let letter = |p: Pos| {
            names
                .iter()
                .find(|(_, &q)| q == p)
                .map(|(c, _)| c.to_string())
                .unwrap_or_else(|| p.to_string())
        };
        let mut text = format!(
            "// Stub written by `lrc teach` for the table {table_name}: complete it\n\
             // with the moves a demonstrator would make here (lettered modules\n\
             // only), then add it to the demonstrations.\n\
             // The failure: {}.\n",
            f.describe()
        );
        if !f.lead_in.is_empty() {
            // Follow the lettered modules through the lead-in moves.
            let mut at: BTreeMap<Pos, String> =
                names.iter().map(|(c, &p)| (p, c.to_string())).collect();
            let mut shown = Vec::new();
            for &(from, dir) in &f.lead_in {
                let who = at.remove(&from).unwrap_or_else(|| letter(from));
                shown.push(format!("{who} {dir}"));
                at.insert(from.step(dir), who);
            }
            text.push_str(&format!(
                "// The table's moves from this start: {}.\n",
                shown.join(", ")
            ));
        }
        let name = format!("stub-{k:03}");
        text.push_str(&format!(
            "demo {name}\n  start\n{}  // your moves here\nend\n",
            crate::demo::draw(&f.before, &names)
                .lines()
                .map(|l| format!("    {l}\n"))
                .collect::<String>()
        ));
        crate::demo::check_source(&Source::new(format!("{name}.demo"), text.clone()), 0)?;
        out.push((format!("{name}.demo"), text));
    }
    Ok(out)
}

/// The lessons of a round as one demonstration file's text: one
/// demonstration per lesson (the configuration, the teacher's answer for
/// the lettered module), the teacher and the episode in comments.
pub fn lessons_text(
    lessons: &[Lesson],
    teacher: &str,
    round: usize,
    command: Option<&str>,
) -> Result<String> {
    let mut out = format!(
        "// Taught by `lrc teach` in round {round}: the answers of the teacher {teacher}\n\
         // on configurations the compiled table's own episodes visit, where the\n\
         // table decided otherwise. Checked like any demonstration.\n\n{}\n",
        crate::demo::Author::header(teacher, Some(round as u32), command)
    );
    for (i, l) in lessons.iter().enumerate() {
        let teacher_says = match l.teacher {
            Step::Move { dir, .. } | Step::Decide { dir, .. } => dir.name(),
            Step::Stay { .. } => "STAY",
        };
        let rec = Recording {
            name: format!("taught-{round}-{}", i + 1),
            comments: vec![format!(
                "{} after {} moves: the table decides {}, the teacher {teacher_says}.",
                l.episode,
                l.moves,
                l.table.name()
            )],
            start: l.world.clone(),
            steps: vec![l.teacher],
            decisions_only: false,
            corrections: false,
            taught_by: None,
        };
        out.push_str(&rec.to_demo_text()?);
        out.push('\n');
    }
    Ok(out)
}

/// Where the teacher's decision contradicts a human label: the window, the
/// human label, the teacher's.
pub fn contradictions(
    human: &TrainingSet,
    teacher: &dyn Controller,
) -> Vec<(WindowKey, Label, Label)> {
    let mut out = BTreeMap::new();
    for s in &human.samples {
        let theirs = effective(s.key, teacher.decide(s.key));
        if theirs != effective(s.key, s.label) {
            out.entry(s.key).or_insert((s.label, theirs));
        }
    }
    out.into_iter().map(|(k, (h, t))| (k, h, t)).collect()
}

/// The world in which a sample of `set` was labelled (its module at
/// `origin.at` sees `key` there): the world before the move, after it, or
/// after the moves that precede a decision.
fn sample_world(set: &DemoSet, origin: &crate::dataset::Origin, key: WindowKey) -> Option<World> {
    let demo = set.demos.get(origin.demo)?;
    let i = origin.move_index;
    let after = |n: usize| match n {
        0 => Some(demo.start.clone()),
        n => demo.moves.get(n - 1).map(|m| m.after.clone()),
    };
    [
        demo.moves.get(i).map(|m| m.before.clone()),
        demo.moves.get(i).map(|m| m.after.clone()),
        after(i),
    ]
    .into_iter()
    .flatten()
    .find(|w| w.modules().contains(&origin.at) && w.window(origin.at) == key)
}

/// The teacher's answers in the windows of `contradictions` (window,
/// people's label, the teacher's), as a `corrections` file for a person to
/// review: one demonstration per window (the world where people labelled
/// it, the module lettered, the teacher's decision), people's label and
/// where it is written in comments. A window where the teacher's move
/// would disconnect the robot is not proposed. A person keeps the corrections they accept and
/// deletes the rest; each kept one supersedes every other label of its
/// window. The text and how many it proposes; `None` when there is nothing
/// to propose.
pub fn corrections_text(
    set: &DemoSet,
    human: &TrainingSet,
    contradictions: &[(WindowKey, Label, Label)],
    teacher: &str,
    command: Option<&str>,
) -> Result<Option<(String, usize)>> {
    let mut out = format!(
        "// Corrections proposed by `lrc teach --corrections`: the teacher {teacher}\n\
         // decides otherwise than people in these windows. Review each: keep a\n\
         // demonstration to accept the teacher's answer (it then supersedes every\n\
         // other label of its window), delete it to keep people's label.\n\n{}\n",
        crate::demo::Author::header(teacher, None, command)
    );
    let mut n = 0;
    for &(key, _, theirs) in contradictions {
        let Some((sample, world)) = human.samples.iter().filter(|s| s.key == key).find_map(|s| {
            sample_world(set, &s.origin, key).map(|w| (s, w))
        }) else {
            continue;
        };
        let at = sample.origin.at;
        if theirs != Label::Stay && check_move(&world, at, theirs).is_err() {
            continue;
        }
        n += 1;
        let people = sample.label;
        let demo = &set.demos[sample.origin.demo];
        let step = if theirs == Label::Stay {
            Step::Stay { at }
        } else {
            Step::Decide { at, dir: theirs }
        };
        let rec = Recording {
            name: format!("correction-{n}"),
            comments: vec![format!(
                "{} ({}) labels this window {people} (move {}); the teacher decides {theirs}.",
                demo.name,
                set.file_of(demo).path,
                sample.origin.move_index + 1
            )],
            start: world,
            steps: vec![step],
            decisions_only: true,
            corrections: true,
            taught_by: None,
        };
        out.push_str(&rec.to_demo_text()?);
        out.push('\n');
    }
    Ok((n > 0).then_some((out, n)))
}

/// Settings of the teaching loop. Build with [`TeachConfig::builder`];
/// every part has a documented default.
#[derive(Clone, Debug)]
pub struct TeachConfig {
    compile: CompileConfig,
    exam: RunMatrix,
    rounds: usize,
    target: f64,
    max_lessons: usize,
    verify: Vec<crate::sim::Start>,
    verify_max_states: usize,
    base: Vec<crate::sim::Start>,
    standing: Vec<Standing>,
    taught_dir: String,
    command: Option<String>,
}

impl TeachConfig {
    /// The defaults around how each round compiles.
    pub fn builder(compile: CompileConfig) -> TeachConfigBuilder {
        let exam = RunMatrix::builder(compile.matrix().starts().clone())
            .sequential_and_random(10)
            .build()
            .expect("ten seeds are valid");
        TeachConfigBuilder(TeachConfig {
            compile,
            exam,
            rounds: 5,
            target: 0.95,
            max_lessons: 400,
            verify: Vec::new(),
            verify_max_states: 200_000,
            base: Vec::new(),
            standing: Vec::new(),
            taught_dir: "demos/taught".to_string(),
            command: None,
        })
    }

    /// How each round compiles.
    pub fn compile(&self) -> &CompileConfig {
        &self.compile
    }

    /// The examination's episodes.
    pub fn exam(&self) -> &RunMatrix {
        &self.exam
    }

    pub fn rounds(&self) -> usize {
        self.rounds
    }

    pub fn target(&self) -> f64 {
        self.target
    }

    pub fn max_lessons(&self) -> usize {
        self.max_lessons
    }

    pub fn verify(&self) -> &[crate::sim::Start] {
        &self.verify
    }

    pub fn verify_max_states(&self) -> usize {
        self.verify_max_states
    }

    pub fn base(&self) -> &[crate::sim::Start] {
        &self.base
    }

    pub fn taught_dir(&self) -> &str {
        &self.taught_dir
    }

    pub fn standing(&self) -> &[Standing] {
        &self.standing
    }
}

/// Builds a [`TeachConfig`]; [`TeachConfigBuilder::build`] checks the
/// numbers.
#[derive(Clone, Debug)]
pub struct TeachConfigBuilder(TeachConfig);

impl TeachConfigBuilder {
    /// The examination's episodes. Default: the compile matrix's starts,
    /// the sequential scheduler and the random one with seeds 0..10.
    pub fn exam(mut self, exam: RunMatrix) -> Self {
        self.0.exam = exam;
        self
    }

    /// The command line written into every taught file's `taught by`
    /// header (`command …`). Default none.
    pub fn command(mut self, command: impl Into<String>) -> Self {
        self.0.command = Some(command.into());
        self
    }

    /// Rounds of teaching at most. Default 5.
    pub fn rounds(mut self, rounds: usize) -> Self {
        self.0.rounds = rounds;
        self
    }

    /// Stop when both schedulers succeed on at least this share of their
    /// episodes, in 0..=1. Default 0.95.
    pub fn target(mut self, target: f64) -> Self {
        self.0.target = target;
        self
    }

    /// Lessons recorded per round at most (the first in job order, the
    /// episodes' before the verifier's), at least 1. Default 400.
    pub fn max_lessons(mut self, max_lessons: usize) -> Self {
        self.0.max_lessons = max_lessons;
        self
    }

    /// Small starts verified under every turn order each round, whose
    /// configurations where the table goes wrong are taught too. Default
    /// none.
    pub fn verify(mut self, starts: Vec<crate::sim::Start>) -> Self {
        self.0.verify = starts;
        self
    }

    /// States per start of those searches, at least 1. Default 200 000.
    pub fn verify_max_states(mut self, states: usize) -> Self {
        self.0.verify_max_states = states;
        self
    }

    /// Starts whose sequential episode of the teacher is recorded before
    /// round 0 as a `decisions only` demonstration (`base-NAME.demo`): a
    /// base consistent with the teacher. Default none.
    pub fn base(mut self, starts: Vec<crate::sim::Start>) -> Self {
        self.0.base = starts;
        self
    }

    /// Labels proposed every round where the table decides otherwise,
    /// before the episodes' lessons (windows people labelled excepted).
    /// Default none.
    pub fn standing(mut self, standing: Vec<Standing>) -> Self {
        self.0.standing = standing;
        self
    }

    /// Where the taught files are written (their provenance in the table).
    /// Default `demos/taught`.
    pub fn taught_dir(mut self, dir: impl Into<String>) -> Self {
        self.0.taught_dir = dir.into();
        self
    }

    /// The settings, or a usage error for a target outside 0..=1 or a
    /// zero lesson or state budget.
    pub fn build(self) -> Result<TeachConfig> {
        let c = &self.0;
        if !(0.0..=1.0).contains(&c.target) {
            return Err(crate::diag::Error::usage(format!(
                "the teaching target is a share of episodes in 0..=1, not {}",
                c.target
            )));
        }
        if c.max_lessons == 0 || c.verify_max_states == 0 {
            return Err(crate::diag::Error::usage(
                "the lessons per round and the states per verified start must be at least 1",
            ));
        }
        Ok(self.0)
    }
}

/// One round: the table compiled from the demonstrations so far and how it
/// did.
#[derive(Clone, Debug)]
pub struct Round {
    pub round: usize,
    /// Labels from people and from the teacher in this round's training set.
    pub human_labels: usize,
    pub taught_labels: usize,
    pub exam: Examination,
    /// The verifier's verdicts on the small starts (when any are given).
    pub verified: Option<Verified>,
    /// Labels people gave that yield to the teacher's decisions (inferred
    /// STAY samples, see `TrainingSet::from_demos`).
    pub yielded: usize,
    /// Standing labels ([`TeachConfig::standing`]) this round's table
    /// decides otherwise.
    pub standing_missed: usize,
    /// Lessons recorded after this round's examination.
    pub added: usize,
    /// The round's taught files `(name, text)`: round 0's base recordings,
    /// then each round's lessons.
    pub taught: Vec<(String, String)>,
}

/// Runs the loop: round 0 compiles `human`; each later round adds the
/// teacher's lessons on the previous table's episodes as demonstrations and
/// recompiles. `on_round` sees each round as it finishes (to print it).
pub fn teach(
    human: &DemoSet,
    teacher: &dyn Decider,
    teacher_name: &str,
    cfg: &TeachConfig,
    progress: &dyn Progress,
    mut on_round: impl FnMut(&Round),
) -> Result<(Vec<Round>, Compiled)> {
    // Windows people label by a move or a decision are never taught; a
    // window only an inferred STAY labels may be (the teacher's decision
    // then takes precedence, see `TrainingSet::from_demos`).
    let human_keys = TrainingSet::explicit_keys(human);
    let mut demos = human.clone();
    let mut rounds = Vec::new();
    let mut round = 0;
    let add = |demos: &mut DemoSet, name: &str, text: &str| -> Result<()> {
        let source = Source::new(
            format!("{}/{name}", cfg.taught_dir.trim_end_matches('/')),
            text.to_string(),
        );
        let file = demos.files.len();
        let (author, checked) = crate::demo::check_file(&source, file)?;
        demos.files.push(crate::demo::DemoFile {
            path: source.path.clone(),
            sha256: crate::demo::sha256_hex(text.as_bytes()),
            author,
        });
        demos.demos.extend(checked);
        Ok(())
    };
    let mut base_files = Vec::new();
    for start in &cfg.base {
        let sim = start.sim_config(
            SimConfig::builder()
                .scheduler(Scheduler::Sequential)
                .record_trace(true),
        )?;
        let name = record::default_name(start, &sim);
        let (text, _, _) = record::record_decisions(
            &name,
            teacher_name,
            (Some(0), cfg.command.as_deref()),
            teacher,
            start,
            &sim,
        )?;
        let file = format!("base-{name}.demo");
        add(&mut demos, &file, &text)?;
        base_files.push((file, text));
    }
    loop {
        let compiled = crate::compile::compile(&demos, &cfg.compile, progress)?;
        let set = TrainingSet::from_demos(&demos);
        let human_labels = set
            .samples
            .iter()
            .filter(|s| demos.by_people(s.origin.demo))
            .count();
        let exam = examine(
            &cfg.exam,
            &compiled.table,
            Some(teacher),
            &human_keys,
            progress,
        )?;
        let verified = if cfg.verify.is_empty() {
            None
        } else {
            Some(verify_lessons(
                &cfg.verify,
                &compiled.table,
                teacher,
                &human_keys,
                cfg.verify_max_states,
            )?)
        };
        let yielded = TrainingSet::yields(&demos)
            .iter()
            .filter(|y| y.origin.demo < human.demos.len() && y.to.demo >= human.demos.len())
            .count();
        let share = |t: (usize, usize)| {
            if t.1 == 0 {
                1.0
            } else {
                t.0 as f64 / t.1 as f64
            }
        };
        // The verifier only finds lessons: the target is the episodes'
        // (a teacher such as rules/eastward.lr is not clean under every
        // turn order itself).
        let standing = standing_lessons(&cfg.standing, &compiled.table, &human_keys);
        let done = share(exam.sequential) >= cfg.target
            && share(exam.random) >= cfg.target
            && standing.is_empty();
        let mut r = Round {
            round,
            human_labels,
            taught_labels: set.samples.len() - human_labels,
            exam,
            verified,
            yielded,
            standing_missed: standing.len(),
            added: 0,
            taught: std::mem::take(&mut base_files),
        };
        let mut all: Vec<Lesson> = standing;
        let seen: BTreeSet<WindowKey> = all.iter().map(|l| l.key).collect();
        all.extend(r.exam.lessons.iter().filter(|l| !seen.contains(&l.key)).cloned());
        if let Some(v) = &r.verified {
            let seen: BTreeSet<WindowKey> = all.iter().map(|l| l.key).collect();
            all.extend(v.lessons.iter().filter(|l| !seen.contains(&l.key)).cloned());
        }
        if done || round >= cfg.rounds || all.is_empty() {
            on_round(&r);
            rounds.push(r);
            return Ok((rounds, compiled));
        }
        let lessons: Vec<Lesson> = all.into_iter().take(cfg.max_lessons).collect();
        let text = lessons_text(&lessons, teacher_name, round + 1, cfg.command.as_deref())?;
        let name = format!("round-{:02}.demo", round + 1);
        add(&mut demos, &name, &text)?;
        r.added = lessons.len();
        r.taught.push((name, text));
        on_round(&r);
        rounds.push(r);
        round += 1;
    }
}

/// The standing labels `table` decides otherwise (its effective decision:
/// a blocked move is STAY), as lessons; windows in `human` are skipped.
fn standing_lessons(
    standing: &[Standing],
    table: &crate::rules::Table,
    human: &BTreeSet<WindowKey>,
) -> Vec<Lesson> {
    let controller = table.controller();
    standing
        .iter()
        .filter(|s| !human.contains(&s.key))
        .filter_map(|s| {
            let mine = effective(s.key, controller.decide(s.key));
            (mine != s.label).then(|| Lesson {
                key: s.key,
                world: s.world.clone(),
                at: s.at,
                table: mine,
                teacher: if s.label == Label::Stay {
                    Step::Stay { at: s.at }
                } else {
                    Step::Decide {
                        at: s.at,
                        dir: s.label,
                    }
                },
                episode: s.source.clone(),
                moves: 0,
            })
        })
        .collect()
}

/// The learning curve: success per round under each scheduler (and the
/// hazard windows), as SVG.
pub fn curve_svg(rounds: &[Round]) -> String {
    let (w, h, left, top, plot_w, plot_h) = (560.0, 300.0, 60.0, 30.0, 440.0, 200.0);
    let mut svg = crate::svg::Svg::new(w, h);
    svg.text(
        w / 2.0,
        18.0,
        13.0,
        "middle",
        "lrc teach: success per round",
    );
    svg.rect(left, top, plot_w, plot_h, "none", "#888");
    let n = rounds.len().max(2) - 1;
    let x = |i: usize| left + plot_w * i as f64 / n as f64;
    let y = |share: f64| top + plot_h * (1.0 - share);
    for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
        svg.text(
            left - 6.0,
            y(t) + 4.0,
            10.0,
            "end",
            &format!("{:.0}%", t * 100.0),
        );
    }
    for (i, r) in rounds.iter().enumerate() {
        svg.text(
            x(i),
            top + plot_h + 16.0,
            10.0,
            "middle",
            &r.round.to_string(),
        );
    }
    svg.text(
        left + plot_w / 2.0,
        top + plot_h + 34.0,
        11.0,
        "middle",
        "round",
    );
    let share = |t: (usize, usize)| {
        if t.1 == 0 {
            0.0
        } else {
            t.0 as f64 / t.1 as f64
        }
    };
    type Series<'a> = (&'a str, &'a str, fn(&Round) -> (usize, usize));
    let series: [Series; 2] = [
        ("sequential", "#1f77b4", |r| r.exam.sequential),
        ("random", "#d62728", |r| r.exam.random),
    ];
    for (k, &(name, colour, tally)) in series.iter().enumerate() {
        let f = |r: &Round| share(tally(r));
        for i in 1..rounds.len() {
            svg.line(
                x(i - 1),
                y(f(&rounds[i - 1])),
                x(i),
                y(f(&rounds[i])),
                colour,
                2.0,
            );
        }
        for (i, r) in rounds.iter().enumerate() {
            svg.rect(x(i) - 3.0, y(f(r)) - 3.0, 6.0, 6.0, colour, colour);
        }
        let ly = top + 14.0 + 16.0 * k as f64;
        svg.rect(left + plot_w + 8.0, ly - 8.0, 10.0, 10.0, colour, colour);
        svg.text(left + plot_w + 22.0, ly, 10.0, "start", name);
    }
    svg.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::ModelKind;

    #[test]
    fn the_settings_refuse_a_target_beyond_one_and_empty_budgets() {
        let compile = CompileConfig::builder(ModelKind::Svm).build().unwrap();
        let cfg = TeachConfig::builder(compile.clone()).build().unwrap();
        assert_eq!((cfg.rounds(), cfg.max_lessons()), (5, 400));
        assert_eq!(cfg.taught_dir(), "demos/taught");
        // The examination defaults to the compile's starts with ten seeds.
        assert_eq!(cfg.exam().seeds(), 10);
        assert_eq!(
            cfg.exam().starts().len(),
            compile.matrix().starts().len()
        );
        for bad in [
            TeachConfig::builder(compile.clone()).target(1.5),
            TeachConfig::builder(compile.clone()).target(f64::NAN),
            TeachConfig::builder(compile.clone()).max_lessons(0),
            TeachConfig::builder(compile.clone()).verify_max_states(0),
        ] {
            assert!(bad.build().is_err());
        }
    }
}
