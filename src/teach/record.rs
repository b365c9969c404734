//! Demonstrations written by a program: an episode of any controller, or a
//! teacher's answer, as `.demo` text a person can read, review and edit.
//!
//! A key design decision is that the text is checked by the ordinary
//! checker before it is handed back ([`Recording::to_demo_text`] re-reads
//! it), so a recorded demonstration is exactly as trustworthy as a written
//! one, and only the modules that move (or are told to stay) get letters,
//! as a demonstrator would draw them. The demonstration language has 26
//! letters; a recording whose movers need more is cut into consecutive
//! demonstrations (`NAME`, `NAME-2`, …), each starting where the previous
//! one ended.

use std::collections::BTreeMap;

use crate::diag::{Error, Result, Source};
use crate::lattice::{Label, Pos, World};

/// One step of a recording.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// The module at `from` moves `dir` (a legal move).
    Move { from: Pos, dir: Label },
    /// The module at `at` stays (an explicit `A decides STAY`).
    Stay { at: Pos },
    /// The module at `at` decides `dir` (`A decides NE`): a label, no move.
    Decide { at: Pos, dir: Label },
}

/// A start world and what happens from it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Recording {
    /// The demonstration's name (letters, digits, `-`, `_`, `.`).
    pub name: String,
    /// Comment lines written above it (without `//`).
    pub comments: Vec<String>,
    pub start: World,
    pub steps: Vec<Step>,
    /// Written as `decisions only`: the moves infer no STAY for their
    /// neighbours, every label is a step (a teacher's recorded turns).
    pub decisions_only: bool,
    /// Written as `corrections` (which implies `decisions only`): each
    /// step supersedes the set's other labels of its window.
    pub corrections: bool,
    /// The file's `taught by` header ([`crate::demo::Author::header`]),
    /// written after the comments; `None` for a recording that is part of
    /// a file whose header is written once at its top.
    pub taught_by: Option<String>,
}

const LETTERS: u8 = 26;

impl Recording {
    /// The recording as `.demo` text: its comments, then one or more
    /// demonstrations ending in a checkpoint of the world they reach. The
    /// text is checked before it is returned; an illegal step is an
    /// internal error (a recording comes from the simulator's own legal
    /// moves).
    pub fn to_demo_text(&self) -> Result<String> {
        let mut out = String::new();
        for c in &self.comments {
            out.push_str(&format!("// {c}\n").replace("// \n", "//\n"));
        }
        if let Some(header) = &self.taught_by {
            out.push_str(header);
            out.push('\n');
        }
        let mut world = self.start.clone();
        let mut part = 1;
        let mut i = 0;
        loop {
            // One part: as many steps as 26 letters allow.
            let part_start = world.clone();
            let mut letters: BTreeMap<Pos, char> = BTreeMap::new();
            let mut names: BTreeMap<char, Pos> = BTreeMap::new();
            let mut lines = Vec::new();
            while i < self.steps.len() {
                let at = match self.steps[i] {
                    Step::Move { from, .. } => from,
                    Step::Stay { at } | Step::Decide { at, .. } => at,
                };
                let letter = match letters.get(&at) {
                    Some(&c) => c,
                    None if names.len() < LETTERS as usize => {
                        let c = (b'A' + names.len() as u8) as char;
                        names.insert(c, at);
                        letters.insert(at, c);
                        c
                    }
                    None => break,
                };
                match self.steps[i] {
                    Step::Move { from, dir } => {
                        let to = world.make_move(from, dir).map_err(|why| {
                            Error::usage(format!(
                                "internal error: recorded step {} ({from} {dir}) is illegal: {why}",
                                i + 1
                            ))
                        })?;
                        letters.remove(&from);
                        letters.insert(to, letter);
                        lines.push(format!("  {letter} {dir}"));
                    }
                    Step::Stay { .. } => lines.push(format!("  {letter} decides STAY")),
                    Step::Decide { dir, .. } => lines.push(format!("  {letter} decides {dir}")),
                }
                i += 1;
            }
            if !names.is_empty() || part == 1 {
                let name = if part == 1 {
                    self.name.clone()
                } else {
                    format!("{}-{part}", self.name)
                };
                out.push_str(&format!("demo {name}\n"));
                if self.corrections {
                    out.push_str("  corrections\n");
                } else if self.decisions_only {
                    out.push_str("  decisions only\n");
                }
                out.push_str("  start\n");
                out.push_str(&indent(&crate::demo::draw(&part_start, &names)));
                for l in &lines {
                    out.push_str(l);
                    out.push('\n');
                }
                let now: BTreeMap<char, Pos> = letters.iter().map(|(&p, &c)| (c, p)).collect();
                out.push_str("  check\n");
                out.push_str(&indent(&crate::demo::draw(&world, &now)));
                out.push_str("end\n");
            }
            if i >= self.steps.len() {
                break;
            }
            out.push('\n');
            part += 1;
        }
        // Checked like any demonstration.
        crate::demo::check_source(&Source::new(format!("{}.demo", self.name), out.clone()), 0)
            .map_err(|e| {
                Error::usage(format!("internal error: a recording does not check:\n{e}"))
            })?;
        Ok(out)
    }
}

