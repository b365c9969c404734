//! The verifier (`lrc verify`): every configuration a controller's robot can
//! reach from each start world when any module may take the next turn, and
//! per start a verdict on safety (no reachable disconnection) and progress
//! (success stays reachable; no trap), with the shortest counterexamples.
//!
//! The semantics is interleaving: from a configuration, any module may take
//! the next turn. Its decision (read from its window, as in an episode) is
//! STAY or a move blocked by a local rule (no edge: nothing changes), a legal
//! move (an edge to the new configuration) or a move legal but for
//! connectivity (a **disconnection**). Every round order of `MODEL.md`,
//! sequential or random, is a sequence of such turns, so what cannot happen
//! here cannot happen in any episode; the converse does not hold (some
//! interleavings are no round order's), which is why cycles an unfair order
//! needs are reported apart from certain failures.
//!
//! A key design decision is the representation: configurations are
//! absolute, and a configuration whose centre of mass has advanced by the
//! start's goal distance (`Start::goal_dx`, 5 unless a world file sets
//! another) is a success state, a sink. Taking configurations up to
//! translation would merge the revisited shapes of a rolling gait, but
//! success would then be a property of paths (the sum of the shifts along
//! them), not of states, and with obstacles there is no translation symmetry
//! at all; with success as a sink both kinds of world are searched the same
//! way, progress is plain reachability, and the success threshold keeps an
//! eastward gait's state space finite. A controller that drifts west for ever
//! has an infinite state space: its search hits the bound and says so.
//!
//! Passes: [`explore`] (breadth first, the queue is the state list, blocks
//! of it expanded in parallel, decisions memoised per window), [`properties`]
//! (strongly connected components, Tarjan over the compressed rows), [`counterexample`]
//! (traces, pictures, demonstration stubs). [`verify`] runs them on a start
//! set; the verdicts are exact when a search completes, and a search that hit
//! the state bound is never reported safe.

mod cells;
mod config;
mod counterexample;
mod decisions;
mod expand;
mod explore;
mod index;
mod properties;
mod report;
mod wire;
pub mod workers;

use std::time::Instant;

use crate::diag::{Diagnostic, Error, Result};
use crate::progress::Progress;
use crate::runtime::Controller;
use crate::sim::Start;

pub use cells::{Cells, NARROW_MODULES, U256};
pub use config::{Config, Space, MAX_MODULES, MAX_NARROW_MODULES};
pub use counterexample::{Counterexample, Kind, Recall};
pub use config::Key;
pub use decisions::{Decided, Decisions};
pub use explore::{
    explore, explore_as, explore_within, BeyondLimit, Bounds, Disconnection, Explored, Stop, ANALYSIS_BYTES_PER_STATE,
};
pub use index::QuickHasher;
pub use properties::{properties, Properties, Trap, TrapKind};

/// The largest state bound: states are numbered in 32 bits, and a search
/// may pass its bound by one state's successors.
pub const MAX_STATE_BOUND: usize = 1 << 31;

/// What one stored state may cost at the peak of a search and its analysis,
/// in bytes, counted high: its key (16), parent (4), success flag (1),
/// edge offset (4) and edges (4 each, about 4 of them), its slot in the hash
/// table (5 bytes a slot, tables between 7/16 and 7/8 full, twice that
/// while the table grows), the spare capacity of the growing lists, then
/// the analysis ([`ANALYSIS_BYTES_PER_STATE`]). What a search really took
/// is in its report (`StartReport::peak_bytes`).
pub const BYTES_PER_STATE: u64 = 120;

/// The memory one search of at most `max_states` states may take:
/// [`BYTES_PER_STATE`] per state.
pub fn memory_estimate(max_states: usize) -> u64 {
    (max_states as u64).saturating_mul(BYTES_PER_STATE)
}

/// The settings of a verification. Build with [`VerifySettings::builder`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VerifySettings {
    max_states: usize,
    max_memory: u64,
    counterexamples: usize,
}

