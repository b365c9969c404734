//! The simulator: episodes of a controller on a world, exactly as
//! `MODEL.md` ("Episodes", "Trace") defines them, and the evaluation of a
//! controller over a matrix of start worlds.
//!
//! - [`run_episode`] / [`run_episode_observed`]: one episode, returning an
//!   [`EpisodeReport`] whose [`Outcome`] is a value (a failed gait is not
//!   an error).
//! - [`StartSet`], [`RunMatrix`]: the start worlds (rectangles such as
//!   `2..8x2..8`, world files) × schedulers × seeds every multi-episode
//!   pass runs, parsed and limited in one place.
//! - [`Decider`]: what decides the turns, a window `Controller` or a
//!   decider that sees the world (the planner); [`run_decided`],
//!   [`eval_decided`] run either.
//! - [`eval`]: a run matrix's episodes in parallel (rayon), results in a
//!   fixed order whatever the thread count.
//! - [`Trace`]: the JSON Lines record outside tools replay.
//! - [`gait_svg`], [`matrix_svg`]: the pictures.
//!
//! A key design decision is that the episode loop runs on [`Grid`], a dense
//! grid with incrementally maintained window keys and a local connectivity
//! test, so a move costs O(1) whatever the robot's size; the plain
//! [`crate::lattice`] model is the reference it is tested against.

mod decider;
mod episode;
mod eval;
mod generate;
mod grid;
mod picture;
mod scheduler;
mod starts;
mod trace;

pub use decider::{for_start, Decider, Turns, Windows};
pub use episode::{
    run_decided, run_decided_observed, run_episode, run_episode_observed, EpisodeReport, Outcome,
};
pub use eval::{eval, eval_decided, EvalReport, EvalResult};
pub use generate::{generated_course, generated_courses};
pub use grid::{Grid, ModuleId};
pub use picture::{gait_animation_svg, gait_svg, matrix_svg, GaitPicture};
pub use scheduler::Scheduler;
pub use starts::{
    Rects, Run, RunMatrix, RunMatrixBuilder, Span, Start, StartDefaults, StartSet, StartSpec,
    MAX_BOX_CELLS, MAX_GENERATED, MAX_MODULES, MAX_SEEDS, MAX_SET_MODULES,
};
pub use trace::{Trace, TraceMove};

/// How far (in cells) the centre of mass must advance in x for `success`
/// unless the start world sets another goal (`MODEL.md`, "Episodes").
pub const SUCCESS_DX: i64 = DEFAULT_GOAL_DX as i64;

/// The goal distance of a start world that sets none: 5 cells.
pub const DEFAULT_GOAL_DX: u32 = 5;

/// The farthest goal a start may set, in cells. The default move budget
/// grows with the goal (20 × goal × modules moves), so a goal of a million
/// cells would let one episode of a small robot run for minutes; a course
/// longer than this is many courses.
pub const MAX_GOAL_DX: u32 = 1000;

/// The settings of one episode. Build with [`SimConfig::builder`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SimConfig {
    scheduler: Scheduler,
    seed: u64,
    max_moves: Option<u64>,
    record_trace: bool,
    goal_dx: u32,
}

impl Default for SimConfig {
    fn default() -> SimConfig {
        SimConfig {
            scheduler: Scheduler::Sequential,
            seed: 0,
            max_moves: None,
            record_trace: false,
            goal_dx: DEFAULT_GOAL_DX,
        }
    }
}

impl SimConfig {
    /// A builder with every setting at its default.
    pub fn builder() -> SimConfigBuilder {
        SimConfigBuilder(SimConfig::default())
    }

    pub fn scheduler(&self) -> Scheduler {
        self.scheduler
    }

    pub fn seed(&self) -> u64 {
        self.seed
    }

    pub fn record_trace(&self) -> bool {
        self.record_trace
    }

    /// How far the centre of mass must advance in x for `success`.
    pub fn goal_dx(&self) -> u32 {
        self.goal_dx
    }

    /// The move budget for a world of `modules` modules: the configured
    /// one, or by default `max(1000, 20 × goal × modules)`, which is
    /// `max(1000, 100 × modules)` for the default goal of 5 cells (a gait
    /// that advances g cells moves every module at least g times, and real
    /// gaits take several moves per cell of advance).
    pub fn move_budget(&self, modules: usize) -> u64 {
        self.max_moves
            .unwrap_or_else(|| (20 * self.goal_dx as u64 * modules as u64).max(1000))
    }
}

/// Builds a [`SimConfig`]; each setting documents its default.
#[derive(Clone, Debug)]
pub struct SimConfigBuilder(SimConfig);

impl SimConfigBuilder {
    /// The turn order. Default: [`Scheduler::Sequential`].
    pub fn scheduler(mut self, scheduler: Scheduler) -> Self {
        self.0.scheduler = scheduler;
        self
    }

    /// The seed of the random scheduler (unused by the sequential one).
    /// Default: 0.
    pub fn seed(mut self, seed: u64) -> Self {
        self.0.seed = seed;
        self
    }

    /// The move budget; the episode ends with `timeout` after this many
    /// executed moves. Default: `max(1000, 20 × goal × modules)`, that is
    /// `max(1000, 100 × modules)` for the default goal.
    pub fn max_moves(mut self, max_moves: u64) -> Self {
        self.0.max_moves = Some(max_moves);
        self
    }

    /// Whether the report carries the episode's [`Trace`]. Default: false.
    pub fn record_trace(mut self, record: bool) -> Self {
        self.0.record_trace = record;
        self
    }

    /// The goal distance in cells: the episode succeeds once the centre of
    /// mass has advanced this far east. Default: [`DEFAULT_GOAL_DX`] (5); a
    /// start world may set another ([`Start::goal_dx`]).
    pub fn goal_dx(mut self, goal_dx: u32) -> Self {
        self.0.goal_dx = goal_dx;
        self
    }

    /// Validates the settings: a move budget must be at least 1, a goal
    /// from 1 to [`MAX_GOAL_DX`].
    pub fn build(self) -> crate::Result<SimConfig> {
        if self.0.max_moves == Some(0) {
            return Err(crate::Error::usage("the move budget must be at least 1"));
        }
        if self.0.goal_dx == 0 {
            return Err(crate::Error::usage("the goal distance must be at least 1"));
        }
        if self.0.goal_dx > MAX_GOAL_DX {
            return Err(crate::Error::usage(format!(
                "the goal distance must be at most {MAX_GOAL_DX} cells, not {}",
                self.0.goal_dx
            )));
        }
        Ok(self.0)
    }
}
