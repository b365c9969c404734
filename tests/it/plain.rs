//! A deliberately plain reference of MODEL.md for the simulator's tests: a
//! set of cells, a flood fill, the rules read off the page, and nothing
//! from `lrc` (no incremental keys, no local connectivity shortcuts), so
//! that it checks the simulator rather than repeating it.

#![allow(dead_code)]

use std::collections::{BTreeSet, VecDeque};

use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64;
use serde_json::{json, Value};

pub type P = (i32, i32);

/// Labels 0..=8: STAY, N, NE, E, SE, S, SW, W, NW.
pub const NAMES: [&str; 9] = ["STAY", "N", "NE", "E", "SE", "S", "SW", "W", "NW"];
pub const DELTAS: [P; 9] = [
    (0, 0),
    (0, 1),
    (1, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (-1, 0),
    (-1, 1),
];

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum C {
    Empty,
    Module,
    Obstacle,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plain {
    pub floor: bool,
    pub modules: BTreeSet<P>,
    pub obstacles: BTreeSet<P>,
}

fn add(a: P, b: P) -> P {
    (a.0 + b.0, a.1 + b.1)
}

impl Plain {
    pub fn cell(&self, p: P) -> C {
        if self.modules.contains(&p) {
            C::Module
        } else if self.obstacles.contains(&p) || (self.floor && p.1 < 0) {
            C::Obstacle
        } else {
            C::Empty
        }
    }

    /// The 50-bit key: cell k = 5c + r, c west to east, r north to south.
    pub fn key(&self, p: P) -> u64 {
        let mut bits = 0u64;
        for c in 0..5i32 {
            for r in 0..5i32 {
                let k = 5 * c + r;
                let q = (p.0 + c - 2, p.1 + 2 - r);
                let v = if k == 12 {
                    1
                } else {
                    match self.cell(q) {
                        C::Empty => 0,
                        C::Module => 1,
                        C::Obstacle => 2,
                    }
                };
                bits |= v << (2 * k);
            }
        }
        bits
    }

    /// Every rule but connectivity, as MODEL.md words it.
    pub fn legal_local(&self, p: P, dir: usize) -> bool {
        let d = DELTAS[dir];
        if dir == 0 || self.cell(add(p, d)) != C::Empty {
            return false;
        }
        if d.0 == 0 || d.1 == 0 {
            // Slide: a perpendicular e with p+e and p+d+e both modules.
            let perps = [(d.1, d.0), (-d.1, -d.0)];
            perps.iter().any(|&e| {
                self.cell(add(p, e)) == C::Module && self.cell(add(add(p, d), e)) == C::Module
            })
        } else {
            // Convex: d = a + b; p+first empty, p+second a module.
            let a = (d.0, 0);
            let b = (0, d.1);
            [(a, b), (b, a)].iter().any(|&(first, second)| {
                self.cell(add(p, first)) == C::Empty && self.cell(add(p, second)) == C::Module
            })
        }
    }

    /// The flood fill: whether the modules other than `without` are one
    /// 4-connected group.
    pub fn connected_without(&self, without: P) -> bool {
        let rest: BTreeSet<P> = self
            .modules
            .iter()
            .copied()
            .filter(|&q| q != without)
            .collect();
        let Some(&start) = rest.iter().next() else {
            return true;
        };
        let mut seen = BTreeSet::from([start]);
        let mut queue = VecDeque::from([start]);
        while let Some(q) = queue.pop_front() {
            for d in [(0, 1), (1, 0), (0, -1), (-1, 0)] {
                let r = add(q, d);
                if rest.contains(&r) && seen.insert(r) {
                    queue.push_back(r);
                }
            }
        }
        seen.len() == rest.len()
    }

    pub fn sum_x(&self) -> i64 {
        self.modules.iter().map(|p| p.0 as i64).sum()
    }

    /// The trace header line.
    pub fn header(&self) -> Value {
        let m: Vec<_> = self.modules.iter().map(|p| json!([p.0, p.1])).collect();
        let o: Vec<_> = self.obstacles.iter().map(|p| json!([p.0, p.1])).collect();
        json!({"lrc_trace": 1, "floor": self.floor, "modules": m, "obstacles": o})
    }
}

/// A uniform draw from 0..bound by rejection (the simulator's contract).
fn below(rng: &mut Pcg64, bound: u64) -> u64 {
    let zone = (u64::MAX / bound) * bound;
    loop {
        let v = rng.next_u64();
        if v < zone {
            return v % bound;
        }
    }
}

/// What an episode did: every trace line (as JSON values) and the blocked
/// count (not in the trace).
pub struct Run {
    pub lines: Vec<Value>,
    pub blocked: u64,
}

/// An episode exactly as MODEL.md words it.
pub fn episode(
    start: &Plain,
    decide: impl Fn(u64) -> usize,
    random: bool,
    seed: u64,
    max_moves: u64,
) -> Run {
    let mut w = start.clone();
    let n = w.modules.len() as i64;
    let sum0 = w.sum_x();
    let mut rng = Pcg64::seed_from_u64(seed);
    // Each module's position, by identity.
    let mut at: Vec<P> = w.modules.iter().copied().collect();
    let mut lines = vec![w.header()];
    let (mut moves, mut rounds, mut blocked) = (0u64, 0u64, 0u64);
    let outcome = 'episode: loop {
        rounds += 1;
        let mut order: Vec<usize> = (0..at.len()).collect();
        order.sort_by_key(|&i| at[i]);
        if random {
            for i in (1..order.len()).rev() {
                let j = below(&mut rng, i as u64 + 1) as usize;
                order.swap(i, j);
            }
        }
        let mut moved = false;
        for i in order {
            let p = at[i];
            let dir = decide(w.key(p));
            if dir == 0 {
                continue;
            }
            if !w.legal_local(p, dir) {
                blocked += 1;
                continue;
            }
            let to = add(p, DELTAS[dir]);
            if !w.connected_without(p) {
                lines.push(
                    json!({"step": moves + 1, "from": [p.0, p.1], "to": [to.0, to.1],
                    "dir": NAMES[dir], "disconnects": true}),
                );
                break 'episode "disconnected";
            }
            w.modules.remove(&p);
            w.modules.insert(to);
            at[i] = to;
            moves += 1;
            moved = true;
            lines.push(
                json!({"step": moves, "from": [p.0, p.1], "to": [to.0, to.1], "dir": NAMES[dir]}),
            );
            if w.sum_x() - sum0 >= 5 * n {
                break 'episode "success";
            }
            if moves >= max_moves {
                break 'episode "timeout";
            }
        }
        if !moved {
            break "stuck";
        }
    };
    let com_dx = if n == 0 {
        0.0
    } else {
        (w.sum_x() - sum0) as f64 / n as f64
    };
    lines.push(json!({"outcome": outcome, "moves": moves, "rounds": rounds, "com_dx": com_dx}));
    Run { lines, blocked }
}

/// The start world of a trace's header line.
pub fn header_world(head: &Value) -> Result<Plain, String> {
    let pts = |v: &Value| -> BTreeSet<P> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|p| (p[0].as_i64().unwrap() as i32, p[1].as_i64().unwrap() as i32))
            .collect()
    };
    Ok(Plain {
        floor: head["floor"].as_bool().ok_or("no floor")?,
        modules: pts(&head["modules"]),
        obstacles: pts(&head["obstacles"]),
    })
}