impl VerifySettings {
    pub fn builder() -> VerifySettingsBuilder {
        VerifySettingsBuilder(VerifySettings {
            max_states: 2_000_000,
            max_memory: DEFAULT_MAX_MEMORY,
            counterexamples: 3,
        })
    }

    pub fn max_states(&self) -> usize {
        self.max_states
    }

    pub fn max_memory(&self) -> u64 {
        self.max_memory
    }

    pub fn counterexamples(&self) -> usize {
        self.counterexamples
    }
}

/// The memory bound of a search unless set: 4 GiB (the binary sets it from
/// the memory the machine has available).
pub const DEFAULT_MAX_MEMORY: u64 = 4 << 30;

impl Default for VerifySettings {
    fn default() -> Self {
        VerifySettings::builder()
            .build()
            .expect("the defaults are valid")
    }
}

/// Builds [`VerifySettings`]; each setting documents its default.
#[derive(Clone, Debug)]
pub struct VerifySettingsBuilder(VerifySettings);

impl VerifySettingsBuilder {
    /// States stored per start before the search stops (and says it is
    /// incomplete). Default 2 000 000 (about 130 MB for the states, their
    /// index and edges).
    pub fn max_states(mut self, n: usize) -> Self {
        self.0.max_states = n;
        self
    }

    /// Bytes one start's search and its analysis may take (the store's
    /// lists and hash table and the analysis's arrays, counted high); the
    /// search stops before a block that could pass it and says so, like at
    /// the state bound. Starts are searched one after another, so this is
    /// the verification's bound too. Default [`DEFAULT_MAX_MEMORY`].
    pub fn max_memory(mut self, bytes: u64) -> Self {
        self.0.max_memory = bytes;
        self
    }

    /// Counterexamples kept per kind and start, shortest first (the counts
    /// are always complete). Default 3.
    pub fn counterexamples(mut self, n: usize) -> Self {
        self.0.counterexamples = n;
        self
    }

    /// Validates: at least one state, at most [`MAX_STATE_BOUND`].
    pub fn build(self) -> Result<VerifySettings> {
        if self.0.max_states == 0 {
            return Err(Error::usage(
                "the state bound of a verification must be at least 1 state per start",
            ));
        }
        if self.0.max_states > MAX_STATE_BOUND {
            return Err(Error::usage(format!(
                "the state bound of a verification must be at most {MAX_STATE_BOUND} states per start, not {}",
                self.0.max_states
            )));
        }
        Ok(self.0)
    }
}

/// A verdict on one property of one start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Proved over every reachable configuration.
    Holds,
    /// A counterexample exists (exact, complete search or not).
    Fails,
    /// No counterexample among the states explored, but the search hit the
    /// bound: nothing is proved.
    Unknown,
}

impl Verdict {
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "fails",
            Verdict::Unknown => "unknown",
        }
    }
}

