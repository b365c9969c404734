//! The planner (`builtin:planner`): for a start world and its goal, an
//! exact search over every configuration the robot reaches by legal moves
//! of any module, each configuration's distance in moves to the goal, and a
//! decider that answers each module's turn with a move that brings the goal
//! one move nearer, or STAY.
//!
//! - [`Plan::search`] (`plan/search.rs`): breadth first from the start
//!   ([`Config`]s, absolute, as the verifier's: the goal is a sum of x,
//!   and obstacles and the bounds fix y, so no translation is sound in
//!   general), the goal states sinks, then breadth first back from them.
//!   Bounded by [`PlanSettings`]: at most `max_states` configurations (a
//!   search that would pass it fails with [`PlanError::Bound`], never
//!   guesses), no module more than `height` rows above the start's top row
//!   (nor, without a floor, below its bottom row; `MODEL.md` has no
//!   gravity, so without this a robot could climb for ever), nor more
//!   than `west` columns west of its west column. East needs no bound: a
//!   configuration that reaches the goal is not expanded, and a connected
//!   robot short of it cannot reach far past it.
//! - [`answer`]: the turn's label. Ties (several moves, or several
//!   modules, equally good) are broken so that the same window gets the
//!   same answer as often as possible: the preferred controller's label
//!   when it is optimal (the table being taught, or `prefer=FILE`), then
//!   the fixed order [`ORDER`] (eastward first). [`window_answers`]
//!   measures how often the same window still gets different answers.
//! - [`Planner`]: the [`Decider`] that runs it, one plan per start world,
//!   searched when the first episode from that start begins and shared by
//!   every episode from it (whatever the thread count, the same plan).
//!
//! A key design decision is where the planner plugs in. The runtime's
//! `Controller` is a pure function of the window, which a planner is not:
//! it needs the whole configuration. So the simulator has a second seam,
//! `sim::Decider` (asked once per episode, `begin`, then per turn with the
//! grid, the position and the window); every `Controller` is one by a
//! blanket impl, and the planner is the other kind. `lrc eval`, `sim`,
//! `demos record` and `teach --teacher` load deciders
//! (`controllers::load_decider`); the runtime crate stays free of it, and
//! passes that need a window controller (compile, verify, diff) refuse the
//! planner with a message.

pub mod cover;
mod search;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::sync::{Arc, Mutex, OnceLock};

use crate::diag::{Error, Result};
use crate::lattice::{Pos, World};
use crate::runtime::{Controller, Label, WindowKey};
use crate::sim::{Decider, Grid, Turns};
use crate::verify::Config;

pub use cover::{consistent_labels, CoverReport, Covered, Labelling, Witness};
pub use crate::lattice::legal_directions;
pub use search::{Bounds, Plan, FAR};

/// The bound on configurations searched per start by default.
pub const DEFAULT_MAX_STATES: usize = 4_000_000;
/// How many rows above the start's top row a module may stand by default.
pub const DEFAULT_HEIGHT: u32 = 1;
/// How many columns west of the start's west column a module may stand by
/// default.
pub const DEFAULT_WEST: u32 = 1;

/// The tie order: among moves equally good, the first of these.
pub const ORDER: [Label; 8] = [
    Label::E,
    Label::SE,
    Label::NE,
    Label::S,
    Label::N,
    Label::SW,
    Label::NW,
    Label::W,
];

/// The planner's bounds. Build with [`PlanSettings::builder`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanSettings {
    max_states: usize,
    height: u32,
    west: u32,
}

impl Default for PlanSettings {
    fn default() -> PlanSettings {
        PlanSettings {
            max_states: DEFAULT_MAX_STATES,
            height: DEFAULT_HEIGHT,
            west: DEFAULT_WEST,
        }
    }
}

impl PlanSettings {
    pub fn builder() -> PlanSettingsBuilder {
        PlanSettingsBuilder(PlanSettings::default())
    }

    pub fn max_states(&self) -> usize {
        self.max_states
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    pub fn west(&self) -> u32 {
        self.west
    }
}

/// Builds [`PlanSettings`]; each setting documents its default.
#[derive(Clone, Debug)]
pub struct PlanSettingsBuilder(PlanSettings);

impl PlanSettingsBuilder {
    /// Configurations searched per start at most, at least 1 and below
    /// 2³². Default [`DEFAULT_MAX_STATES`] (4 000 000, about 130 MB).
    pub fn max_states(mut self, n: usize) -> Self {
        self.0.max_states = n;
        self
    }

