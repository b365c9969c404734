//! The start set and the run matrix: which episodes a pass runs.
//!
//! Every pass that runs a controller on many start worlds (`eval`,
//! enumeration, `diff`, `check`, `compile`) takes one [`RunMatrix`]: a
//! [`StartSet`] (rectangles such as `2..8x2..8`, world files) × schedulers ×
//! seeds, with one move budget. [`RunMatrix::runs`] lists the episodes.
//!
//! A key design decision is that rectangles are parsed, and the start set
//! limited, in one place ([`Rects`], [`StartSet`]), so every command accepts
//! the same `ROWSxCOLS` text and refuses it with the same words; and that a
//! [`Start`] is a value carrying what an episode needs about its world
//! besides the cells (today its name, its rectangle and its goal distance),
//! so per-start data has one home. The simulator reads no files: the
//! binary reads world files and [`StartSet::push`]es them. The runs come out in a fixed order
//! (starts as given, then schedulers, then seeds), so a pass that maps them
//! in parallel and keeps the order reports the same whatever the thread
//! count.

use std::str::FromStr;

use crate::diag::{Diagnostic, Error, Result};
use crate::lattice::World;

use super::{Scheduler, SimConfig, DEFAULT_GOAL_DX};

/// The largest robot one rectangle may hold (a million modules).
pub const MAX_MODULES: u64 = 1_000_000;

/// The most modules all the rectangles of a start set may hold together.
pub const MAX_SET_MODULES: u64 = 10 * MAX_MODULES;

/// The largest bounding box (in cells) of a start world from a file: the
/// simulator lays its grid over that box.
pub const MAX_BOX_CELLS: i64 = 20_000_000;

/// The most seeds a run matrix runs the random scheduler with.
pub const MAX_SEEDS: u64 = 100_000;

/// One start world of a pass, with the name its results are reported by.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Start {
    /// `ROWSxCOLS` for a rectangle, else the file it came from.
    pub name: String,
    /// The rectangle's size (rows, cols), if it is one.
    pub rect: Option<(u32, u32)>,
    pub world: World,
    /// How far (in cells) the centre of mass must advance in x for the
    /// episode to succeed: [`DEFAULT_GOAL_DX`] unless the world file sets a
    /// `goal` ([`Start::with_goal_dx`]).
    pub goal_dx: u32,
}

impl Start {
    /// The `rows × cols` rectangle on a floor, named `ROWSxCOLS`.
    pub fn rectangle(rows: u32, cols: u32) -> Start {
        Start {
            name: format!("{rows}x{cols}"),
            rect: Some((rows, cols)),
            world: World::rectangle(rows, cols),
            goal_dx: DEFAULT_GOAL_DX,
        }
    }

    /// The same start with another goal distance (at least 1 cell; a world
    /// file's `goal` line is checked when it is read).
    pub fn with_goal_dx(mut self, goal_dx: u32) -> Start {
        self.goal_dx = goal_dx;
        self
    }

    /// The settings of one episode from this start: `base` with the start's
    /// goal distance.
    pub fn sim_config(&self, base: super::SimConfigBuilder) -> Result<SimConfig> {
        base.goal_dx(self.goal_dx).build()
    }

    /// A named world (from a file). Refuses a world whose bounding box
    /// holds more than [`MAX_BOX_CELLS`] cells.
    pub fn named(name: impl Into<String>, world: World) -> Result<Start> {
        let name = name.into();
        if let Some((lo, hi)) = world.bounds() {
            let cells = (hi.x as i64 - lo.x as i64 + 1) * (hi.y as i64 - lo.y as i64 + 1);
            if cells > MAX_BOX_CELLS {
                return Err(Diagnostic::file(
                    &name,
                    format!(
                        "the world spans {}..{} × {}..{}: more than {MAX_BOX_CELLS} cells",
                        lo.x, hi.x, lo.y, hi.y
                    ),
                )
                .into());
            }
        }
        Ok(Start {
            name,
            rect: None,
            world,
            goal_dx: DEFAULT_GOAL_DX,
        })
    }
}