/// What the verifier found on one start world.
#[derive(Clone, Debug)]
pub struct StartReport {
    pub name: String,
    pub modules: usize,
    /// The advance of the centre of mass that is success (the start
    /// world's goal distance, 5 unless its file sets another).
    pub goal_dx: u32,
    /// Configurations stored (the start, success states and the open
    /// frontier included).
    pub states: usize,
    /// Configurations whose every turn was examined.
    pub expanded: usize,
    /// Legal moves between stored configurations.
    pub edges: usize,
    /// Configurations at the goal.
    pub success_states: usize,
    /// Whether every reachable configuration was expanded (the state bound
    /// was not hit and no move passed the coordinate limit).
    pub complete: bool,
    /// Whether a bound (states or memory) stopped the search.
    pub bound_hit: bool,
    /// Whether it was the memory bound.
    pub memory_hit: bool,
    /// The deepest d such that every configuration reachable in d moves or
    /// fewer was expanded: no disconnecting decision and no deadlock there
    /// (for an incomplete search, what it proved). `None` when not even
    /// the start was expanded.
    pub proved_depth: Option<usize>,
    /// The bytes the store and the analysis held at their peak: the
    /// lists as written, the hash table's allocation (both tables while it
    /// grows), the analysis's arrays; the shared decision memo and
    /// allocator overhead not counted. For a search in worker processes,
    /// the sum of every process's peak.
    pub peak_bytes: u64,
    /// For a search in worker processes: the coordinator's peak (the
    /// graph and its analysis), then each worker's (its share of the
    /// store). Empty for a search in one process.
    pub process_peak_bytes: Vec<u64>,
    /// Legal moves not followed because they pass lrc's 16-bit
    /// coordinates (a robot without a floor walking away).
    pub beyond_limit: usize,
    pub safety: Verdict,
    pub progress: Verdict,
    /// Disconnecting decisions (configuration, module) found.
    pub disconnecting_moves: usize,
    /// Configurations with at least one disconnecting decision.
    pub disconnecting_states: usize,
    pub deadlocks: usize,
    /// Configurations where the only moves decided disconnect.
    pub disconnect_traps: usize,
    /// Livelocks (bottom components with a cycle) and their configurations.
    pub livelocks: usize,
    pub livelock_states: usize,
    /// Configurations from which success is certainly unreachable.
    pub doomed_states: usize,
    /// Cycles only an unfair order keeps the robot in, and their states.
    pub unfair_cycles: usize,
    pub unfair_states: usize,
    /// The shortest counterexamples, at most the setting's number per kind,
    /// by kind then length.
    pub counterexamples: Vec<Counterexample>,
    /// Wall-clock seconds of this start's search and analysis.
    pub seconds: f64,
}

impl StartReport {
    /// Bytes per state stored at the peak ([`StartReport::peak_bytes`]).
    pub fn bytes_per_state(&self) -> f64 {
        self.peak_bytes as f64 / self.states.max(1) as f64
    }

    /// Both properties proved.
    pub fn is_clean(&self) -> bool {
        self.safety == Verdict::Holds && self.progress == Verdict::Holds
    }
}

/// What the verifier found on a start set.
#[derive(Clone, Debug)]
pub struct Report {
    pub starts: Vec<StartReport>,
    pub settings: VerifySettings,
    /// Distinct windows the controller was asked about.
    pub windows: usize,
    pub seconds: f64,
}

impl Report {
    /// Every property proved on every start (so every search completed).
    pub fn is_clean(&self) -> bool {
        self.starts.iter().all(StartReport::is_clean)
    }

    pub fn states(&self) -> usize {
        self.starts.iter().map(|s| s.states).sum()
    }

    /// Every counterexample, start by start.
    pub fn counterexamples(&self) -> impl Iterator<Item = &Counterexample> {
        self.starts.iter().flat_map(|s| s.counterexamples.iter())
    }
}

/// Checks that every start can be verified: connected, at most
/// [`MAX_MODULES`] modules, encodable.
pub fn check_starts(starts: &[Start]) -> Result<()> {
    if starts.is_empty() {
        return Err(Error::usage("the start set is empty"));
    }
    for s in starts {
        let n = s.world.modules().len();
        if n == 0 {
            return Err(Diagnostic::file(&s.name, "the start world has no module").into());
        }
        if n > MAX_MODULES {
            return Err(Diagnostic::file(
                &s.name,
                format!(
                    "the start world has {n} modules: lrc verify handles at most {MAX_MODULES} (every configuration of a larger robot does not fit the 256-bit encoding, and its state space outgrows any bound)"
                ),
            )
            .into());
        }
        if !s.world.is_connected() {
            return Err(
                Diagnostic::file(&s.name, "the start world is not one connected robot").into(),
            );
        }
        let modules: Vec<_> = s.world.modules().iter().copied().collect();
        if Config::<U256>::encode(&modules).is_err() {
            return Err(Diagnostic::file(
                &s.name,
                "the start world lies too far from the origin to encode (x, y must fit 16 bits)",
            )
            .into());
        }
    }
    Ok(())
}

