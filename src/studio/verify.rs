//! Verifying on the page: `lrc verify`'s counterexamples for the page's
//! world, each as moves the gait view steps through.
//!
//! The search and the counterexamples are [`crate::verify::verify`]'s; a
//! counterexample's trace is replayed on the plain [`crate::lattice`]
//! model only to show each mover's window before its move.

use serde_json::{json, Value};

use super::gait::move_json;
use super::world::WorldJson;
use super::{field, optional, Answer, Refusal, Studio};

/// The most configurations the page may ask the verifier to store.
pub const MAX_STATES: usize = 2_000_000;

/// `/api/verify {controller, world, max_states}`.
pub fn verify(studio: &Studio, body: &Value) -> Answer {
    let name: String = field(body, "controller")?;
    let arg = studio.controller_arg(&name)?;
    let w: WorldJson = field(body, "world")?;
    let world = w.to_world()?;
    let max_states: usize = optional(body, "max_states")?.unwrap_or(200_000);
    let settings = crate::verify::VerifySettings::builder()
        .max_states(max_states.min(MAX_STATES))
        .build()?;
    let controller = crate::controllers::load(&arg)?;
    let mut start = crate::sim::Start::named("page", world)?;
    if let Some(g) = w.goal {
        start = start.with_goal_dx(g);
    }
    let report = crate::verify::verify(
        &controller,
        std::slice::from_ref(&start),
        &settings,
        &crate::progress::Silent,
    )?;
    let Some(s) = report.starts.first() else {
        return Err(Refusal::bad("the verifier reported no start"));
    };
    let counterexamples: Vec<Value> = s
        .counterexamples
        .iter()
        .map(|c| {
            let mut now = start.world.clone();
            let steps: Vec<Value> = c
                .trace
                .moves
                .iter()
                .map(|m| {
                    let key = now.window(m.from);
                    if !m.disconnects {
                        // The trace's moves are legal; a failed replay
                        // would only stop the windows from following.
                        let _ = now.make_move(m.from, m.dir);
                    }
                    move_json(m, key, None)
                })
                .collect();
            json!({
                "kind": c.kind.name(),
                "rank": c.rank,
                "depth": c.depth,
                "cycle": c.cycle,
                "steps": steps,
                "trace": c.trace.to_jsonl(),
            })
        })
        .collect();
    Ok(json!({
        "clean": s.is_clean(),
        "text": report.to_text(3),
        "counterexamples": counterexamples,
    }))
}
