//! Counterexamples: the path from the start to a violation as a `MODEL.md`
//! trace, the configuration where it goes wrong drawn with the modules
//! concerned lettered, and a demonstration stub a person can complete.
//!
//! A key design decision is that everything here is rebuilt from the
//! explored states with the plain [`crate::lattice`] model (worlds,
//! `check_move`, connectivity), not from the search's own bookkeeping: a
//! counterexample is few states long, so the cost does not matter, and what
//! it claims is then checked by a second implementation of the rules.

use std::collections::BTreeMap;

use crate::lattice::{movable, render_box, Cell, Pos, World};
use crate::runtime::{Controller, Label};
use crate::sim::{Outcome, Trace, TraceMove};
use crate::svg::Svg;

use super::cells::Cells;
use super::explore::Explored;

/// What a counterexample is rebuilt from: the path to a state and the
/// configurations along it. The search in one process answers from its
/// store; a search in worker processes from the few states it fetched from
/// their owners (`super::workers`).
pub trait Recall {
    /// The states from the start to `i`, the start first.
    fn path_to(&self, i: u32) -> Vec<u32>;
    /// The configuration of state `i` as a world.
    fn world(&self, i: u32) -> World;
    /// The start's goal distance.
    fn goal_dx(&self) -> u32;
}

impl<B: Cells> Recall for Explored<B> {
    fn path_to(&self, i: u32) -> Vec<u32> {
        Explored::path_to(self, i)
    }
    fn world(&self, i: u32) -> World {
        Explored::world(self, i)
    }
    fn goal_dx(&self) -> u32 {
        self.goal_dx
    }
}

/// What went wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kind {
    /// A decided move legal but for connectivity.
    Disconnection,
    /// A configuration where no module's decision changes anything and
    /// success is not reached.
    Deadlock,
    /// Configurations no schedule leaves, success unreachable, modules
    /// moving for ever.
    Livelock,
    /// A cycle without success that some schedule can leave: only an unfair
    /// order keeps the robot in it.
    UnfairCycle,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Disconnection => "disconnection",
            Kind::Deadlock => "deadlock",
            Kind::Livelock => "livelock",
            Kind::UnfairCycle => "unfair-cycle",
        }
    }
}

/// One counterexample, ready to print or write.
#[derive(Clone, Debug)]
pub struct Counterexample {
    /// The start world's name.
    pub start: String,
    pub kind: Kind,
    /// 1 for the shortest of its kind on its start, 2 for the next, ...
    pub rank: usize,
    /// From the start: the moves to the configuration where it goes wrong
    /// (then, for a cycle, once round the cycle), in `MODEL.md`'s format.
    pub trace: Trace,
    /// Moves before the configuration where it goes wrong.
    pub depth: usize,
    /// Moves of the cycle (0 when there is none).
    pub cycle: usize,
    /// The configuration where it goes wrong.
    pub at: World,
    /// The modules concerned, lettered from A.
    pub marks: Vec<(Pos, char)>,
    /// One sentence on what happens there.
    pub what: String,
}

impl Counterexample {
    /// A file-name stem: `START-KIND-RANK`, the start's name made safe.
    pub fn stem(&self) -> String {
        format!(
            "{}-{}-{}",
            safe_name(&self.start),
            self.kind.name(),
            self.rank
        )
    }

    /// The configuration drawn in picture notation, the modules concerned
    /// by their letters.
    pub fn picture(&self) -> String {
        let (lo, hi) = view(&self.at);
        render_box(&self.at, lo, hi, &self.marks)
    }

    /// The trace as JSON Lines.
    pub fn trace_text(&self) -> String {
        self.trace.to_jsonl()
    }