/// Verifies `controller` on every start of `starts` (in parallel, results in
/// start order), reporting one step per start verified to `progress`.
pub fn verify(
    controller: &dyn Controller,
    starts: &[Start],
    settings: &VerifySettings,
    progress: &dyn Progress,
) -> Result<Report> {
    let bar = progress.stage("verify", starts.len() as u64);
    check_starts(starts)?;
    let clock = Instant::now();
    let decisions = Decisions::new(controller);
    // One start after another, each search parallel inside: the memory
    // bound is then the whole verification's, and the biggest start (which
    // dominates) still uses every core.
    let reports: Vec<StartReport> = starts
        .iter()
        .map(|s| {
            let r = verify_start(&decisions, s, settings);
            bar.inc(1);
            r
        })
        .collect();
    Ok(Report {
        starts: reports,
        settings: settings.clone(),
        windows: decisions.len(),
        seconds: clock.elapsed().as_secs_f64(),
    })
}

/// The analysis's arrays for `states` states ([`properties`]), without its
/// stacks (`Properties::stack_bytes` says how deep they went).
pub(crate) fn analysis_bytes(states: usize) -> u64 {
    // Pearce's number; open, can-succeed, component answer.
    states as u64 * (4 + 3)
}

/// The search, the properties and the counterexamples of one start, with
/// 128-bit keys when the robot is small enough ([`NARROW_MODULES`]) and
/// 256-bit ones otherwise.
fn verify_start(decisions: &Decisions, start: &Start, settings: &VerifySettings) -> StartReport {
    if start.world.modules().len() <= NARROW_MODULES {
        verify_start_as::<u128>(decisions, start, settings)
    } else {
        verify_start_as::<U256>(decisions, start, settings)
    }
}

fn verify_start_as<B: Cells>(
    decisions: &Decisions,
    start: &Start,
    settings: &VerifySettings,
) -> StartReport {
    let clock = Instant::now();
    let bounds = Bounds {
        max_states: settings.max_states,
        max_memory: settings.max_memory,
    };
    let ex = explore_as::<B>(&start.world, decisions, start.goal_dx, bounds, |_| {})
        .expect("check_starts refused starts that do not encode");
    let props = properties(&ex);
    let peak_bytes = ex
        .store_bytes
        .max(ex.graph_bytes + analysis_bytes(ex.states.len()) + props.stack_bytes);
    let picked = Picked::of(&ex, &props, settings.counterexamples);
    let mut report = summarise(
        &ex,
        &props,
        &picked,
        &ex,
        decisions.controller(),
        start,
        peak_bytes,
    );
    report.seconds = clock.elapsed().as_secs_f64();
    report
}

/// The states a start's counterexamples are made of, chosen on the graph
/// alone: the first disconnections (in state order, so the shallowest),
/// the shallowest deadlocks, and per livelock and unfair cycle its
/// shallowest state and the shortest cycle through it.
pub(crate) struct Picked {
    disconnections: Vec<Disconnection>,
    deadlocks: Vec<u32>,
    /// (entry, the cycle after it, the component's size).
    livelocks: Vec<(u32, Vec<u32>, usize)>,
    unfair: Vec<(u32, Vec<u32>, usize)>,
}

impl Picked {
    pub(crate) fn of<B>(ex: &Explored<B>, props: &Properties, keep: usize) -> Picked {
        let deadlocks = props
            .traps
            .iter()
            .filter(|t| t.kind == TrapKind::Deadlock)
            .take(keep)
            .map(|t| t.states[0])
            .collect();
        let livelocks = props
            .traps
            .iter()
            .filter(|t| t.kind == TrapKind::Livelock)
            .take(keep)
            .map(|t| {
                let entry = t.states[0];
                (entry, properties::cycle_through(ex, &t.states, entry), t.states.len())
            })
            .collect();
        let unfair = props
            .unfair_cycles
            .iter()
            .take(keep)
            .map(|c| (c[0], properties::cycle_through(ex, c, c[0]), c.len()))
            .collect();
        Picked {
            disconnections: ex.disconnections.iter().take(keep).copied().collect(),
            deadlocks,
            livelocks,
            unfair,
        }
    }