    /// Rows above the start's top row a module may stand on (and, without
    /// a floor, below its bottom row). Default [`DEFAULT_HEIGHT`] (1: a
    /// module may climb onto the robot's top, as every flat gait does).
    pub fn height(mut self, rows: u32) -> Self {
        self.0.height = rows;
        self
    }

    /// Columns west of the start's west column a module may stand on.
    /// Default [`DEFAULT_WEST`] (1).
    pub fn west(mut self, cols: u32) -> Self {
        self.0.west = cols;
        self
    }

    /// The settings, or a usage error for a zero or too large state bound
    /// or bounds beyond 1000 cells.
    pub fn build(self) -> Result<PlanSettings> {
        let s = &self.0;
        if s.max_states == 0 || s.max_states >= u32::MAX as usize {
            return Err(Error::usage(format!(
                "the planner's state bound must be in 1..{}, not {}",
                u32::MAX,
                s.max_states
            )));
        }
        if s.height > 1000 || s.west > 1000 {
            return Err(Error::usage(
                "the planner's height and west bounds are at most 1000 cells",
            ));
        }
        Ok(self.0)
    }
}

/// Why the planner does not plan from a start.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlanError {
    NoModules,
    NotConnected,
    /// More modules than a configuration encodes.
    Modules {
        modules: usize,
        max: usize,
    },
    /// The start lies too far from the origin to encode.
    TooFar,
    /// The search would pass its bound on configurations.
    Bound {
        max_states: usize,
    },
    /// No configuration the search reached (all of them, `states`) is a
    /// goal, or none of the goals is reachable.
    Unreachable {
        states: usize,
    },
}

impl PlanError {
    /// The error: bad input (exit 2) but for an unreachable goal, a found
    /// failure (exit 1). Callers that know the start's name prefix it
    /// (`sim::for_start`).
    pub fn into_error(self, settings: &PlanSettings) -> Error {
        let bounds = format!(
            "no module above {} rows over the start's top, nor {} columns west of it",
            settings.height, settings.west
        );
        match self {
            PlanError::NoModules => Error::usage("the planner needs a module"),
            PlanError::NotConnected => Error::usage("the planner needs a start that is one connected robot"),
            PlanError::Modules { modules, max } => Error::usage(format!(
                "{modules} modules are beyond the planner's bound of {max} modules (a configuration must fit 128 bits)"
            )),
            PlanError::TooFar => Error::usage(
                "the start lies too far from the origin for the planner (x, y must fit 16 bits)",
            ),
            PlanError::Bound { max_states } => Error::usage(format!(
                "the planner's search passed its bound of {max_states} configurations (states=N raises it; {bounds})"
            )),
            PlanError::Unreachable { states } => Error::Infeasible(format!(
                "the planner cannot reach the goal: none of the {states} configurations reachable from the start ({bounds}) reaches it"
            )),
        }
    }
}

/// The planner's answer for the module at `at` in configuration `c`
/// (window `key`): `None` when the plan never reached `c`; STAY at a goal,
/// where the goal cannot be reached, or when no move of this module brings
/// it nearer; else the preferred label when it is one of the moves that
/// bring the goal one move nearer, else the first of them in [`ORDER`].
pub fn answer(plan: &Plan, c: Config, at: Pos, preferred: Option<Label>) -> Option<Label> {
    plan.distance(c)?;
    let nearer = plan.nearer(c, at);
    if nearer == 0 {
        return Some(Label::Stay);
    }
    let is_nearer = |l: Label| l != Label::Stay && nearer >> (l.index() - 1) & 1 == 1;
    if let Some(p) = preferred.filter(|&p| is_nearer(p)) {
        return Some(p);
    }
    ORDER.iter().copied().find(|&l| is_nearer(l))
}

/// The distinct answers each window received, and how many windows
/// received more than one.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct WindowAnswers {
    pub answers: BTreeMap<WindowKey, BTreeSet<Label>>,
    /// Answers counted (module turns asked).
    pub asked: u64,
}

impl WindowAnswers {
    pub fn record(&mut self, key: WindowKey, label: Label) {
        self.answers.entry(key).or_default().insert(label);
        self.asked += 1;
    }