    /// A demonstration stub: the failing configuration as its start, the
    /// modules concerned lettered, what went wrong as comments, no moves.
    pub fn demo_stub(&self) -> String {
        let mut out = String::new();
        out.push_str(&format!(
            "// lrc verify: {} on start {}, {} from the start{}.\n",
            self.kind.name(),
            self.start,
            super::report::plural(self.depth, "move"),
            if self.cycle > 0 {
                format!(", then a cycle of {}", super::report::plural(self.cycle, "move"))
            } else {
                String::new()
            }
        ));
        for line in wrap(&self.what, 74) {
            out.push_str(&format!("// {line}\n"));
        }
        out.push_str(
            "// Add the moves the lettered modules should make here (any letter may\n\
             // move; name more modules by giving them letters), then add the file to\n\
             // the demonstrations.\n",
        );
        out.push_str(&format!("demo verify-{}\n  start\n", self.stem()));
        for row in self.picture().lines() {
            out.push_str(&format!("    {row}\n"));
        }
        out.push_str("end\n");
        out
    }

    /// The configuration as an SVG: modules blue, the modules concerned
    /// orange with their letters, obstacles grey, the floor a line.
    pub fn svg(&self) -> String {
        const CELL: f64 = 24.0;
        let (lo, hi) = view(&self.at);
        let bottom = if self.at.has_floor() { 0 } else { lo.y };
        let (cols, rows) = ((hi.x - lo.x + 1) as f64, (hi.y - bottom + 1) as f64);
        let mut svg = Svg::new(cols * CELL + 8.0, rows * CELL + 32.0);
        let title = format!("{} {} {}", self.start, self.kind.name(), self.rank);
        svg.text(4.0, 14.0, 12.0, "start", &title);
        let top = 20.0;
        for y in bottom..=hi.y {
            for x in lo.x..=hi.x {
                let p = Pos::new(x, y);
                let (px, py) = (
                    4.0 + (x - lo.x) as f64 * CELL,
                    top + (hi.y - y) as f64 * CELL,
                );
                let mark = self.marks.iter().find(|(q, _)| *q == p).map(|m| m.1);
                match (self.at.cell(p), mark) {
                    (Cell::Module, Some(letter)) => {
                        svg.rect(px, py, CELL - 2.0, CELL - 2.0, "#f28e2b", "#333333");
                        svg.text(
                            px + CELL / 2.0 - 1.0,
                            py + CELL / 2.0 + 4.0,
                            12.0,
                            "middle",
                            &letter.to_string(),
                        );
                    }
                    (Cell::Module, None) => {
                        svg.rect(px, py, CELL - 2.0, CELL - 2.0, "#4a78b5", "#333333");
                    }
                    (Cell::Obstacle, _) => {
                        svg.rect(px, py, CELL - 2.0, CELL - 2.0, "#8c8c8c", "none");
                    }
                    (Cell::Empty, _) => {}
                }
            }
        }
        if self.at.has_floor() {
            let y = top + rows * CELL;
            svg.line(4.0, y, 4.0 + cols * CELL, y, "#333333", 2.0);
        }
        svg.finish()
    }
}

/// The box drawn around a configuration: one empty cell on each side, and
/// the floor when there is one.
fn view(world: &World) -> (Pos, Pos) {
    let (lo, hi) = world.bounds().unwrap_or((Pos::new(0, 0), Pos::new(0, 0)));
    let lo_y = if world.has_floor() { -1 } else { lo.y - 1 };
    (Pos::new(lo.x - 1, lo_y), Pos::new(hi.x + 1, hi.y + 1))
}

/// A name made of the characters file names and demonstration names allow.
pub fn safe_name(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect();
    s.trim_start_matches('.').to_string()
}

fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split_whitespace() {
        let last = lines.last_mut().expect("one line");
        if !last.is_empty() && last.len() + 1 + word.len() > width {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}

/// The move between two consecutive configurations.
fn step(a: &World, b: &World) -> (Pos, Pos, Label) {
    let from = *a
        .modules()
        .difference(b.modules())
        .next()
        .expect("a module left");
    let to = *b
        .modules()
        .difference(a.modules())
        .next()
        .expect("a module arrived");
    let dir = Label::from_delta(to.x - from.x, to.y - from.y).expect("a move is one step");
    (from, to, dir)
}

/// Builds the trace along `states` (from the start), ending as `end` says.
fn trace_along(
    ex: &dyn Recall,
    states: &[u32],
    last: Option<(Pos, Label)>,
    outcome: Outcome,
) -> Trace {
    let worlds: Vec<World> = states.iter().map(|&s| ex.world(s)).collect();
    let mut trace = Trace::start(&worlds[0], ex.goal_dx());
    for (k, pair) in worlds.windows(2).enumerate() {
        let (from, to, dir) = step(&pair[0], &pair[1]);
        trace.moves.push(TraceMove {
            step: k as u64 + 1,
            from,
            to,
            dir,
            disconnects: false,
        });
    }
    let moves = trace.moves.len() as u64;
    if let Some((from, dir)) = last {
        trace.moves.push(TraceMove {
            step: moves + 1,
            from,
            to: from.step(dir),
            dir,
            disconnects: true,
        });
    }
    let n = worlds[0].modules().len().max(1) as f64;
    let sum = |w: &World| w.modules().iter().map(|p| p.x as i64).sum::<i64>();
    let com_dx = (sum(worlds.last().expect("a path")) - sum(&worlds[0])) as f64 / n;
    // The interleaving semantics has no rounds: `rounds` is 0.
    trace.finish(outcome, moves, 0, com_dx);
    trace
}

fn letters(positions: impl IntoIterator<Item = Pos>) -> Vec<(Pos, char)> {
    positions.into_iter().zip('A'..='Z').collect()
}

/// The counterexample of a disconnecting decision at `state`.
pub fn disconnection(
    ex: &dyn Recall,
    start: &str,
    rank: usize,
    state: u32,
    from: Pos,
    dir: Label,
) -> Counterexample {
    let path = ex.path_to(state);
    let at = ex.world(state);
    // The groups the rest falls into; all but the largest are cut off.
    let mut rest: Vec<Pos> = at
        .modules()
        .iter()
        .copied()
        .filter(|&p| p != from)
        .collect();
    let mut groups: Vec<Vec<Pos>> = Vec::new();
    while let Some(seed) = rest.pop() {
        let mut group = vec![seed];
        let mut k = 0;
        while k < group.len() {
            let p = group[k];
            for q in p.edge_neighbours() {
                if let Some(i) = rest.iter().position(|&r| r == q) {
                    group.push(rest.swap_remove(i));
                }
            }
            k += 1;
        }
        group.sort();
        groups.push(group);
    }
    groups.sort_by_key(|g| (std::cmp::Reverse(g.len()), g[0]));
    let cut: Vec<Pos> = groups.iter().skip(1).flatten().copied().collect();
    let marks = letters(std::iter::once(from).chain(cut.iter().copied()));
    let cut_names: String = marks[1..].iter().map(|m| m.1).collect();
    let what = format!(
        "A, at {from} in the trace, decides {}: the move passes every local rule, but without A the robot falls apart ({} cut off from the other modules){}.",
        dir.name(),
        if cut_names.is_empty() {
            "a group".to_string()
        } else {
            cut_names.chars().map(String::from).collect::<Vec<_>>().join(", ")
        },
        if cut.len() >= 25 { ", more than can be lettered" } else { "" }
    );
    Counterexample {
        start: start.to_string(),
        kind: Kind::Disconnection,
        rank,
        trace: trace_along(
            ex,
            &path,
            Some((from, dir)),
            Outcome::Disconnected { from, dir },
        ),
        depth: path.len() - 1,
        cycle: 0,
        at,
        marks,
        what,
    }
}

/// The counterexample of a deadlock at `state`.
pub fn deadlock(
    ex: &dyn Recall,
    controller: &dyn Controller,
    start: &str,
    rank: usize,
    state: u32,
) -> Counterexample {
    let path = ex.path_to(state);
    let at = ex.world(state);
    let decided: Vec<(Pos, Label)> = at
        .modules()
        .iter()
        .map(|&p| (p, controller.decide(at.window(p))))
        .filter(|&(_, d)| d != Label::Stay)
        .collect();
    let movable = movable(&at);
    let (marks, what) = if decided.is_empty() {
        let marks = letters(movable.iter().copied());
        (
            marks.clone(),
            format!(
                "Every module decides STAY, and the robot has not reached its goal. Lettered: the modules that have a legal move ({}).",
                names(&marks)
            ),
        )
    } else {
        let marks = letters(decided.iter().map(|d| d.0));
        let wants: Vec<String> = marks
            .iter()
            .zip(&decided)
            .map(|((_, c), (_, d))| format!("{c} {}", d.name()))
            .collect();
        (
            marks,
            format!(
                "No module can move: the moves decided are all blocked by a local rule ({}), every other module decides STAY, and the robot has not reached its goal.",
                wants.join(", ")
            ),
        )
    };
    Counterexample {
        start: start.to_string(),
        kind: Kind::Deadlock,
        rank,
        trace: trace_along(ex, &path, None, Outcome::Stuck),
        depth: path.len() - 1,
        cycle: 0,
        at,
        marks,
        what,
    }
}

/// The counterexample of a cycle: the path to its shallowest state `entry`
/// and once round `cycle` (the states after `entry`, ending with it).
pub fn cycle(
    ex: &dyn Recall,
    kind: Kind,
    start: &str,
    rank: usize,
    entry: u32,
    cycle: &[u32],
    component: usize,
) -> Counterexample {
    let mut path = ex.path_to(entry);
    let depth = path.len() - 1;
    path.extend_from_slice(cycle);
    let at = ex.world(entry);
    // Follow the modules through the cycle by identity: which of the
    // entry configuration's modules move.
    let mut where_now: BTreeMap<Pos, Pos> = at.modules().iter().map(|&p| (p, p)).collect();
    let mut moving = std::collections::BTreeSet::new();
    let mut prev = at.clone();
    for &s in cycle {
        let next = ex.world(s);
        let (from, to, _) = step(&prev, &next);
        let origin = *where_now
            .iter()
            .find(|(_, &now)| now == from)
            .expect("a module was there")
            .0;
        where_now.insert(origin, to);
        moving.insert(origin);
        prev = next;
    }
    let marks = letters(moving.iter().copied());
    let what = match kind {
        Kind::Livelock => format!(
            "From here {} for ever without reaching the goal: no order of turns leaves these {} configurations, so every episode that gets here times out (or disconnects).",
            who(&marks, "moves", "move"),
            component
        ),
        _ => format!(
            "Here {} can repeat this cycle for ever without reaching the goal, but some module's move leaves it ({} configurations): only an unfair order of turns keeps the robot here.",
            who(&marks, "", ""),
            component
        ),
    };
    Counterexample {
        start: start.to_string(),
        kind,
        rank,
        trace: trace_along(ex, &path, None, Outcome::Timeout),
        depth,
        cycle: cycle.len(),
        at,
        marks,
        what,
    }
}

/// "module A moves" / "modules A, B move" (`one`, `many`: the verb).
fn who(marks: &[(Pos, char)], one: &str, many: &str) -> String {
    let verb = |v: &str| {
        if v.is_empty() {
            String::new()
        } else {
            format!(" {v}")
        }
    };
    if marks.len() == 1 {
        format!("module {}{}", names(marks), verb(one))
    } else {
        format!("modules {}{}", names(marks), verb(many))
    }
}

fn names(marks: &[(Pos, char)]) -> String {
    if marks.is_empty() {
        return "none".to_string();
    }
    marks
        .iter()
        .map(|m| m.1.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