fn indent(picture: &str) -> String {
    picture.lines().map(|l| format!("    {l}\n")).collect()
}

/// The steps of an episode's trace: its executed moves (the offending move
/// of a `disconnected` episode is not one).
pub fn steps_of(trace: &crate::sim::Trace) -> Vec<Step> {
    trace
        .moves
        .iter()
        .filter(|m| !m.disconnects)
        .map(|m| Step::Move {
            from: m.from,
            dir: m.dir,
        })
        .collect()
}

/// `4x4-sequential`, `4x4-random-3`: a name from the start and the
/// scheduler (characters a demonstration name cannot hold become `-`).
pub fn default_name(start: &crate::sim::Start, cfg: &crate::sim::SimConfig) -> String {
    let base: String = start
        .name
        .rsplit('/')
        .next()
        .unwrap_or("episode")
        .trim_end_matches(".world")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '-'
            }
        })
        .collect();
    match cfg.scheduler() {
        crate::sim::Scheduler::Sequential => format!("{base}-sequential"),
        crate::sim::Scheduler::Random => format!("{base}-random-{}", cfg.seed()),
    }
}

/// `sequential` or `random, seed N`, for the comments.
fn scheduler_name(cfg: &crate::sim::SimConfig) -> String {
    match cfg.scheduler() {
        crate::sim::Scheduler::Sequential => "sequential".to_string(),
        crate::sim::Scheduler::Random => format!("random, seed {}", cfg.seed()),
    }
}

/// Runs one episode of `controller` (named `label` in the comments) and
/// writes it as a demonstration; returns the text and the episode's report.
pub fn record_episode(
    name: &str,
    label: &str,
    command: Option<&str>,
    controller: &dyn crate::sim::Decider,
    start: &crate::sim::Start,
    cfg: &crate::sim::SimConfig,
) -> Result<(String, crate::sim::EpisodeReport)> {
    let report = crate::sim::run_decided(&start.world, controller, cfg)
        .map_err(|e| crate::sim::for_start(e, &start.name))?;
    let trace = report
        .trace
        .as_ref()
        .ok_or_else(|| Error::usage("internal error: the episode kept no trace"))?;
    let scheduler = scheduler_name(cfg);
    let mut comments = vec![
        format!(
            "Recorded by `lrc demos record`: an episode of {label} on {} ({scheduler} scheduler).",
            start.name
        ),
        format!(
            "Outcome: {} after {} moves and {} rounds (centre of mass +{:.2} cells).",
            report.outcome.name(),
            report.moves,
            report.rounds,
            report.com_dx
        ),
    ];
    if let crate::sim::Outcome::Disconnected { from, dir } = report.outcome {
        comments.push(format!(
            "The episode ended when the module at {from} decided {dir}, which would disconnect the robot (not recorded)."
        ));
    }
    let rec = Recording {
        name: name.to_string(),
        comments,
        start: start.world.clone(),
        steps: steps_of(trace),
        decisions_only: false,
        corrections: false,
        taught_by: Some(crate::demo::Author::header(label, None, command)),
    };
    Ok((rec.to_demo_text()?, report))
}