/// An inclusive range of sizes, `A..B` or one number `A` (1 ≤ A ≤ B).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Span {
    pub lo: u32,
    pub hi: u32,
}

impl Span {
    fn sizes(self) -> std::ops::RangeInclusive<u32> {
        self.lo..=self.hi
    }

    fn sum(self) -> u64 {
        self.sizes().map(u64::from).sum()
    }
}

impl FromStr for Span {
    type Err = String;

    /// Parses `A..B` or `A`, 1 ≤ A ≤ B.
    fn from_str(s: &str) -> std::result::Result<Span, String> {
        let bad = || format!("`{s}` is not a range: expected A..B such as 2..8, or one number");
        let (a, b) = s.split_once("..").unwrap_or((s, s));
        let lo: u32 = a.trim().parse().map_err(|_| bad())?;
        let hi: u32 = b.trim().parse().map_err(|_| bad())?;
        if lo == 0 || lo > hi {
            return Err(format!("`{s}`: expected 1 ≤ A ≤ B"));
        }
        Ok(Span { lo, hi })
    }
}

/// Every rectangle `rows × cols` for rows and cols in two spans, written
/// `ROWSxCOLS` with each side a number or a span: `8x8`, `2..8x2..8`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rects {
    pub rows: Span,
    pub cols: Span,
}

impl Rects {
    /// The rectangles rows × cols for every size in the two spans.
    pub fn new(rows: Span, cols: Span) -> Rects {
        Rects { rows, cols }
    }

    /// The one rectangle, if the spans are single sizes.
    pub fn single(&self) -> Option<(u32, u32)> {
        (self.rows.lo == self.rows.hi && self.cols.lo == self.cols.hi)
            .then_some((self.rows.lo, self.cols.lo))
    }

    /// Refuses a largest rectangle of more than [`MAX_MODULES`] modules.
    fn check_largest(&self) -> std::result::Result<(), String> {
        if self.rows.hi as u64 * self.cols.hi as u64 > MAX_MODULES {
            return Err(format!(
                "`{self}`: a rectangle holds at most {MAX_MODULES} modules"
            ));
        }
        Ok(())
    }

    /// Modules in all the rectangles together.
    pub fn modules(&self) -> u64 {
        self.rows.sum() * self.cols.sum()
    }
}

impl std::fmt::Display for Rects {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let side = |s: Span| {
            if s.lo == s.hi {
                s.lo.to_string()
            } else {
                format!("{}..{}", s.lo, s.hi)
            }
        };
        write!(f, "{}x{}", side(self.rows), side(self.cols))
    }
}

impl FromStr for Rects {
    type Err = String;

    /// Parses `ROWSxCOLS`, each side a number or a span `A..B`; refuses a
    /// rectangle of more than [`MAX_MODULES`] modules.
    fn from_str(s: &str) -> std::result::Result<Rects, String> {
        let bad = || {
            format!(
                "`{s}` is not a rectangle: expected ROWSxCOLS, each side a number or an \
                 inclusive range A..B, such as 8x8 or 2..8x2..8"
            )
        };
        let (r, c) = s.split_once('x').ok_or_else(bad)?;
        let numbers = |t: &str| {
            let (a, b) = t.split_once("..").unwrap_or((t, t));
            a.trim().parse::<u32>().is_ok() && b.trim().parse::<u32>().is_ok()
        };
        if !(numbers(r) && numbers(c)) {
            return Err(bad());
        }
        let (rows, cols) = match (r.parse::<Span>(), c.parse::<Span>()) {
            (Ok(rows), Ok(cols)) => (rows, cols),
            _ => return Err(format!("`{s}`: each side needs 1 ≤ A ≤ B")),
        };
        let rects = Rects { rows, cols };
        rects.check_largest()?;
        Ok(rects)
    }
}

