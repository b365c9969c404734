//! The loop: compile, examine, record the teacher's answers as
//! demonstrations, recompile, round after round.

use super::*;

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
    // The round before: its score, its table, and how many files and
    // demonstrations it compiled (to withdraw the lessons added after it).
    let mut before: Option<(f64, Compiled, usize, usize)> = None;
    // The lessons added after the round before, to halve on a rejection.
    let mut pending: Vec<Lesson> = Vec::new();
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
        let score = share(exam.sequential) + share(exam.random);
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
            rejected: false,
            retried: 0,
        };
        if let Some((best, _, files, demos_before)) = &before {
            if score < *best {
                // Withdraw the lessons: the round before's file goes, or
                // comes back with the first half of them.
                demos.files.truncate(*files);
                demos.demos.truncate(*demos_before);
                r.rejected = true;
                let last = rounds.last_mut().expect("a round before");
                let last: &mut Round = last;
                last.taught.truncate(last.taught.len().saturating_sub(1));
                last.added = 0;
                if pending.len() > 1 {
                    pending.truncate(pending.len() / 2);
                    let text = lessons_text(&pending, teacher_name, round, cfg.command.as_deref())?;
                    let name = format!("round-{round:02}.demo");
                    add(&mut demos, &name, &text)?;
                    last.added = pending.len();
                    last.taught.push((name, text));
                    r.retried = pending.len();
                    on_round(&r);
                    continue;
                }
                on_round(&r);
                rounds.push(r);
                let (_, compiled, _, _) = before.expect("checked above");
                return Ok((rounds, compiled));
            }
        }
        let mut all: Vec<Lesson> = standing;
        let seen: BTreeSet<WindowKey> = all.iter().map(|l| l.key).collect();
        all.extend(r.exam.lessons.iter().filter(|l| !seen.contains(&l.key)).cloned());
        if cfg.repair && !done && round < cfg.rounds {
            let seen: BTreeSet<WindowKey> = all.iter().map(|l| l.key).collect();
            let repairs = repair_lessons(
                &cfg.exam,
                &compiled.table,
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
            return Ok((rounds, compiled));
        }
        let lessons: Vec<Lesson> = all.into_iter().take(cfg.max_lessons).collect();
        before = Some((score, compiled, demos.files.len(), demos.demos.len()));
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