    /// Windows answered.
    pub fn windows(&self) -> usize {
        self.answers.len()
    }

    /// Windows that received more than one distinct answer.
    pub fn contradicted(&self) -> usize {
        self.answers.values().filter(|s| s.len() > 1).count()
    }

    /// The contradicted windows and their answers.
    pub fn contradictions(&self) -> impl Iterator<Item = (WindowKey, &BTreeSet<Label>)> {
        self.answers
            .iter()
            .filter(|(_, s)| s.len() > 1)
            .map(|(&k, s)| (k, s))
    }
}

/// The planner's answer for every module of every searched configuration
/// from which the goal is reachable and not yet reached, by window.
pub fn window_answers(plan: &Plan, preferred: Option<&dyn Controller>) -> WindowAnswers {
    let mut out = WindowAnswers::default();
    for (i, &c) in plan.states().iter().enumerate() {
        let d = plan.distances_in_order()[i];
        if d == 0 || d == FAR {
            continue;
        }
        for p in c.positions() {
            let key = plan.space().window(c, p);
            let label = answer(plan, c, p, preferred.map(|x| x.decide(key)))
                .expect("a searched configuration has an answer");
            out.record(key, label);
        }
    }
    out
}

/// The planner as a [`Decider`]: each start world's plan is searched when
/// the first episode from it begins, and kept for the others.
pub struct Planner {
    settings: PlanSettings,
    preferred: Option<Box<dyn Controller + Send + Sync>>,
    plans: Mutex<HashMap<PlanKey, Arc<OnceLock<Planned>>>>,
}

/// A start's plan, or why there is none; searched once.
type Planned = std::result::Result<Arc<Plan>, PlanError>;

/// What a plan depends on: the world and the goal.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct PlanKey {
    floor: bool,
    modules: Vec<Pos>,
    obstacles: Vec<Pos>,
    goal_dx: u32,
}

impl Planner {
    /// A planner with these bounds, preferring `preferred`'s answers where
    /// they are optimal.
    pub fn new(
        settings: PlanSettings,
        preferred: Option<Box<dyn Controller + Send + Sync>>,
    ) -> Planner {
        Planner {
            settings,
            preferred,
            plans: Mutex::new(HashMap::new()),
        }
    }

    pub fn settings(&self) -> &PlanSettings {
        &self.settings
    }

    /// The plan of `world` and its goal, searched once.
    pub fn plan(&self, world: &World, goal_dx: u32) -> std::result::Result<Arc<Plan>, PlanError> {
        let key = PlanKey {
            floor: world.has_floor(),
            modules: world.modules().iter().copied().collect(),
            obstacles: world.obstacles().iter().copied().collect(),
            goal_dx,
        };
        let cell = {
            let mut plans = self.plans.lock().unwrap_or_else(|e| e.into_inner());
            plans.entry(key).or_default().clone()
        };
        cell.get_or_init(|| Plan::search(world, goal_dx, &self.settings).map(Arc::new))
            .clone()
    }
}

impl Decider for Planner {
    fn begin(&self, start: &World, goal_dx: u32) -> Result<Box<dyn Turns + '_>> {
        let plan = self
            .plan(start, goal_dx)
            .map_err(|e| e.into_error(&self.settings))?;
        Ok(Box::new(PlanTurns {
            plan,
            preferred: self.preferred.as_deref(),
        }))
    }
}

/// One episode's turns, answered from the plan.
struct PlanTurns<'a> {
    plan: Arc<Plan>,
    preferred: Option<&'a (dyn Controller + Send + Sync)>,
}

impl PlanTurns<'_> {
    fn ask(&self, grid: &Grid, at: Pos, preferred: Option<Label>) -> Option<Label> {
        let c = Config::encode(grid.positions()).ok()?;
        answer(&self.plan, c, at, preferred)
    }
}

impl Turns for PlanTurns<'_> {
    fn decide(&mut self, grid: &Grid, at: Pos, key: WindowKey) -> Option<Label> {
        let preferred = self.preferred.map(|p| p.decide(key));
        self.ask(grid, at, preferred)
    }

    fn decide_preferring(
        &mut self,
        grid: &Grid,
        at: Pos,
        _: WindowKey,
        preferred: Label,
    ) -> Option<Label> {
        self.ask(grid, at, Some(preferred))
    }
}
