//! One episode: rounds of turns until success, a disconnecting move, a
//! round without a move, or the move budget.
//!
//! The order of the checks in a turn follows `MODEL.md` to the letter: the
//! module reads its window as the world is at that moment, STAY does
//! nothing, a move that breaks a local rule is `blocked` (counted, nothing
//! moves), a move that passes every rule but connectivity ends the episode,
//! and after each executed move success is tested before the budget. A key
//! design decision is that success is tested on the exact integer sum of
//! x-coordinates (advance ≥ goal · modules, the goal 5 cells unless the
//! start world sets another), so no rounding can decide it.

use crate::lattice::{check_local, Cell, Pos, World};
use crate::runtime::{Controller, Label, WindowKey};

use super::decider::{Decider, Turns, Windows};
use super::grid::Grid;
use super::scheduler::TurnOrder;
use super::trace::{Trace, TraceMove};
use super::SimConfig;

/// How an episode ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The centre of mass advanced by the goal distance (5 cells unless the
    /// start world sets another) or more in x.
    Success,
    /// The module at `from` decided `dir`, legal but for connectivity.
    Disconnected { from: Pos, dir: Label },
    /// A whole round passed without a move.
    Stuck,
    /// The move budget ran out.
    Timeout,
}

impl Outcome {
    /// The name used in traces and JSON: `success`, `disconnected`,
    /// `stuck`, `timeout`.
    pub const fn name(self) -> &'static str {
        match self {
            Outcome::Success => "success",
            Outcome::Disconnected { .. } => "disconnected",
            Outcome::Stuck => "stuck",
            Outcome::Timeout => "timeout",
        }
    }

    pub const fn is_success(self) -> bool {
        matches!(self, Outcome::Success)
    }
}

/// What one episode did.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeReport {
    pub outcome: Outcome,
    /// Executed moves.
    pub moves: u64,
    /// Rounds started, the last one included.
    pub rounds: u64,
    /// Decided moves that broke a local rule.
    pub blocked: u64,
    /// The centre of mass's advance in x after the executed moves.
    pub com_dx: f64,
    /// The trace, when the configuration asked for it.
    pub trace: Option<Trace>,
}

/// Runs one episode of `controller` from `world`.
pub fn run_episode(world: &World, controller: &dyn Controller, cfg: &SimConfig) -> EpisodeReport {
    run_episode_observed(world, controller, cfg, |_, _, _, _| {})
}

/// Runs one episode and calls `observe(grid, position, window, label)` at
/// every decision, before the decision takes effect (the enumeration pass
/// collects every window a controller reaches this way).
pub fn run_episode_observed(
    world: &World,
    controller: &dyn Controller,
    cfg: &SimConfig,
    observe: impl FnMut(&Grid, Pos, WindowKey, Label),
) -> EpisodeReport {
    run_turns(world, &mut Windows(controller), cfg, observe)
}

/// Runs one episode of any [`Decider`] (a window controller or the
/// planner): an error when the decider refuses the start world
/// ([`Decider::begin`]).
pub fn run_decided(
    world: &World,
    decider: &dyn Decider,
    cfg: &SimConfig,
) -> crate::Result<EpisodeReport> {
    run_decided_observed(world, decider, cfg, |_, _, _, _| {})
}

/// [`run_decided`] with an observer, as [`run_episode_observed`]. A turn
/// the decider has no answer for is STAY.
pub fn run_decided_observed(
    world: &World,
    decider: &dyn Decider,
    cfg: &SimConfig,
    observe: impl FnMut(&Grid, Pos, WindowKey, Label),
) -> crate::Result<EpisodeReport> {
    let mut turns = decider.begin(world, cfg.goal_dx())?;
    Ok(run_turns(world, &mut *turns, cfg, observe))
}

