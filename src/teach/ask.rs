//! The question loop of `lrc teach --ask` and the studio's teach view:
//! compile the demonstrations, examine the table, and ask a person about
//! the failing episodes' first wrong decisions, one configuration and one
//! module at a time.
//!
//! A key design decision is that an answer is a demonstration like any
//! other a person writes: a start world (the question's configuration) and
//! one decision of the asked module (`A decides NE`, `A decides STAY`),
//! which gives exactly one sample, that module's window labelled by the
//! answer. The file has no `taught by` header, so its labels count as
//! people's everywhere (`lrc demos check`, the teaching loop's shield); its
//! `asked by lrc teach --ask` header (with the round and the command) keeps
//! where the questions came from. The questions are ordered so that few
//! answers fix many failures: one question per window, the window that
//! appears among the first wrong decisions of the most failing episodes
//! first.

use super::*;

/// Who asks, as the answers' `asked by` header names it.
pub const ASKER: &str = "lrc teach --ask";

/// The SVM's C every round of questions compiles with, unless told
/// otherwise (the prototype's setting): a fixed model, so that a person
/// waits for one fit per round, not for a grid.
pub const ASK_C: f64 = 1000.0;

/// The kernel's γ every round compiles with, unless told otherwise.
pub const ASK_GAMMA: f64 = 0.05;

/// The settings of a question loop: the SVM at a fixed `c` and `gamma`
/// (checked against the grid's ranges), compiled on `exam`'s starts (both
/// schedulers, the compile's seeds) and examined on `exam`.
pub fn ask_config(exam: RunMatrix, c: f64, gamma: f64, command: Option<String>) -> Result<TeachConfig> {
    use crate::learn::{check_range, Grid, GridSettings, ModelKind, Spacing, C_RANGE, GAMMA_RANGE};
    check_range("C", c, &C_RANGE)?;
    check_range("gamma", gamma, &GAMMA_RANGE)?;
    let grid = GridSettings::builder(ModelKind::Svm)
        .c(Grid::single(c, Spacing::Geometric)?)
        .gamma(Grid::single(gamma, Spacing::Linear)?)
        .build();
    let matrix = crate::sim::StartSpec {
        worlds: exam.starts().to_vec(),
        ..crate::sim::StartSpec::default()
    }
    .run_matrix(&crate::sim::StartDefaults::COMPILE)?;
    let compile = CompileConfig::builder(crate::learn::ModelKind::Svm)
        .grid(grid)
        .matrix(matrix)
        .build()?;
    let mut b = TeachConfig::builder(compile).exam(exam);
    if let Some(c) = command {
        b = b.command(c);
    }
    b.build()
}

/// One question: in this configuration, what does this module do?
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Question {
    /// The configuration where a failing episode went wrong.
    pub world: World,
    /// The module asked about.
    pub at: Pos,
    /// Its window.
    pub key: WindowKey,
    /// What the table decides there (its effective decision: a blocked
    /// move is STAY).
    pub table: Label,
    /// How many failing episodes have this window among their first wrong
    /// decisions.
    pub episodes: usize,
    /// The first of those failures, in words.
    pub failure: String,
}

/// One possible answer to a question.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Choice {
    pub label: Label,
    /// Where the module would go (none for STAY).
    pub to: Option<Pos>,
    /// Why the checker refuses it, as `lrc demos check` says it; `None`
    /// when it is legal.
    pub refusal: Option<String>,
}

impl Question {
    /// A question about the module at `at` of `world` (no failure counted):
    /// what the studio rebuilds from the page's answer.
    pub fn about(world: World, at: Pos, failure: impl Into<String>) -> Question {
        let key = world.window(at);
        Question {
            world,
            at,
            key,
            table: Label::Stay,
            episodes: 0,
            failure: failure.into(),
        }
    }

    /// The world as the demonstrations draw it, the asked module as `A`.
    pub fn picture(&self) -> String {
        crate::demo::draw(&self.world, &BTreeMap::from([('A', self.at)]))
    }

    /// STAY and the eight directions, each with the checker's verdict.
    pub fn choices(&self) -> Vec<Choice> {
        std::iter::once(Label::Stay)
            .chain(Label::DIRECTIONS)
            .map(|label| Choice {
                label,
                to: (label != Label::Stay).then(|| self.at.step(label)),
                refusal: self.check(label).err(),
            })
            .collect()
    }

    /// Whether `label` is an answer the demonstration checker accepts here:
    /// the answer written as a demonstration and checked, so a refusal is
    /// the message `lrc demos check` prints for the same line.
    pub fn check(&self, label: Label) -> std::result::Result<(), String> {
        let text = crate::demo::text::print(&FileText {
            header: None,
            demos: vec![self.demo_text("answer", label)],
        });
        match crate::demo::check_source(&Source::new("answer.demo", text), 0) {
            Ok(_) => Ok(()),
            Err(crate::Error::Input(ds)) => Err(ds
                .first()
                .map(|d| d.message.clone())
                .unwrap_or_default()),
            Err(e) => Err(e.to_string()),
        }
    }

