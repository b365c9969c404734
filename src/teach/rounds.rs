//! The loop: compile, examine, record the teacher's answers as
//! demonstrations, recompile, round after round.

use super::*;
use std::collections::VecDeque;

use crate::memo::Memoized;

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
    /// This round's table did worse on the examination than the round
    /// before, so the lessons that made it were withdrawn: the round is
    /// tried again with the first half of them (`retried` lessons, the
    /// repairs found first), or, with one lesson left, the loop stopped
    /// with the round before's table (`retried` 0).
    pub rejected: bool,
    pub retried: usize,
    /// The rejected round's lessons are tried one at a time
    /// ([`Withdraw::OneByOne`]), from the first.
    pub retried_one_by_one: bool,
    /// One lesson tried with those kept so far, and whether it stays.
    pub one_by_one: Option<OneByOne>,
}

/// A step of trying a withdrawn round's lessons one at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OneByOne {
    /// The lesson tried, counted from 1, of how many.
    pub lesson: usize,
    pub of: usize,
    /// How many were kept before it (and tried with it).
    pub with: usize,
    /// The round with it did no worse than the best so far: it stays.
    pub kept: bool,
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
        add_source(demos, &source)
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
    // The round before: its score, its table (none when rounds examine the
    // model), and how many files and demonstrations it learned from (to
    // withdraw the lessons added after it).
    let mut before: Option<(f64, Option<Compiled>, usize, usize)> = None;
    // The lessons added after the round before, to halve on a rejection.
    let mut pending: Vec<Lesson> = Vec::new();
    // With `Withdraw::OneByOne`, after a rejection: the lessons being tried
    // one at a time.
    let mut trial: Option<Trial> = None;
    let context = Context {
        cfg,
        teacher,
        human,
        human_keys: &human_keys,
        progress,
    };
    loop {
        let mut ev = context.evaluate(&demos, round, std::mem::take(&mut base_files))?;
        if let Some(t) = trial.as_mut() {
            // A lesson tried with the ones kept so far: kept if the round
            // does no worse than the best so far, then withdrawn either way
            // until the next is added (or the round ends).
            let (_, _, files, demos_before) = before.as_ref().expect("a trial follows a round");
            demos.files.truncate(*files);
            demos.demos.truncate(*demos_before);
            let last: &mut Round = rounds.last_mut().expect("a round before");
            last.taught.truncate(last.taught.len().saturating_sub(1));
            last.added = 0;
            let lesson = t.trying.take().expect("a lesson is being tried");
            let kept = ev.score >= t.best;
            ev.round.one_by_one = Some(OneByOne {
                lesson: t.tried + 1,
                of: t.tried + 1 + t.queue.len(),
                with: t.kept.len(),
                kept,
            });
            t.tried += 1;
            on_round(&ev.round);
            let dropped = if kept {
                t.kept.push(lesson);
                t.best = ev.score;
                t.accepted = Some(ev);
                None
            } else {
                Some(ev.round)
            };
            if let Some(next) = t.queue.pop_front() {
                t.trying = Some(next.clone());
                let mut set = t.kept.clone();
                set.push(next);
                let text = lessons_text(&set, teacher_name, round, cfg.command.as_deref())?;
                let name = format!("round-{round:02}.demo");
                add(&mut demos, &name, &text)?;
                let last: &mut Round = rounds.last_mut().expect("a round before");
                last.added = set.len();
                last.taught.push((name, text));
                continue;
            }
            let t = trial.take().expect("checked above");
            let Some(accepted) = t.accepted else {
                // No lesson alone did better: stop with the round before's.
                let (_, compiled, _, _) = before.expect("checked above");
                let mut r = dropped.expect("no lesson was kept, this one neither");
                r.rejected = true;
                rounds.push(r);
                return Ok((rounds, distilled(compiled, &demos, cfg, progress)?));
            };
            let text = lessons_text(&t.kept, teacher_name, round, cfg.command.as_deref())?;
            let name = format!("round-{round:02}.demo");
            add(&mut demos, &name, &text)?;
            let last: &mut Round = rounds.last_mut().expect("a round before");
            last.added = t.kept.len();
            last.taught.push((name, text));
            ev = accepted;
            ev.round.one_by_one = None;
        } else if let Some((best, _, files, demos_before)) = &before {
            if ev.score < *best {
                // Withdraw the lessons: the round before's file goes, or
                // comes back with the first half of them, or (one by one)
                // with the first of them alone.
                demos.files.truncate(*files);
                demos.demos.truncate(*demos_before);
                let mut r = ev.round;
                r.rejected = true;
                let last: &mut Round = rounds.last_mut().expect("a round before");
                last.taught.truncate(last.taught.len().saturating_sub(1));
                last.added = 0;
                if pending.len() > 1 {
                    let first = match cfg.withdraw {
                        Withdraw::Halve => pending.len() / 2,
                        Withdraw::OneByOne => 1,
                    };
                    let queue: VecDeque<Lesson> = pending.drain(first..).collect();
                    let text = lessons_text(&pending, teacher_name, round, cfg.command.as_deref())?;
                    let name = format!("round-{round:02}.demo");
                    add(&mut demos, &name, &text)?;
                    last.added = pending.len();
                    last.taught.push((name, text));
                    r.retried = pending.len();
                    if cfg.withdraw == Withdraw::OneByOne {
                        r.retried_one_by_one = true;
                        trial = Some(Trial {
                            kept: Vec::new(),
                            trying: pending.pop(),
                            queue,
                            tried: 0,
                            best: *best,
                            accepted: None,
                        });
                    }
                    on_round(&r);
                    continue;
                }
                on_round(&r);
                rounds.push(r);
                // The demonstrations are the round before's again.
                let (_, compiled, _, _) = before.expect("checked above");
                return Ok((rounds, distilled(compiled, &demos, cfg, progress)?));
            }
        }
        let Evaluated {
            examined,
            round: mut r,
            score,
            done,
            standing,
        } = ev;
        let gait = examined.controller();
        let mut all: Vec<Lesson> = standing;
        let seen: BTreeSet<WindowKey> = all.iter().map(|l| l.key).collect();
        all.extend(r.exam.lessons.iter().filter(|l| !seen.contains(&l.key)).cloned());
        if cfg.repair && !done && round < cfg.rounds {
            let seen: BTreeSet<WindowKey> = all.iter().map(|l| l.key).collect();
            let repairs = repair_lessons(
                &cfg.exam,
                gait,
                &human_keys,
                cfg.max_lessons.saturating_sub(all.len()),
                progress,
            );
            all.extend(repairs.into_iter().filter(|l| !seen.contains(&l.key)));
        }
        if let Some(v) = &r.verified {
            let seen: BTreeSet<WindowKey> = all.iter().map(|l| l.key).collect();
            all.extend(v.lessons.iter().filter(|l| !seen.contains(&l.key)).cloned());
        }
        if done || round >= cfg.rounds || all.is_empty() {
            on_round(&r);
            rounds.push(r);
            return Ok((rounds, examined.distil(&demos, cfg, progress)?));
        }
        let lessons: Vec<Lesson> = all.into_iter().take(cfg.max_lessons).collect();
        before = Some((score, examined.compiled(), demos.files.len(), demos.demos.len()));
        let text = lessons_text(&lessons, teacher_name, round + 1, cfg.command.as_deref())?;
        pending = lessons.clone();
        let name = format!("round-{:02}.demo", round + 1);
        add(&mut demos, &name, &text)?;
        r.added = lessons.len();
        r.taught.push((name, text));
        on_round(&r);
        rounds.push(r);
        round += 1;
    }
}

