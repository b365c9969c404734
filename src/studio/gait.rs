//! Watching a gait: one episode of a controller on the page's world, as
//! `lrc sim` runs it, with the window and the rule behind every executed
//! move.
//!
//! The episode is the simulator's ([`crate::sim::run_decided_observed`],
//! the controller as [`crate::controllers::load_decider`] loads it), so
//! its moves are the lines of `lrc sim --trace`; the observer keeps each
//! decided move that passes the local rules, which are, in order, the
//! executed moves and a final disconnecting one (the episode loop's own
//! test), and the page steps through them.

use serde_json::{json, Value};

use super::world::WorldJson;
use super::{field, optional, Answer, Refusal, Studio};
use crate::lattice::{check_local, Cell, Label, Pos, WindowKey};
use crate::sim::{Scheduler, SimConfig, Start};

/// The largest move budget the page may ask for.
pub const MAX_MOVES: u64 = 50_000;

/// The 5×5 window as five rows, north first: `o` module, `#` obstacle,
/// `.` empty.
pub(crate) fn window_rows(key: WindowKey) -> Vec<String> {
    (-2..=2)
        .rev()
        .map(|dy| {
            (-2..=2)
                .map(|dx| match key.at(dx, dy) {
                    Some(Cell::Module) => 'o',
                    Some(Cell::Obstacle) => '#',
                    _ => '.',
                })
                .collect()
        })
        .collect()
}

/// One move as the page steps through it: the trace's line, the mover's
/// window before it and the rule that decided it, when there is one.
pub(crate) fn move_json(m: &crate::sim::TraceMove, key: WindowKey, rule: Option<String>) -> Value {
    json!({
        "step": m.step,
        "from": [m.from.x, m.from.y],
        "to": [m.to.x, m.to.y],
        "dir": m.dir.name(),
        "disconnects": m.disconnects,
        "window": window_rows(key),
        "rule": rule,
    })
}

/// `/api/play {controller, world, scheduler, seed, max_moves}`.
pub fn play(studio: &Studio, body: &Value) -> Answer {
    let name: String = field(body, "controller")?;
    let arg = studio.controller_arg(&name)?;
    let w: WorldJson = field(body, "world")?;
    let world = w.to_world()?;
    if !world.is_connected() {
        return Err(Refusal::bad(
            "the start world is disconnected: the modules must form one 4-connected group",
        ));
    }
    let scheduler: Scheduler = optional::<String>(body, "scheduler")?
        .unwrap_or_else(|| "sequential".to_string())
        .parse()
        .map_err(Refusal::bad)?;
    let seed: u64 = optional(body, "seed")?.unwrap_or(0);
    let max_moves: Option<u64> = optional(body, "max_moves")?;
    let loaded = crate::controllers::load_decider(&arg)?;
    // A table's rules, to name the one that fired.
    let table = if arg.ends_with(".lr") {
        Some(crate::rules::parse(&crate::io::read_source(std::path::Path::new(&arg))?)?)
    } else {
        None
    };
    let rules = table.as_ref().map(|t| t.controller());
    let mut start = Start::named("page", world)?;
    if let Some(g) = w.goal {
        start = start.with_goal_dx(g);
    }
    let mut b = SimConfig::builder()
        .scheduler(scheduler)
        .seed(seed)
        .record_trace(true);
    let budget = max_moves.unwrap_or(u64::MAX).min(MAX_MOVES);
    let n = start.world.modules().len();
    let cfg = start.sim_config(b.clone())?;
    if cfg.move_budget(n) > budget {
        b = b.max_moves(budget);
    }
    let cfg = start.sim_config(b)?;
    let mut decided: Vec<(Pos, Label, WindowKey)> = Vec::new();
    let mut turns = 0u64;
    let report = crate::sim::run_decided_observed(
        &start.world,
        loaded.decider.decider(),
        &cfg,
        |_, at, key, dir| {
            turns += 1;
            let local = check_local(|dx, dy| key.at(dx, dy).unwrap_or(Cell::Empty), dir);
            if dir != Label::Stay && local.is_ok() {
                decided.push((at, dir, key));
            }
        },
    )?;
    let trace = report
        .trace
        .as_ref()
        .ok_or_else(|| Refusal::bad("the episode kept no trace"))?;
    let steps: Vec<Value> = trace
        .moves
        .iter()
        .zip(&decided)
        .map(|(m, &(at, dir, key))| {
            debug_assert_eq!((m.from, m.dir), (at, dir));
            let rule = rules.as_ref().and_then(|r| {
                r.deciding_rule(key)
                    .and_then(|i| table.as_ref()?.rules().get(i))
                    .map(|rule| rule.name.clone())
            });
            move_json(m, key, rule)
        })
        .collect();
    Ok(json!({
        "controller": name,
        "warning": loaded.warning,
        "outcome": report.outcome.name(),
        "moves": report.moves,
        "rounds": report.rounds,
        "blocked": report.blocked,
        "turns": turns,
        "com_dx": report.com_dx,
        "steps": steps,
        "trace": trace.to_jsonl(),
    }))
}
