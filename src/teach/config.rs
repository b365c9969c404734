//! The teaching loop's settings, by builder.

use super::*;

/// Settings of the teaching loop. Build with [`TeachConfig::builder`];
/// every part has a documented default.
#[derive(Clone, Debug)]
pub struct TeachConfig {
    pub(super) compile: CompileConfig,
    pub(super) exam: RunMatrix,
    pub(super) rounds: usize,
    pub(super) target: f64,
    pub(super) max_lessons: usize,
    pub(super) verify: Vec<crate::sim::Start>,
    pub(super) verify_max_states: usize,
    pub(super) base: Vec<crate::sim::Start>,
    pub(super) standing: Vec<Standing>,
    pub(super) taught_dir: String,
    pub(super) command: Option<String>,
    pub(super) repair: bool,
    pub(super) examine: Examine,
    pub(super) withdraw: Withdraw,
}

/// What the loop does with a round's lessons when the round does worse
/// than the one before.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Withdraw {
    /// Try again with the first half of them, down to one; then stop.
    #[default]
    Halve,
    /// Try them one at a time, in order, each with those kept so far, and
    /// keep each with which the round does no worse than the best so far:
    /// a lesson judged by the retrained model's examination, not only by
    /// the overlay that proposed it. One round per lesson, so it is meant
    /// for rounds that examine the model ([`Examine::Model`]).
    OneByOne,
}

/// What each round of the loop examines and repairs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Examine {
    /// The table compiled from the round's demonstrations: what will run.
    #[default]
    Table,
    /// The round's learned model, behind the guard as the table runs it.
    /// Only the last round is distilled into a table. A key design decision
    /// is that this is a choice, not the default: the table equals the
    /// model on every window its enumeration collected, but on a window it
    /// did not collect a rule may decide otherwise, so an examination of
    /// the model is an estimate of the table's, bought by skipping the
    /// enumeration and the minimiser (minutes per round on large tables).
    Model,
}

impl TeachConfig {
    /// The defaults around how each round compiles.
    pub fn builder(compile: CompileConfig) -> TeachConfigBuilder {
        let exam = crate::sim::StartSpec {
            worlds: compile.matrix().starts().to_vec(),
            ..crate::sim::StartSpec::default()
        }
        .run_matrix(&crate::sim::StartDefaults::TEACH)
        .expect("the teaching defaults are valid");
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
            repair: false,
            examine: Examine::Table,
            withdraw: Withdraw::Halve,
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

    /// What each round examines.
    pub fn examined(&self) -> Examine {
        self.examine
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

    pub fn repair(&self) -> bool {
        self.repair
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

    /// Teach by repair ([`super::repair_lessons`]): each round's lessons
    /// are the labels that make the most of the examination's episodes
    /// succeed, found failure by failure. Default off.
    pub fn repair(mut self, on: bool) -> Self {
        self.0.repair = on;
        self
    }

    /// What each round examines: the compiled table, or the model (then
    /// only the last round is compiled). Default [`Examine::Table`].
    pub fn examine(mut self, examine: Examine) -> Self {
        self.0.examine = examine;
        self
    }

    /// What a round that did worse does with its lessons. Default
    /// [`Withdraw::Halve`].
    pub fn withdraw(mut self, withdraw: Withdraw) -> Self {
        self.0.withdraw = withdraw;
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