/// Runs one episode of `controller` and writes every turn as its decision,
/// `decisions only`: an executed move as a move line (labelling its mover
/// alone), a turn that stays (the controller says STAY, or its move is
/// locally blocked) as `A decides STAY` the first time its window occurs in
/// the episode. The labels are then exactly the controller's decisions,
/// where `MODEL.md`'s convention would label every neighbour of a vacated
/// cell STAY whatever the controller decides there. Returns the text, the
/// report and the labels written (moves plus STAY decisions).
pub fn record_decisions(
    name: &str,
    label: &str,
    byline: (Option<u32>, Option<&str>),
    controller: &dyn crate::sim::Decider,
    start: &crate::sim::Start,
    cfg: &crate::sim::SimConfig,
) -> Result<(String, crate::sim::EpisodeReport, usize)> {
    use crate::lattice::{check_local, Cell};
    // Every turn in order: where the module stood and whether it moves.
    let mut turns: Vec<(Pos, crate::runtime::WindowKey, bool)> = Vec::new();
    let report =
        crate::sim::run_decided_observed(&start.world, controller, cfg, |_, at, key, dir| {
            let moves = dir != Label::Stay
                && check_local(|dx, dy| key.at(dx, dy).unwrap_or(Cell::Empty), dir).is_ok();
            turns.push((at, key, moves));
        })
        .map_err(|e| crate::sim::for_start(e, &start.name))?;
    let trace = report
        .trace
        .as_ref()
        .ok_or_else(|| Error::usage("internal error: the episode kept no trace"))?;
    // Each turn that moves is the next move of the trace (the last may be
    // the disconnecting one, which is not written).
    let mut executed = trace.moves.iter();
    let mut seen = std::collections::BTreeSet::new();
    let mut steps = Vec::new();
    for (at, key, moves) in turns {
        if moves {
            match executed.next() {
                Some(m) if !m.disconnects && m.from == at => steps.push(Step::Move {
                    from: m.from,
                    dir: m.dir,
                }),
                Some(m) if m.disconnects => break,
                _ => {
                    return Err(Error::usage(
                        "internal error: a recorded turn does not match the trace",
                    ))
                }
            }
        } else if seen.insert(key) {
            steps.push(Step::Stay { at });
        }
    }
    let scheduler = scheduler_name(cfg);
    let labels = steps.len();
    let rec = Recording {
        name: name.to_string(),
        comments: vec![
            format!(
                "Recorded by `lrc demos record --decisions`: an episode of {label} on {} ({scheduler} scheduler),",
                start.name
            ),
            "every turn its own decision: the moves it made, and `decides STAY` the first time".into(),
            "a module stays in a window (no STAY is inferred for the neighbours of a move).".into(),
            format!(
                "Outcome: {} after {} moves and {} rounds (centre of mass +{:.2} cells); {labels} labels.",
                report.outcome.name(),
                report.moves,
                report.rounds,
                report.com_dx
            ),
        ],
        start: start.world.clone(),
        steps,
        decisions_only: true,
        corrections: false,
        taught_by: Some(crate::demo::Author::header(label, byline.0, byline.1)),
    };
    Ok((rec.to_demo_text()?, report, labels))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recording_letters_its_movers_and_checks() {
        let rec = Recording {
            name: "roll".into(),
            comments: vec!["a wheel".into(), String::new()],
            start: World::rectangle(2, 2),
            steps: vec![
                Step::Move {
                    from: Pos::new(0, 1),
                    dir: Label::NE,
                },
                Step::Stay { at: Pos::new(0, 0) },
                Step::Move {
                    from: Pos::new(1, 2),
                    dir: Label::SE,
                },
            ],
            decisions_only: false,
            corrections: false,
            taught_by: None,
        };
        let text = rec.to_demo_text().unwrap();
        assert_eq!(
            text,
            "// a wheel\n//\ndemo roll\n  start\n    Ao\n    Bo\n    ==\n  A NE\n  B decides STAY\n  A SE\n  check\n    .oA\n    Bo.\n    ===\nend\n"
        );
    }

    #[test]
    fn more_than_26_movers_make_several_demonstrations() {
        // Not a gait, but it needs 29 letters: every module of a 2×30
        // rectangle's top row but the last swings NE and back SW.
        let start = World::rectangle(2, 30);
        let mut steps = Vec::new();
        for x in 0..29 {
            steps.push(Step::Move {
                from: Pos::new(x, 1),
                dir: Label::NE,
            });
            steps.push(Step::Move {
                from: Pos::new(x + 1, 2),
                dir: Label::SW,
            });
        }
        let rec = Recording {
            name: "swing".into(),
            comments: vec![],
            start,
            steps,
            decisions_only: false,
            corrections: false,
            taught_by: None,
        };
        let text = rec.to_demo_text().unwrap();
        assert!(text.contains("demo swing\n"));
        assert!(text.contains("demo swing-2\n"));
        let demos = crate::demo::check_source(&Source::new("s.demo", text), 0).unwrap();
        assert_eq!(demos.iter().map(|d| d.moves.len()).sum::<usize>(), 58);
    }
}