/// The start worlds of a pass, in the order given.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct StartSet {
    starts: Vec<Start>,
    /// Modules in the rectangles so far (bounded by [`MAX_SET_MODULES`]).
    rect_modules: u64,
    /// The rectangles (rows, cols) in the set, each added once.
    rect_sizes: std::collections::BTreeSet<(u32, u32)>,
}

impl StartSet {
    /// The empty set.
    pub fn new() -> StartSet {
        StartSet::default()
    }

    /// The rectangles of `rects`, rows first.
    pub fn rectangles(rects: Rects) -> Result<StartSet> {
        let mut set = StartSet::new();
        set.add_rects(rects)?;
        Ok(set)
    }

    /// The default start set of compile, diff and check: rectangles
    /// 2..8 × 2..8 on a floor.
    pub fn default_rectangles() -> StartSet {
        let span = Span { lo: 2, hi: 8 };
        StartSet::rectangles(Rects::new(span, span)).expect("49 small rectangles")
    }

    /// Adds every rectangle of `rects` (rows first, then cols) that the set
    /// does not hold yet: overlapping ranges (`2..4x2..4` and `3x3`) give
    /// each rectangle once, where it first came, so no start is run or
    /// verified twice (and no two results share a name). Refuses a
    /// rectangle of more than [`MAX_MODULES`] modules, and rectangles that
    /// would hold more than [`MAX_SET_MODULES`] modules together.
    pub fn add_rects(&mut self, rects: Rects) -> Result<()> {
        rects.check_largest().map_err(Error::usage)?;
        // At most MAX_MODULES rectangles (rows.hi × cols.hi ≤ MAX_MODULES).
        let fresh: Vec<(u32, u32)> = rects
            .rows
            .sizes()
            .flat_map(|rows| rects.cols.sizes().map(move |cols| (rows, cols)))
            .filter(|size| !self.rect_sizes.contains(size))
            .collect();
        let modules: u64 = fresh.iter().map(|&(r, c)| r as u64 * c as u64).sum();
        let total = self.rect_modules.saturating_add(modules);
        if total > MAX_SET_MODULES {
            return Err(Error::usage(format!(
                "the rectangles {rects} hold {} modules in all; at most {MAX_SET_MODULES}",
                rects.modules()
            )));
        }
        self.rect_modules = total;
        for (rows, cols) in fresh {
            self.rect_sizes.insert((rows, cols));
            self.starts.push(Start::rectangle(rows, cols));
        }
        Ok(())
    }

    /// Adds one start (a rectangle among them is then not added again by
    /// [`StartSet::add_rects`]).
    pub fn push(&mut self, start: Start) {
        if let Some(size) = start.rect {
            self.rect_sizes.insert(size);
        }
        self.starts.push(start);
    }
}

impl std::ops::Deref for StartSet {
    type Target = [Start];

    fn deref(&self) -> &[Start] {
        &self.starts
    }
}

/// The episodes of a pass: every start × scheduler × seed, with one move
/// budget. Build with [`RunMatrix::builder`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunMatrix {
    starts: StartSet,
    schedulers: Vec<Scheduler>,
    first_seed: u64,
    seeds: u64,
    max_moves: Option<u64>,
}

/// One episode of a run matrix: a start and the episode's settings.
#[derive(Clone, Debug)]
pub struct Run<'a> {
    pub start: &'a Start,
    pub sim: SimConfig,
}

impl RunMatrix {
    /// A builder over `starts` with every other setting at its default.
    pub fn builder(starts: StartSet) -> RunMatrixBuilder {
        RunMatrixBuilder(RunMatrix {
            starts,
            schedulers: vec![Scheduler::Sequential],
            first_seed: 0,
            seeds: 1,
            max_moves: None,
        })
    }

    pub fn starts(&self) -> &StartSet {
        &self.starts
    }