/// What the loop needs to evaluate a round.
struct Context<'a> {
    cfg: &'a TeachConfig,
    teacher: &'a dyn Decider,
    human: &'a DemoSet,
    human_keys: &'a BTreeSet<WindowKey>,
    progress: &'a dyn Progress,
}

/// A round learned and examined, before its lessons are found.
struct Evaluated {
    examined: Examined,
    round: Round,
    /// The sum of both schedulers' success shares.
    score: f64,
    /// Both schedulers reached the target and no standing label is missed.
    done: bool,
    standing: Vec<Lesson>,
}

/// The lessons of a withdrawn round being tried one at a time.
struct Trial {
    kept: Vec<Lesson>,
    /// The lesson being tried (with `kept`), then the ones after it.
    trying: Option<Lesson>,
    queue: VecDeque<Lesson>,
    tried: usize,
    /// The best score so far: the round before's, then each kept set's.
    best: f64,
    /// The evaluation of `kept` (none until a lesson is kept).
    accepted: Option<Evaluated>,
}

impl Context<'_> {
    fn evaluate(
        &self,
        demos: &DemoSet,
        round: usize,
        taught: Vec<(String, String)>,
    ) -> Result<Evaluated> {
        let cfg = self.cfg;
        let examined = Examined::learn(demos, cfg, self.progress)?;
        let gait = examined.controller();
        let set = TrainingSet::from_demos(demos);
        let human_labels = set
            .samples
            .iter()
            .filter(|s| demos.by_people(s.origin.demo))
            .count();
        let exam = examined.examine(&cfg.exam, Some(self.teacher), self.human_keys, self.progress)?;
        let verified = if cfg.verify.is_empty() {
            None
        } else {
            Some(verify_lessons(
                &cfg.verify,
                gait,
                self.teacher,
                self.human_keys,
                cfg.verify_max_states,
            )?)
        };
        let people = self.human.demos.len();
        let yielded = TrainingSet::yields(demos)
            .iter()
            .filter(|y| y.origin.demo < people && y.to.demo >= people)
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
        let standing = standing_lessons(&cfg.standing, gait, self.human_keys);
        let done = share(exam.sequential) >= cfg.target
            && share(exam.random) >= cfg.target
            && standing.is_empty();
        let score = share(exam.sequential) + share(exam.random);
        let round = Round {
            round,
            human_labels,
            taught_labels: set.samples.len() - human_labels,
            exam,
            verified,
            yielded,
            standing_missed: standing.len(),
            added: 0,
            taught,
            rejected: false,
            retried: 0,
            retried_one_by_one: false,
            one_by_one: None,
        };
        Ok(Evaluated {
            examined,
            round,
            score,
            done,
            standing,
        })
    }
}