    fn demo_text(&self, name: &str, label: Label) -> DemoText {
        DemoText {
            name: name.to_string(),
            kind: crate::demo::Kind::Plain,
            start: self.world.clone(),
            names: BTreeMap::from([('A', self.at)]),
            steps: vec![crate::demo::TextStep::Decide { module: 'A', label }],
            cycle: false,
        }
    }
}

use crate::demo::{DemoText, FileText};

/// A round of questions: the table compiled from the demonstrations so
/// far, its examination, and the questions in the order to ask them.
#[derive(Clone, Debug)]
pub struct Asked {
    /// The round the answers will be written as (`answers/round-NN.demo`).
    pub round: u32,
    pub compiled: Compiled,
    pub exam: Examination,
    pub questions: Vec<Question>,
}

impl Asked {
    /// Whether both schedulers reach `target` (a share of episodes).
    pub fn meets(&self, target: f64) -> bool {
        let met = |t: (usize, usize)| t.1 == 0 || t.0 as f64 >= target * t.1 as f64;
        met(self.exam.sequential) && met(self.exam.random)
    }
}

/// The round the next answers are: one after the last `asked by ASKER`
/// round in `demos` (1 when there is none).
pub fn next_round(demos: &DemoSet) -> u32 {
    demos
        .files
        .iter()
        .filter_map(|f| f.asked.as_ref())
        .filter(|a| a.asker == ASKER)
        .filter_map(|a| a.round)
        .max()
        .map_or(1, |r| r + 1)
}

/// Where a round's answers are written, relative to the demonstrations'
/// folder.
pub fn answers_path(round: u32) -> String {
    format!("answers/round-{round:02}.demo")
}

/// Where a question stands before its episodes are counted: the failure's
/// kind (a disconnecting move first), whether the module cannot advance the
/// robot, and the first failure's place in job order.
type Rank = (u8, u8, usize);

/// Compiles `demos` (`cfg.compile()`), examines the table on `cfg.exam()`
/// and turns each failing episode's first wrong decision into questions:
/// every module concerned (the mover that disconnects, the modules that
/// could have moved when it got stuck, the ones oscillating in a timeout)
/// where the failure happens (for a timeout also every module that could
/// move there). One question per window, windows people labelled by a
/// move or a decision skipped (an answer would repeat them). Ordered so
/// that few answers fix many failures: the moves that would disconnect
/// first (the table is wrong there whatever the answer), then the modules
/// that could advance the robot (a legal E, NE or SE move: the goal is
/// eastward), each group by the number of failing episodes whose window it
/// is, then in the order the failures come.
pub fn questions(
    demos: &DemoSet,
    cfg: &TeachConfig,
    progress: &dyn Progress,
) -> Result<Asked> {
    let compiled = crate::compile::compile(demos, &cfg.compile, progress)?;
    let exam = examine(&cfg.exam, &compiled.table, None, &BTreeSet::new(), progress)?;
    let labelled = TrainingSet::explicit_keys(demos);
    let controller = compiled.table.controller();
    // Per window: its first question and the episodes it fails in.
    let mut by_key: BTreeMap<WindowKey, (Rank, Question, BTreeSet<&str>)> = BTreeMap::new();
    for (order, f) in exam.failures.iter().enumerate() {
        let mut end = f.before.clone();
        for &(from, dir) in &f.lead_in {
            // The table made these moves, so they are legal.
            if end.make_move(from, dir).is_err() {
                break;
            }
        }
        // A livelock may be ended by another module's move as well as by
        // one of the oscillating pair's, so a timeout asks about both.
        let (rank, concerned): (u8, Vec<Pos>) = match &f.kind {
            FailureKind::Disconnect { at, .. } => (0, vec![*at]),
            FailureKind::Stuck { movable } => (1, movable.clone()),
            FailureKind::Timeout { movers } => {
                let mut all = movers.clone();
                all.extend(crate::lattice::movable(&end));
                all.sort();
                all.dedup();
                (1, all)
            }
        };
        for &at in &concerned {
            if !end.modules().contains(&at) {
                continue;
            }
            let key = end.window(at);
            if labelled.contains(&key) {
                continue;
            }
            // A module that could advance the robot (a legal move with an
            // eastward step) is the likelier one to be wrong where the robot
            // is stuck: the goal is eastward.
            let advances = [Label::E, Label::NE, Label::SE]
                .iter()
                .any(|&d| check_move(&end, at, d).is_ok());
            let entry = by_key.entry(key).or_insert_with(|| {
                (
                    (rank, u8::from(!advances), order),
                    Question {
                        world: end.clone(),
                        at,
                        key,
                        table: effective(key, controller.decide(key)),
                        episodes: 0,
                        failure: f.describe(),
                    },
                    BTreeSet::new(),
                )
            });
            entry.2.insert(f.episode.as_str());
        }
    }
    let mut ranked: Vec<(Rank, Question)> = by_key
        .into_values()
        .map(|(order, mut q, episodes)| {
            q.episodes = episodes.len();
            (order, q)
        })
        .collect();
    ranked.sort_by(|a, b| {
        let ((kind_a, still_a, first_a), (kind_b, still_b, first_b)) = (a.0, b.0);
        (kind_a, still_a)
            .cmp(&(kind_b, still_b))
            .then(b.1.episodes.cmp(&a.1.episodes))
            .then(first_a.cmp(&first_b))
    });
    Ok(Asked {
        round: next_round(demos),
        compiled,
        exam,
        questions: ranked.into_iter().map(|(_, q)| q).collect(),
    })
}