    pub fn schedulers(&self) -> &[Scheduler] {
        &self.schedulers
    }

    /// How many seeds the random scheduler runs, from
    /// [`first_seed`](Self::first_seed) on.
    pub fn seeds(&self) -> u64 {
        self.seeds
    }

    /// The random scheduler's first seed.
    pub fn first_seed(&self) -> u64 {
        self.first_seed
    }

    /// The random scheduler's seeds, `first_seed..first_seed + seeds`.
    pub fn seed_range(&self) -> std::ops::Range<u64> {
        self.first_seed..self.first_seed + self.seeds
    }

    /// The seeds one scheduler runs with: [`seed_range`](Self::seed_range)
    /// for the random one, `0` alone for the sequential one (it does not
    /// use the seed).
    fn seeds_for(&self, scheduler: Scheduler) -> std::ops::Range<u64> {
        match scheduler {
            Scheduler::Sequential => 0..1,
            Scheduler::Random => self.seed_range(),
        }
    }

    /// Every episode, starts first, then schedulers, then seeds.
    pub fn runs(&self) -> Vec<Run<'_>> {
        let mut out = Vec::new();
        for start in self.starts.iter() {
            for &scheduler in &self.schedulers {
                for seed in self.seeds_for(scheduler) {
                    let mut b = SimConfig::builder().scheduler(scheduler).seed(seed);
                    if let Some(m) = self.max_moves {
                        b = b.max_moves(m);
                    }
                    let sim = start
                        .sim_config(b)
                        .expect("validated by RunMatrixBuilder::build and the world file");
                    out.push(Run { start, sim });
                }
            }
        }
        out
    }
}

/// Builds a [`RunMatrix`]; each setting documents its default.
#[derive(Clone, Debug)]
pub struct RunMatrixBuilder(RunMatrix);

impl RunMatrixBuilder {
    /// The schedulers to run, in this order (duplicates are dropped).
    /// Default: sequential alone.
    pub fn schedulers(mut self, schedulers: &[Scheduler]) -> Self {
        let mut list = Vec::new();
        for &s in schedulers {
            if !list.contains(&s) {
                list.push(s);
            }
        }
        self.0.schedulers = list;
        self
    }

    /// How many seeds (1 ≤ N ≤ [`MAX_SEEDS`]) the random scheduler runs,
    /// from the first seed on. Default: 1.
    pub fn seeds(mut self, seeds: u64) -> Self {
        self.0.seeds = seeds;
        self
    }

    /// The random scheduler's first seed: seeds that a claim counts can
    /// then be kept out of a loop that learns from its episodes (teaching
    /// on `10..30`, measuring on `0..10`). Default: 0.
    pub fn first_seed(mut self, first: u64) -> Self {
        self.0.first_seed = first;
        self
    }

    /// The sequential scheduler, and the random one with `seeds` seeds
    /// (from the first seed) when `seeds` is not 0: the episodes enumeration, `diff` and `check`
    /// run.
    pub fn sequential_and_random(self, seeds: u64) -> Self {
        if seeds == 0 {
            self.schedulers(&[Scheduler::Sequential])
        } else {
            self.schedulers(&[Scheduler::Sequential, Scheduler::Random])
                .seeds(seeds)
        }
    }

    /// The move budget of every episode. Default: that of
    /// [`SimConfig::move_budget`].
    pub fn max_moves(mut self, max_moves: u64) -> Self {
        self.0.max_moves = Some(max_moves);
        self
    }

    /// Validates: at least one start, one scheduler, one seed and one move.
    pub fn build(self) -> Result<RunMatrix> {
        if self.0.starts.is_empty() {
            return Err(Error::usage("the start set is empty"));
        }
        if self.0.schedulers.is_empty() {
            return Err(Error::usage("give at least one scheduler"));
        }
        if self.0.seeds == 0 || self.0.seeds > MAX_SEEDS {
            return Err(Error::usage(format!(
                "the random scheduler runs 1 to {MAX_SEEDS} seeds, not {}",
                self.0.seeds
            )));
        }
        if self.0.first_seed.checked_add(self.0.seeds).is_none() {
            return Err(Error::usage(format!(
                "the seeds from {} on overflow",
                self.0.first_seed
            )));
        }
        if self.0.max_moves == Some(0) {
            return Err(Error::usage("the move budget must be at least 1"));
        }
        Ok(self.0)
    }
}