/// Replays a trace (JSON Lines text) under the plain model and checks
/// every claim in it: each executed move is legal, a `disconnects` move is
/// legal but for connectivity and is the last, and the outcome line agrees
/// with the world the moves leave. Returns the outcome.
pub fn replay(text: &str) -> Result<String, String> {
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).map_err(|e| format!("not JSON: {e}: {l}")))
        .collect::<Result<_, _>>()?;
    let head = lines.first().ok_or("empty trace")?;
    if head["lrc_trace"] != json!(1) {
        return Err("no lrc_trace header".into());
    }
    let mut w = header_world(head)?;
    let n = w.modules.len() as i64;
    let sum0 = w.sum_x();
    // MODEL.md: the goal distance is 5 cells unless the header says another.
    let goal = match head.get("goal_dx") {
        None => 5,
        Some(g) => match g.as_i64() {
            Some(g) if g >= 1 && g != 5 => g,
            _ => return Err(format!("goal_dx {g} is not an integer >= 1 other than 5")),
        },
    };
    let (body, end) = lines[1..].split_at(lines.len() - 2);
    let end = &end[0];
    let mut executed = 0u64;
    let mut disconnected = false;
    for (i, m) in body.iter().enumerate() {
        if disconnected {
            return Err("a move after the disconnecting one".into());
        }
        let from = (
            m["from"][0].as_i64().unwrap() as i32,
            m["from"][1].as_i64().unwrap() as i32,
        );
        let to = (
            m["to"][0].as_i64().unwrap() as i32,
            m["to"][1].as_i64().unwrap() as i32,
        );
        let dir = NAMES.iter().position(|&s| s == m["dir"]).ok_or("bad dir")?;
        if add(from, DELTAS[dir]) != to || w.cell(from) != C::Module {
            return Err(format!("line {}: not a move of a module", i + 2));
        }
        if w.sum_x() - sum0 >= goal * n {
            return Err(format!(
                "line {}: a move after the goal was reached (the episode had ended)",
                i + 2
            ));
        }
        if m["step"] != json!(executed + 1) {
            return Err(format!("line {}: step out of order", i + 2));
        }
        if !w.legal_local(from, dir) {
            return Err(format!("line {}: breaks a local rule", i + 2));
        }
        let keeps = w.connected_without(from);
        if m.get("disconnects") == Some(&json!(true)) {
            if keeps {
                return Err(format!("line {}: marked disconnecting but is not", i + 2));
            }
            disconnected = true;
            continue;
        }
        if !keeps {
            return Err(format!("line {}: disconnects the robot", i + 2));
        }
        w.modules.remove(&from);
        w.modules.insert(to);
        executed += 1;
    }
    let outcome = end["outcome"].as_str().ok_or("no outcome")?.to_string();
    if end["moves"] != json!(executed) {
        return Err("moves count disagrees".into());
    }
    let dx = w.sum_x() - sum0;
    let com_dx = if n == 0 { 0.0 } else { dx as f64 / n as f64 };
    if end["com_dx"].as_f64() != Some(com_dx) {
        return Err(format!("com_dx disagrees: {} vs {com_dx}", end["com_dx"]));
    }
    let consistent = match outcome.as_str() {
        "success" => dx >= goal * n,
        "disconnected" => disconnected,
        "stuck" | "timeout" => !disconnected && dx < goal * n,
        _ => false,
    };
    if !consistent {
        return Err(format!("outcome {outcome} does not fit the replay"));
    }
    Ok(outcome)
}