/// A round's answers as one demonstration file: the `asked by` header
/// (round, command), then per answer a demonstration `answer-R-K` whose
/// start is the question's configuration and whose one line is the asked
/// module's decision, the failure it was asked about in a comment above
/// it. Canonical (`lrc demos fmt` leaves it as it is) and checked; an
/// answer the checker refuses is that refusal (bad input).
pub fn answers_text(
    answers: &[(Question, Label)],
    round: u32,
    command: Option<&str>,
) -> Result<String> {
    if answers.is_empty() {
        return Err(crate::Error::usage("no answers to write"));
    }
    let file = FileText {
        header: Some(crate::demo::AskedBy::header(ASKER, Some(round), command)),
        demos: answers
            .iter()
            .enumerate()
            .map(|(i, (q, label))| q.demo_text(&format!("answer-{round}-{}", i + 1), *label))
            .collect(),
    };
    let mut text = format!(
        "// People's answers to the questions of `{ASKER}` in round {round}: each\n\
         // demonstration is a configuration where the compiled table went wrong\n\
         // and what the asked module (A) does there.\n\n"
    );
    let mut k = 0;
    for line in crate::demo::text::print(&file).lines() {
        if line.starts_with("demo answer-") {
            let q = &answers[k].0;
            let note: String = format!(
                "{} (the table decides {}; {} failing episodes)",
                q.failure,
                q.table.name(),
                q.episodes
            )
            .chars()
            .map(|c| if c.is_control() { ' ' } else { c })
            .collect();
            text.push_str(&format!("// {note}\n"));
            k += 1;
        }
        text.push_str(line);
        text.push('\n');
    }
    let source = Source::new(answers_path(round), text.clone());
    crate::demo::check_source(&source, 0)?;
    Ok(text)
}

/// The answer a scripted person gives who answers as `table` would (a
/// simulation aid for measuring the loop, `--answer-with`): the table's
/// effective decision in the question's window, STAY where that move would
/// disconnect the robot (no person would answer that).
pub fn scripted_answer(table: &dyn Controller, q: &Question) -> Label {
    let label = effective(q.key, table.decide(q.key));
    if label != Label::Stay && check_move(&q.world, q.at, label).is_err() {
        Label::Stay
    } else {
        label
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> World {
        // A 2×2 square on the floor.
        World::rectangle(2, 2)
    }

    #[test]
    fn an_answer_is_one_sample_of_people_with_its_provenance() {
        let world = square();
        let at = Pos::new(0, 1);
        let q = Question::about(world.clone(), at, "2x2 sequential: stuck");
        let text = answers_text(&[(q.clone(), Label::Stay)], 3, Some("lrc teach d/ --ask")).unwrap();
        let formatted = crate::demo::text::format(&Source::new("a.demo", text.clone())).unwrap();
        assert!(formatted.canonical, "{text}\n---\n{}", formatted.text);
        let mut set = DemoSet::default();
        add_source(&mut set, &Source::new("answers/round-03.demo", text)).unwrap();
        assert_eq!(set.files[0].author, crate::demo::Author::People);
        let asked = set.files[0].asked.clone().unwrap();
        assert_eq!((asked.asker.as_str(), asked.round), (ASKER, Some(3)));
        assert_eq!(next_round(&set), 4);
        let ts = TrainingSet::from_demos(&set);
        let samples: Vec<(WindowKey, Label)> = ts.samples.iter().map(|s| (s.key, s.label)).collect();
        assert_eq!(samples, vec![(q.key, Label::Stay)]);
        assert!(set.by_people(0));
    }

    #[test]
    fn an_illegal_answer_is_refused_with_the_checkers_reason() {
        let q = Question::about(square(), Pos::new(0, 0), "");
        let choices = q.choices();
        assert_eq!(choices.len(), 9);
        assert_eq!(choices[0].refusal, None);
        let south = choices.iter().find(|c| c.label == Label::S).unwrap();
        let why = south.refusal.clone().unwrap();
        assert!(why.starts_with("move 1 `A S` is illegal:"), "{why}");
        assert!(answers_text(&[(q, Label::S)], 1, None).is_err());
    }
}
