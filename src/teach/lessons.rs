//! The lesson checks: a round's lessons verified (every turn order, as
//! `lrc verify`) before they are kept.

use super::*;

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

/// Checks the starts the teacher verifies on: what `lrc verify` accepts
/// ([`crate::verify::check_starts`]), and at most
/// [`crate::verify::NARROW_MODULES`] modules (the lessons read
/// configurations off a 128-bit search).
pub fn check_verify_starts(starts: &[crate::sim::Start]) -> Result<()> {
    crate::verify::check_starts(starts)?;
    if let Some(big) = starts
        .iter()
        .find(|s| s.world.modules().len() > crate::verify::NARROW_MODULES)
    {
        return Err(crate::diag::Diagnostic::file(
            &big.name,
            format!(
                "the start world has {} modules: teach verifies starts of at most {}",
                big.world.modules().len(),
                crate::verify::NARROW_MODULES
            ),
        )
        .into());
    }
    Ok(())
}

/// Every turn order on `starts` (as `lrc verify`): the verdicts, and the
/// teacher's answers for every module of each configuration where the table
/// goes wrong first: one from which success is still reachable but a
/// decision disconnects the robot or leads to a configuration from which it
/// is not, and every deadlocked configuration. Windows in `human` are not
/// asked.
pub fn verify_lessons(
    starts: &[crate::sim::Start],
    controller: &dyn Controller,
    teacher: &dyn Decider,
    human: &BTreeSet<WindowKey>,
    max_states: usize,
) -> Result<Verified> {
    use crate::verify::{explore, properties, Decisions, TrapKind};
    check_verify_starts(starts)?;
    let decisions = Decisions::new(controller);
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