    /// Every state whose path from the start and configuration the
    /// counterexamples need (their paths' other states come with the paths).
    pub(crate) fn states(&self) -> Vec<u32> {
        let mut s: Vec<u32> = self.disconnections.iter().map(|d| d.state).collect();
        s.extend(&self.deadlocks);
        for (entry, cycle, _) in self.livelocks.iter().chain(&self.unfair) {
            s.push(*entry);
            s.extend(cycle);
        }
        s.sort_unstable();
        s.dedup();
        s
    }
}

/// The report of one searched start from its graph, its properties, the
/// counterexamples picked and what recalls their paths (`seconds` 0: the
/// caller times it).
pub(crate) fn summarise<B>(
    ex: &Explored<B>,
    props: &Properties,
    picked: &Picked,
    recall: &dyn Recall,
    controller: &dyn Controller,
    start: &Start,
    peak_bytes: u64,
) -> StartReport {
    let complete = ex.complete();
    let mut examples = Vec::new();
    for (rank, d) in picked.disconnections.iter().enumerate() {
        examples.push(counterexample::disconnection(
            recall,
            &start.name,
            rank + 1,
            d.state,
            d.from,
            d.dir,
        ));
    }
    let count = |kind: TrapKind| props.traps.iter().filter(|t| t.kind == kind).count();
    for (rank, &state) in picked.deadlocks.iter().enumerate() {
        examples.push(counterexample::deadlock(
            recall,
            controller,
            &start.name,
            rank + 1,
            state,
        ));
    }
    let livelocks: Vec<&Trap> = props
        .traps
        .iter()
        .filter(|t| t.kind == TrapKind::Livelock)
        .collect();
    for (kind, cycles) in [(Kind::Livelock, &picked.livelocks), (Kind::UnfairCycle, &picked.unfair)] {
        for (rank, (entry, cycle, size)) in cycles.iter().enumerate() {
            examples.push(counterexample::cycle(
                recall,
                kind,
                &start.name,
                rank + 1,
                *entry,
                cycle,
                *size,
            ));
        }
    }
    let disconnecting_states = {
        let mut s: Vec<u32> = ex.disconnections.iter().map(|d| d.state).collect();
        s.dedup();
        s.len()
    };
    let verdict = |failed: bool| {
        if failed {
            Verdict::Fails
        } else if complete {
            Verdict::Holds
        } else {
            Verdict::Unknown
        }
    };
    StartReport {
        name: start.name.clone(),
        modules: start.world.modules().len(),
        goal_dx: start.goal_dx,
        states: ex.states.len(),
        expanded: ex.expanded,
        edges: ex.targets.len(),
        success_states: ex.success.iter().filter(|&&s| s).count(),
        complete,
        bound_hit: ex.bound_hit(),
        memory_hit: ex.stop == Some(Stop::Memory),
        proved_depth: ex.proved_depth(),
        peak_bytes,
        process_peak_bytes: Vec::new(),
        beyond_limit: ex.beyond_limit.len(),
        safety: verdict(!ex.disconnections.is_empty()),
        progress: verdict(props.doomed() > 0),
        disconnecting_moves: ex.disconnections.len(),
        disconnecting_states,
        deadlocks: count(TrapKind::Deadlock),
        disconnect_traps: count(TrapKind::DisconnectOnly),
        livelocks: livelocks.len(),
        livelock_states: livelocks.iter().map(|t| t.states.len()).sum(),
        doomed_states: props.doomed(),
        unfair_cycles: props.unfair_cycles.len(),
        unfair_states: props.unfair_cycles.iter().map(Vec::len).sum(),
        counterexamples: examples,
        seconds: 0.0,
    }
}