/// The episode loop, for any turns' decisions.
fn run_turns(
    world: &World,
    decide: &mut dyn Turns,
    cfg: &SimConfig,
    mut observe: impl FnMut(&Grid, Pos, WindowKey, Label),
) -> EpisodeReport {
    let mut grid = Grid::new(world);
    let n = grid.len();
    let budget = cfg.move_budget(n);
    let start_sum = grid.sum_x();
    let mut turns = TurnOrder::new(cfg.scheduler(), cfg.seed(), n);
    let goal = cfg.goal_dx() as i64 * n as i64;
    let mut trace = cfg
        .record_trace()
        .then(|| Trace::start(world, cfg.goal_dx()));
    let (mut moves, mut rounds, mut blocked) = (0u64, 0u64, 0u64);
    let outcome = 'episode: loop {
        rounds += 1;
        let order = turns.next_round(&grid).to_vec();
        let mut moved = false;
        for m in order {
            let from = grid.pos(m);
            let key = grid.key(m);
            let dir = decide.decide(&grid, from, key).unwrap_or(Label::Stay);
            observe(&grid, from, key, dir);
            if dir == Label::Stay {
                continue;
            }
            let local = check_local(|dx, dy| key.at(dx, dy).unwrap_or(Cell::Empty), dir);
            if local.is_err() {
                blocked += 1;
                continue;
            }
            let to = from.step(dir);
            if !grid.connected_without(from) {
                if let Some(t) = trace.as_mut() {
                    t.moves.push(TraceMove {
                        step: moves + 1,
                        from,
                        to,
                        dir,
                        disconnects: true,
                    });
                }
                break 'episode Outcome::Disconnected { from, dir };
            }
            grid.relocate(m, to);
            moves += 1;
            moved = true;
            if let Some(t) = trace.as_mut() {
                t.moves.push(TraceMove {
                    step: moves,
                    from,
                    to,
                    dir,
                    disconnects: false,
                });
            }
            if grid.sum_x() - start_sum >= goal {
                break 'episode Outcome::Success;
            }
            if moves >= budget {
                break 'episode Outcome::Timeout;
            }
        }
        if !moved {
            break Outcome::Stuck;
        }
    };
    let com_dx = if n == 0 {
        0.0
    } else {
        (grid.sum_x() - start_sum) as f64 / n as f64
    };
    if let Some(t) = trace.as_mut() {
        t.finish(outcome, moves, rounds, com_dx);
    }
    EpisodeReport {
        outcome,
        moves,
        rounds,
        blocked,
        com_dx,
        trace,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::test_world;
    use crate::runtime::FnController;
    use crate::sim::Scheduler;

    fn cfg() -> SimConfig {
        SimConfig::builder().record_trace(true).build().unwrap()
    }

    fn is(key: WindowKey, dx: i32, dy: i32, cell: Cell) -> bool {
        key.at(dx, dy) == Some(cell)
    }

    /// Rolls the westmost bottom module over its east neighbour and down
    /// the other side: a two-module wheel that advances.
    fn roll(key: WindowKey) -> Label {
        if is(key, 1, 0, Cell::Module)
            && is(key, 0, 1, Cell::Empty)
            && is(key, 1, 1, Cell::Empty)
            && !is(key, 0, -1, Cell::Module)
        {
            Label::NE
        } else if is(key, 0, -1, Cell::Module)
            && is(key, 1, 0, Cell::Empty)
            && is(key, 1, -1, Cell::Empty)
        {
            Label::SE
        } else {
            Label::Stay
        }
    }

    /// Swings up onto the east neighbour and back down: never advances.
    fn swing(key: WindowKey) -> Label {
        if is(key, 1, 0, Cell::Module) && is(key, 0, 1, Cell::Empty) && is(key, 1, 1, Cell::Empty) {
            Label::NE
        } else if is(key, 0, -1, Cell::Module)
            && is(key, -1, 0, Cell::Empty)
            && is(key, -1, -1, Cell::Empty)
        {
            Label::SW
        } else {
            Label::Stay
        }
    }

    #[test]
    fn a_rolling_pair_succeeds() {
        let world = World::rectangle(1, 2);
        let r = run_episode(&world, &FnController(roll), &cfg());
        assert_eq!(r.outcome, Outcome::Success);
        assert_eq!((r.moves, r.blocked), (10, 0));
        assert_eq!(r.com_dx, 5.0);
        insta::assert_snapshot!(r.trace.unwrap().to_jsonl());
    }

    #[test]
    fn always_east_on_a_rectangle_is_blocked_and_stuck() {
        let world = World::rectangle(3, 3);
        let r = run_episode(&world, &FnController(|_| Label::E), &cfg());
        assert_eq!(r.outcome, Outcome::Stuck);
        assert_eq!((r.moves, r.rounds, r.blocked), (0, 1, 9));
        insta::assert_snapshot!(r.trace.unwrap().to_jsonl());
    }

    #[test]
    fn pulling_a_cut_module_away_disconnects() {
        // The module at (0, 1) holds (0, 0) to the rest; it may slide east
        // under the roof, which cuts (0, 0) off.
        let world = test_world(
            "
            ooo.
            o.o.
            o.o.
            ====",
        );
        let cut = world.window(Pos::new(0, 1));
        let pull = FnController(move |k| if k == cut { Label::E } else { Label::Stay });
        let r = run_episode(&world, &pull, &cfg());
        assert_eq!(
            r.outcome,
            Outcome::Disconnected {
                from: Pos::new(0, 1),
                dir: Label::E
            }
        );
        assert_eq!(r.moves, 0);
        let trace = r.trace.unwrap();
        assert!(trace.moves[0].disconnects);
        insta::assert_snapshot!(trace.to_jsonl());
    }

    #[test]
    fn a_swing_that_goes_nowhere_times_out() {
        let world = World::rectangle(1, 2);
        let cfg = SimConfig::builder()
            .max_moves(7)
            .record_trace(true)
            .build()
            .unwrap();
        let r = run_episode(&world, &FnController(swing), &cfg);
        assert_eq!(r.outcome, Outcome::Timeout);
        assert_eq!(r.moves, 7);
        assert_eq!(r.com_dx, 0.5, "stopped with the swinger on top");
        insta::assert_snapshot!(r.trace.unwrap().to_jsonl());
    }

    #[test]
    fn a_random_episode_is_pinned_by_its_seed() {
        // The portable permutation in action: this trace must not change
        // from one platform or version to the next.
        let world = World::rectangle(2, 3);
        let cfg = SimConfig::builder()
            .scheduler(Scheduler::Random)
            .seed(2)
            .max_moves(12)
            .record_trace(true)
            .build()
            .unwrap();
        let busy = FnController(|k: WindowKey| {
            let h = k.bits().wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 60;
            Label::from_index((h % 9) as u8).unwrap()
        });
        let r = run_episode(&world, &busy, &cfg);
        assert_eq!(
            run_episode(&world, &busy, &cfg),
            r,
            "same seed, same episode"
        );
        insta::assert_snapshot!(r.trace.unwrap().to_jsonl());
    }

    #[test]
    fn the_default_budget_scales_with_the_robot() {
        let cfg = SimConfig::default();
        assert_eq!(cfg.move_budget(4), 1000);
        assert_eq!(cfg.move_budget(64), 6400);
        assert!(SimConfig::builder().max_moves(0).build().is_err());
        let far = SimConfig::builder().goal_dx(22).build().unwrap();
        assert_eq!(far.move_budget(49), 20 * 22 * 49);
        assert!(SimConfig::builder().goal_dx(0).build().is_err());
    }

    #[test]
    fn the_goal_distance_is_honoured() {
        // The rolling pair advances half a cell a move: ten moves make the
        // default goal of 5 cells, but under a goal of 12 the same ten
        // moves are only part of the way, and the episode goes on to 24.
        let world = World::rectangle(1, 2);
        let far = |max_moves| {
            let cfg = SimConfig::builder()
                .goal_dx(12)
                .max_moves(max_moves)
                .record_trace(true)
                .build()
                .unwrap();
            run_episode(&world, &FnController(roll), &cfg)
        };
        let short = far(10);
        assert_eq!((short.outcome, short.com_dx), (Outcome::Timeout, 5.0));
        let whole = far(1000);
        assert_eq!((whole.outcome, whole.moves), (Outcome::Success, 24));
        assert_eq!(whole.com_dx, 12.0);
        let text = whole.trace.unwrap().to_jsonl();
        assert!(
            text.starts_with(
                r#"{"lrc_trace":1,"floor":true,"modules":[[0,0],[1,0]],"obstacles":[],"goal_dx":12}"#
            ),
            "{text}"
        );
        // The default goal is not written.
        let five = run_episode(&world, &FnController(roll), &cfg());
        assert!(!five.trace.unwrap().to_jsonl().contains("goal_dx"));
    }

    #[test]
    fn keys_seen_by_the_observer_are_the_reference_windows() {
        // A busy controller on a rectangle: every decision's key must be
        // the plain model's window of that module, as the grid is then.
        let world = World::rectangle(3, 4);
        let busy = FnController(|k: WindowKey| {
            let h = k.bits().wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 60;
            Label::from_index((h % 9) as u8).unwrap()
        });
        for scheduler in Scheduler::ALL {
            let cfg = SimConfig::builder()
                .scheduler(scheduler)
                .seed(3)
                .max_moves(200)
                .build()
                .unwrap();
            let mut decisions = 0;
            let r = run_episode_observed(&world, &busy, &cfg, |grid, p, key, _| {
                assert_eq!(key, grid.to_world().window(p));
                decisions += 1;
            });
            assert!(decisions >= r.moves + r.blocked);
        }
    }

    #[test]
    fn a_round_gives_each_module_one_turn_even_after_it_moved() {
        // The roller's first module moves east (NE) in round 1; sorted by
        // its new x it would come after its neighbour, but it gets no
        // second turn in that round.
        let world = World::rectangle(1, 2);
        let mut turns = Vec::new();
        let cfg = SimConfig::builder().max_moves(3).build().unwrap();
        run_episode_observed(&world, &FnController(roll), &cfg, |_, p, _, l| {
            turns.push((p.x, p.y, l.name()))
        });
        assert_eq!(
            turns,
            [
                (0, 0, "NE"),
                (1, 0, "STAY"),
                (1, 0, "STAY"),
                (1, 1, "SE"),
                (1, 0, "NE")
            ]
        );
    }
}