/// The defaults of one command's start set and episodes: what a person
/// gets who names no rectangle, scheduler or seed. Each command has one
/// (`lrc eval`'s is [`StartDefaults::EVAL`]); [`StartSpec`] fills them in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StartDefaults {
    rows: (u32, u32),
    cols: (u32, u32),
    schedulers: &'static [Scheduler],
    seeds: u64,
}

impl StartDefaults {
    /// `lrc eval`, `check` and `diff`: 2..8 × 2..8, the sequential
    /// scheduler.
    pub const EVAL: StartDefaults = StartDefaults {
        rows: (2, 8),
        cols: (2, 8),
        schedulers: &[Scheduler::Sequential],
        seeds: 1,
    };
    /// `lrc compile`'s enumeration: 2..8 × 2..8, the sequential scheduler
    /// and the random one with seeds 0..8.
    pub const COMPILE: StartDefaults = StartDefaults {
        rows: (2, 8),
        cols: (2, 8),
        schedulers: &[Scheduler::Sequential, Scheduler::Random],
        seeds: 8,
    };
    /// `lrc teach`'s examination: 2..8 × 2..8, both schedulers, random
    /// seeds 0..10.
    pub const TEACH: StartDefaults = StartDefaults {
        rows: (2, 8),
        cols: (2, 8),
        schedulers: &[Scheduler::Sequential, Scheduler::Random],
        seeds: 10,
    };
    /// `lrc verify`: 2..4 × 2..4 (it explores every turn order, so it has
    /// no schedulers or seeds).
    pub const VERIFY: StartDefaults = StartDefaults {
        rows: (2, 4),
        cols: (2, 4),
        schedulers: &[],
        seeds: 1,
    };

    /// The default rectangles.
    pub fn rects(&self) -> Rects {
        let span = |(lo, hi): (u32, u32)| Span { lo, hi };
        Rects::new(span(self.rows), span(self.cols))
    }
}

/// A start set and its episodes as a person names them on every command
/// (`--rect`, `--worlds`, `--generated`, `--scheduler`, `--seeds`,
/// `--seed`): each part optional, the command's [`StartDefaults`] filling in
/// the rest. One vocabulary, one set of defaults and checks, here.
#[derive(Clone, Debug, Default)]
pub struct StartSpec {
    /// Rectangles (`--rect`, repeatable). None given: the default
    /// rectangles, unless start worlds are given.
    pub rects: Vec<Rects>,
    /// Start worlds already read from files (`--worlds`; the caller reads
    /// them, so this module does no I/O).
    pub worlds: Vec<Start>,
    /// Random obstacle courses (`--generated N`, `--generated-seed S`).
    pub generated: Option<(u64, u64)>,
    /// The schedulers (`--scheduler`). None given: the command's, plus the
    /// random one when seeds are given.
    pub schedulers: Vec<Scheduler>,
    /// How many seeds the random scheduler runs (`--seeds`).
    pub seeds: Option<u64>,
    /// The random scheduler's first seed (`--seed`).
    pub first_seed: Option<u64>,
    /// The move budget of every episode (`--max-moves`).
    pub max_moves: Option<u64>,
}

/// At most this many generated courses in one start set.
pub const MAX_GENERATED: u64 = 10_000;

