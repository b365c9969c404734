//! The trace of an episode in `MODEL.md`'s JSON Lines format: a header with
//! the start world, one line per executed move, the offending move of a
//! `disconnected` episode marked `"disconnects":true`, and an outcome line;
//! the header carries `goal_dx` when the goal distance is not 5.
//!
//! A key design decision is that lines are written from small `Serialize`
//! structs whose field order is the order `MODEL.md` shows, so the text is
//! byte-stable and reads like the contract; positions are `[x, y]` arrays.

use serde::Serialize;

use crate::lattice::{Pos, World};
use crate::runtime::Label;

use super::Outcome;

/// One move line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TraceMove {
    /// 1 for the first move.
    pub step: u64,
    pub from: Pos,
    pub to: Pos,
    pub dir: Label,
    /// The decided move that ended a `disconnected` episode (not executed).
    pub disconnects: bool,
}

/// A whole episode, ready to be written.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    pub floor: bool,
    /// The start world's modules, sorted by x then y.
    pub modules: Vec<Pos>,
    /// The start world's listed obstacles, sorted.
    pub obstacles: Vec<Pos>,
    /// The goal distance (written as `goal_dx` when it is not 5).
    pub goal_dx: u32,
    pub moves: Vec<TraceMove>,
    /// `(outcome, moves, rounds, com_dx)`, set when the episode ends.
    pub end: Option<(Outcome, u64, u64, f64)>,
}

#[derive(Serialize)]
struct Header<'a> {
    lrc_trace: u32,
    floor: bool,
    modules: &'a [[i32; 2]],
    obstacles: &'a [[i32; 2]],
    #[serde(skip_serializing_if = "Option::is_none")]
    goal_dx: Option<u32>,
}

#[derive(Serialize)]
struct MoveLine {
    step: u64,
    from: [i32; 2],
    to: [i32; 2],
    dir: &'static str,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    disconnects: bool,
}

#[derive(Serialize)]
struct EndLine {
    outcome: &'static str,
    moves: u64,
    rounds: u64,
    com_dx: f64,
}

fn xy(p: Pos) -> [i32; 2] {
    [p.x, p.y]
}

impl Trace {
    pub(crate) fn start(world: &World, goal_dx: u32) -> Trace {
        Trace {
            floor: world.has_floor(),
            modules: world.modules().iter().copied().collect(),
            obstacles: world.obstacles().iter().copied().collect(),
            goal_dx,
            moves: Vec::new(),
            end: None,
        }
    }

    pub(crate) fn finish(&mut self, outcome: Outcome, moves: u64, rounds: u64, com_dx: f64) {
        self.end = Some((outcome, moves, rounds, com_dx));
    }

    /// The moves that were executed (all but a final disconnecting one).
    pub fn executed(&self) -> impl Iterator<Item = &TraceMove> {
        self.moves.iter().filter(|m| !m.disconnects)
    }

    /// The JSON Lines text, one line each, ending in a newline.
    pub fn to_jsonl(&self) -> String {
        let mut out = String::new();
        let modules: Vec<_> = self.modules.iter().map(|&p| xy(p)).collect();
        let obstacles: Vec<_> = self.obstacles.iter().map(|&p| xy(p)).collect();
        let header = Header {
            lrc_trace: 1,
            floor: self.floor,
            modules: &modules,
            obstacles: &obstacles,
            goal_dx: (self.goal_dx != super::DEFAULT_GOAL_DX).then_some(self.goal_dx),
        };
        push_line(&mut out, &header);
        for m in &self.moves {
            let line = MoveLine {
                step: m.step,
                from: xy(m.from),
                to: xy(m.to),
                dir: m.dir.name(),
                disconnects: m.disconnects,
            };
            push_line(&mut out, &line);
        }
        if let Some((outcome, moves, rounds, com_dx)) = self.end {
            let end = EndLine {
                outcome: outcome.name(),
                moves,
                rounds,
                com_dx,
            };
            push_line(&mut out, &end);
        }
        out
    }
}

fn push_line(out: &mut String, value: &impl Serialize) {
    out.push_str(&serde_json::to_string(value).expect("trace lines always serialize"));
    out.push('\n');
}