/// What one round examines: the table compiled from its demonstrations,
/// or only the model learned from them ([`Examine`]).
enum Examined {
    Table(Box<Compiled>, crate::rules::TableController),
    Model {
        /// The gait the table would run: the model behind the guard (as
        /// `compile` distils it), asked once per window.
        gait: Box<dyn Controller>,
        /// The model before the guard, for the hazard count.
        model: Box<Memoized<crate::learn::Model>>,
    },
}

impl Examined {
    fn learn(demos: &DemoSet, cfg: &TeachConfig, progress: &dyn Progress) -> Result<Examined> {
        Ok(match cfg.examine {
            Examine::Table => {
                let compiled = crate::compile::compile(demos, &cfg.compile, progress)?;
                let controller = compiled.table.controller();
                Examined::Table(Box::new(compiled), controller)
            }
            Examine::Model => {
                let model = crate::compile::learn(demos, &cfg.compile, progress)?;
                let gait: Box<dyn Controller> = if cfg.compile.guarded() {
                    Box::new(Memoized::new(crate::runtime::Guarded(model.clone())))
                } else {
                    Box::new(Memoized::new(model.clone()))
                };
                Examined::Model {
                    gait,
                    model: Box::new(Memoized::new(model)),
                }
            }
        })
    }

    fn controller(&self) -> &dyn Controller {
        match self {
            Examined::Table(_, controller) => controller,
            Examined::Model { gait, .. } => gait.as_ref(),
        }
    }

    fn examine(
        &self,
        exam: &RunMatrix,
        teacher: Option<&dyn Decider>,
        human: &BTreeSet<WindowKey>,
        progress: &dyn Progress,
    ) -> Result<Examination> {
        match self {
            Examined::Table(compiled, _) => examine(exam, &compiled.table, teacher, human, progress),
            // As a table's, the hazard windows are those where the model
            // fires a move the window cannot prove safe (the guard stops
            // them).
            Examined::Model { gait, model } => {
                examine_controller(exam, gait.as_ref(), model.as_ref(), teacher, human, progress)
            }
        }
    }

    /// The round's table, when it was compiled.
    fn compiled(self) -> Option<Compiled> {
        match self {
            Examined::Table(compiled, _) => Some(*compiled),
            Examined::Model { .. } => None,
        }
    }

    /// The round's table: compiled now when the round examined the model.
    fn distil(self, demos: &DemoSet, cfg: &TeachConfig, progress: &dyn Progress) -> Result<Compiled> {
        distilled(self.compiled(), demos, cfg, progress)
    }
}

/// `compiled`, or the table of `demos` when there is none yet.
fn distilled(
    compiled: Option<Compiled>,
    demos: &DemoSet,
    cfg: &TeachConfig,
    progress: &dyn Progress,
) -> Result<Compiled> {
    match compiled {
        Some(c) => Ok(c),
        None => crate::compile::compile(demos, &cfg.compile, progress),
    }
}

/// Checks `source` and adds it to `demos` as its next file (a round's
/// taught file, a round's answers), as `demo::load` would have read it.
pub fn add_source(demos: &mut DemoSet, source: &Source) -> Result<()> {
    let (entry, checked) = crate::demo::file_entry(source, demos.files.len())?;
    demos.files.push(entry);
    demos.demos.extend(checked);
    Ok(())
}

/// The standing labels `table` decides otherwise (its effective decision:
/// a blocked move is STAY), as lessons; windows in `human` are skipped.
pub(super) fn standing_lessons(
    standing: &[Standing],
    controller: &dyn Controller,
    human: &BTreeSet<WindowKey>,
) -> Vec<Lesson> {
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