impl StartSpec {
    /// The start worlds: the rectangles given (or the defaults when neither
    /// rectangles nor worlds nor generated courses are), then the worlds,
    /// then the generated courses.
    pub fn starts(&self, defaults: &StartDefaults) -> Result<StartSet> {
        let mut starts = StartSet::new();
        if self.rects.is_empty() && self.worlds.is_empty() && self.generated.is_none() {
            starts.add_rects(defaults.rects())?;
        }
        for &rects in &self.rects {
            starts.add_rects(rects)?;
        }
        for start in &self.worlds {
            starts.push(start.clone());
        }
        if let Some((count, seed)) = self.generated {
            if count == 0 || count > MAX_GENERATED {
                return Err(Error::usage(format!(
                    "--generated {count}: from 1 to {MAX_GENERATED} courses"
                )));
            }
            for start in super::generated_courses(seed, count) {
                starts.push(start);
            }
        }
        Ok(starts)
    }

    /// The episodes: [`starts`](Self::starts) × schedulers × seeds. Seeds
    /// belong to the random scheduler, so `--seeds` or `--seed` with
    /// schedulers that leave it out is refused rather than ignored.
    pub fn run_matrix(&self, defaults: &StartDefaults) -> Result<RunMatrix> {
        let starts = self.starts(defaults)?;
        let seeded = self.seeds.is_some() || self.first_seed.is_some();
        let schedulers: Vec<Scheduler> = if !self.schedulers.is_empty() {
            self.schedulers.clone()
        } else {
            let mut list = defaults.schedulers.to_vec();
            if seeded && !list.contains(&Scheduler::Random) {
                list.push(Scheduler::Random);
            }
            list
        };
        if seeded && !schedulers.contains(&Scheduler::Random) {
            return Err(Error::usage(
                "--seeds and --seed choose the random scheduler's episodes, and --scheduler leaves it out",
            ));
        }
        let mut b = RunMatrix::builder(starts)
            .schedulers(&schedulers)
            .seeds(self.seeds.unwrap_or(defaults.seeds))
            .first_seed(self.first_seed.unwrap_or(0));
        if let Some(m) = self.max_moves {
            b = b.max_moves(m);
        }
        b.build()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_start_spec_fills_in_the_commands_defaults() {
        let m = StartSpec::default()
            .run_matrix(&StartDefaults::EVAL)
            .unwrap();
        assert_eq!(m.starts().len(), 49);
        assert_eq!(m.schedulers(), [Scheduler::Sequential]);
        let m = StartSpec::default()
            .run_matrix(&StartDefaults::COMPILE)
            .unwrap();
        assert_eq!(m.schedulers(), [Scheduler::Sequential, Scheduler::Random]);
        assert_eq!(m.seed_range(), 0..8);
    }

    #[test]
    fn seeds_bring_the_random_scheduler_unless_schedulers_leave_it_out() {
        let spec = StartSpec {
            seeds: Some(3),
            first_seed: Some(10),
            ..StartSpec::default()
        };
        let m = spec.run_matrix(&StartDefaults::EVAL).unwrap();
        assert_eq!(m.schedulers(), [Scheduler::Sequential, Scheduler::Random]);
        assert_eq!(m.seed_range(), 10..13);
        let refused = StartSpec {
            schedulers: vec![Scheduler::Sequential],
            ..spec
        }
        .run_matrix(&StartDefaults::EVAL)
        .unwrap_err()
        .to_string();
        assert!(refused.contains("--seeds"), "{refused}");
    }

    #[test]
    fn worlds_alone_replace_the_default_rectangles() {
        let spec = StartSpec {
            worlds: vec![Start::rectangle(3, 3)],
            ..StartSpec::default()
        };
        assert_eq!(spec.starts(&StartDefaults::VERIFY).unwrap().len(), 1);
        let spec = StartSpec {
            rects: vec!["2x2..3".parse().unwrap()],
            ..spec
        };
        assert_eq!(spec.starts(&StartDefaults::VERIFY).unwrap().len(), 3);
    }
    use crate::lattice::Pos;

    #[test]
    fn rectangles_are_parsed_and_limited_in_one_place() {
        let r: Rects = "2..8x2..8".parse().unwrap();
        assert_eq!(r.to_string(), "2..8x2..8");
        assert_eq!(r.single(), None);
        assert_eq!("4x3".parse::<Rects>().unwrap().single(), Some((4, 3)));
        assert_eq!("4x3..5".parse::<Rects>().unwrap().to_string(), "4x3..5");
        for bad in ["8by8", "2..8", "axb", "-1x2"] {
            let err = bad.parse::<Rects>().unwrap_err();
            assert!(err.contains("expected ROWSxCOLS"), "{bad}: {err}");
        }
        for bad in ["0x2", "8..2x2"] {
            let err = bad.parse::<Rects>().unwrap_err();
            assert!(err.contains("each side needs 1 ≤ A ≤ B"), "{bad}: {err}");
        }
        assert!("2000x2000"
            .parse::<Rects>()
            .unwrap_err()
            .contains("at most"));
        assert_eq!("4".parse::<Span>(), Ok(Span { lo: 4, hi: 4 }));
        assert!("8..2".parse::<Span>().unwrap_err().contains("1 ≤ A ≤ B"));
        let big: Rects = "1..1000x1..1000".parse().unwrap();
        let err = StartSet::rectangles(big).unwrap_err().to_string();
        assert!(
            err.contains("1..1000x1..1000 hold 250500250000 modules"),
            "{err}"
        );
        let far = World::new(true, [Pos::new(0, 0), Pos::new(1_000_000, 100)], []).unwrap();
        let err = Start::named("far.world", far).unwrap_err().to_string();
        assert!(err.contains("far.world: error: the world spans"), "{err}");
    }

    #[test]
    fn runs_come_starts_first_then_schedulers_then_seeds() {
        let starts = StartSet::rectangles("2x2..3".parse().unwrap()).unwrap();
        let m = RunMatrix::builder(starts)
            .sequential_and_random(2)
            .build()
            .unwrap();
        let runs: Vec<(String, Scheduler, u64)> = m
            .runs()
            .iter()
            .map(|r| (r.start.name.clone(), r.sim.scheduler(), r.sim.seed()))
            .collect();
        use Scheduler::{Random, Sequential};
        let want = [
            ("2x2", Sequential, 0),
            ("2x2", Random, 0),
            ("2x2", Random, 1),
            ("2x3", Sequential, 0),
            ("2x3", Random, 0),
            ("2x3", Random, 1),
        ]
        .map(|(n, s, seed)| (n.to_string(), s, seed));
        assert_eq!(runs, want);
        let seq = RunMatrix::builder(StartSet::default_rectangles())
            .sequential_and_random(0)
            .build()
            .unwrap();
        assert_eq!(seq.runs().len(), 49);
        assert!(RunMatrix::builder(StartSet::new()).build().is_err());
        let err = RunMatrix::builder(StartSet::default_rectangles())
            .seeds(0)
            .build()
            .unwrap_err()
            .to_string();
        assert!(!err.contains("--"), "library errors name no flags: {err}");
    }

    #[test]
    fn the_random_seeds_may_start_anywhere() {
        let m = RunMatrix::builder(StartSet::rectangles("2x2".parse().unwrap()).unwrap())
            .sequential_and_random(3)
            .first_seed(10)
            .build()
            .unwrap();
        let seeds: Vec<(Scheduler, u64)> = m
            .runs()
            .iter()
            .map(|r| (r.sim.scheduler(), r.sim.seed()))
            .collect();
        use Scheduler::{Random, Sequential};
        assert_eq!(
            seeds,
            [(Sequential, 0), (Random, 10), (Random, 11), (Random, 12)]
        );
        assert_eq!(m.seed_range(), 10..13);
        assert!(RunMatrix::builder(StartSet::default_rectangles())
            .seeds(2)
            .first_seed(u64::MAX)
            .build()
            .is_err());
    }
}
