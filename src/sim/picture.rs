//! Pictures of episodes: the gait as snapshots side by side (the seed
//! paper's Fig. 8 and 9) and the outcome matrix of an evaluation.
//!
//! A key design decision is that the gait picture is drawn from the
//! [`Trace`] alone, replaying its moves on a plain set of cells, so what
//! the picture shows is what an outside tool replaying the trace sees.

use std::collections::BTreeSet;

use crate::lattice::Pos;
use crate::svg::Svg;

use super::eval::cell_text;
use super::{EvalReport, Outcome, Trace};

/// The settings of a gait picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GaitPicture {
    /// Number of snapshots, the start and the end included (at least 2).
    /// Default: 6.
    pub frames: usize,
}

impl Default for GaitPicture {
    fn default() -> GaitPicture {
        GaitPicture { frames: 6 }
    }
}

const MODULE: &str = "#4a78b5";
const MOVED: &str = "#f28e2b";
const OBSTACLE: &str = "#8c8c8c";

/// The gait of `trace`: snapshots every K executed moves side by side,
/// K = ⌈moves / (frames − 1)⌉; modules that moved since the previous
/// snapshot are orange, the others blue, obstacles grey, the floor a line.
pub fn gait_svg(trace: &Trace, settings: &GaitPicture) -> String {
    let executed: Vec<_> = trace.executed().copied().collect();
    let frames = settings.frames.max(2);
    let every = executed.len().div_ceil(frames - 1).max(1);
    // Replay, keeping a snapshot (cells, moved-since-last) every K moves.
    let mut cells: BTreeSet<Pos> = trace.modules.iter().copied().collect();
    let mut moved: BTreeSet<Pos> = BTreeSet::new();
    let mut snaps = vec![(0usize, cells.clone(), BTreeSet::new())];
    let (mut lo, mut hi) = bounds(trace.modules.iter().chain(&trace.obstacles));
    for (i, m) in executed.iter().enumerate() {
        cells.remove(&m.from);
        cells.insert(m.to);
        moved.remove(&m.from);
        moved.insert(m.to);
        lo = Pos::new(lo.x.min(m.to.x), lo.y.min(m.to.y));
        hi = Pos::new(hi.x.max(m.to.x), hi.y.max(m.to.y));
        let step = i + 1;
        if step % every == 0 || step == executed.len() {
            snaps.push((step, cells.clone(), std::mem::take(&mut moved)));
        }
    }
    if trace.floor {
        lo.y = lo.y.max(0);
    }
    let bw = (hi.x - lo.x + 1) as f64;
    let bh = (hi.y - lo.y + 1) as f64;
    let cell = (1400.0 / (snaps.len() as f64 * (bw + 2.0))).clamp(2.0, 16.0);
    let panel_w = (bw + 2.0) * cell;
    let top = 24.0;
    let height = top + (bh + 1.0) * cell + 20.0;
    let mut svg = Svg::new(panel_w * snaps.len() as f64, height);
    let title = match trace.end {
        Some((outcome, moves, rounds, com_dx)) => format!(
            "{}: {moves} moves, {rounds} rounds, centre of mass +{com_dx:.2} (orange: moved since the previous snapshot)",
            outcome.name()
        ),
        None => "episode".to_string(),
    };
    svg.text(4.0, 14.0, 12.0, "start", &title);
    for (k, (step, cells, moved)) in snaps.iter().enumerate() {
        let ox = k as f64 * panel_w + cell;
        let to_xy = |p: Pos| {
            (
                ox + (p.x - lo.x) as f64 * cell,
                top + (hi.y - p.y) as f64 * cell,
            )
        };
        for &p in &trace.obstacles {
            if p.y >= lo.y {
                let (x, y) = to_xy(p);
                svg.rect(x, y, cell, cell, OBSTACLE, "");
            }
        }
        for &p in cells {
            let (x, y) = to_xy(p);
            let fill = if moved.contains(&p) { MOVED } else { MODULE };
            svg.rect(x, y, cell, cell, fill, "white");
        }
        let floor_y = top + bh * cell;
        if trace.floor {
            svg.line(
                ox - cell * 0.5,
                floor_y,
                ox + bw * cell + cell * 0.5,
                floor_y,
                "#333",
                1.5,
            );
        }
        svg.text(
            ox + bw * cell / 2.0,
            floor_y + 14.0,
            10.0,
            "middle",
            &format!("move {step}"),
        );
    }
    svg.finish()
}

/// The gait of `trace` as an animation (SVG/SMIL, plays in browsers): one
/// square per module, jumping cell to cell at one move per `1 / moves_per_second`
/// seconds (the whole at least five seconds), over and over; the start is
/// drawn faintly behind.
pub fn gait_animation_svg(trace: &Trace, moves_per_second: f64) -> String {
    use std::collections::BTreeMap;
    let executed: Vec<_> = trace.executed().copied().collect();
    // Follow each module by identity: the module at `from` is the mover.
    let mut at: BTreeMap<Pos, usize> = BTreeMap::new();
    let mut paths: Vec<Vec<(usize, Pos)>> = Vec::new();
    for (i, &p) in trace.modules.iter().enumerate() {
        at.insert(p, i);
        paths.push(vec![(0, p)]);
    }
    let (mut lo, mut hi) = bounds(trace.modules.iter().chain(&trace.obstacles));
    for (k, m) in executed.iter().enumerate() {
        let Some(id) = at.remove(&m.from) else {
            continue;
        };
        at.insert(m.to, id);
        paths[id].push((k + 1, m.to));
        lo = Pos::new(lo.x.min(m.to.x), lo.y.min(m.to.y));
        hi = Pos::new(hi.x.max(m.to.x), hi.y.max(m.to.y));
    }
    if trace.floor {
        lo.y = lo.y.max(0);
    }
    let bw = (hi.x - lo.x + 1) as f64;
    let bh = (hi.y - lo.y + 1) as f64;
    let cell = (1200.0 / (bw + 2.0)).clamp(4.0, 24.0);
    let top = 24.0;
    let mut svg = Svg::new((bw + 2.0) * cell, top + (bh + 1.0) * cell + 8.0);
    let title = match trace.end {
        Some((outcome, moves, rounds, com_dx)) => format!(
            "{}: {moves} moves, {rounds} rounds, centre of mass +{com_dx:.2} (animated)",
            outcome.name()
        ),
        None => "episode (animated)".to_string(),
    };
    svg.text(4.0, 14.0, 12.0, "start", &title);
    let to_xy = |p: Pos| {
        (
            cell + (p.x - lo.x) as f64 * cell,
            top + (hi.y - p.y) as f64 * cell,
        )
    };
    for &p in &trace.obstacles {
        if p.y >= lo.y {
            let (x, y) = to_xy(p);
            svg.rect(x, y, cell, cell, OBSTACLE, "");
        }
    }
    for &p in &trace.modules {
        let (x, y) = to_xy(p);
        svg.rect(x, y, cell, cell, "#dde6f2", "");
    }
    let floor_y = top + bh * cell;
    if trace.floor {
        svg.line(cell * 0.5, floor_y, cell * (bw + 1.5), floor_y, "#333", 1.5);
    }
    let total = executed.len().max(1) as f64;
    // At least five seconds, so that short episodes can be followed.
    let dur = (total / moves_per_second.max(0.01)).max(5.0);
    let mut body = String::new();
    for path in &paths {
        let (x0, y0) = to_xy(path[0].1);
        body.push_str(&format!(
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{MODULE}\" stroke=\"white\" stroke-width=\"0.5\">",
            fmt2(x0), fmt2(y0), fmt2(cell), fmt2(cell)
        ));
        if path.len() > 1 {
            let times: Vec<String> = path.iter().map(|&(k, _)| fmt4(k as f64 / total)).collect();
            let xs: Vec<String> = path.iter().map(|&(_, p)| fmt2(to_xy(p).0)).collect();
            let ys: Vec<String> = path.iter().map(|&(_, p)| fmt2(to_xy(p).1)).collect();
            for (attr, values) in [("x", xs), ("y", ys)] {
                body.push_str(&format!(
                    "<animate attributeName=\"{attr}\" calcMode=\"discrete\" dur=\"{}s\" repeatCount=\"indefinite\" keyTimes=\"{}\" values=\"{}\"/>",
                    fmt2(dur),
                    times.join(";"),
                    values.join(";")
                ));
            }
        }
        body.push_str("</rect>\n");
    }
    svg.raw(&body);
    svg.finish()
}

fn fmt2(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn fmt4(v: f64) -> String {
    let s = format!("{v:.4}");
    let t = s.trim_end_matches('0').trim_end_matches('.');
    if t.is_empty() {
        "0".into()
    } else {
        t.to_string()
    }
}

fn bounds<'a>(cells: impl Iterator<Item = &'a Pos>) -> (Pos, Pos) {
    let mut lo = Pos::new(i32::MAX, i32::MAX);
    let mut hi = Pos::new(i32::MIN, i32::MIN);
    for p in cells {
        lo = Pos::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Pos::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    if lo.x > hi.x {
        (Pos::new(0, 0), Pos::new(0, 0))
    } else {
        (lo, hi)
    }
}

/// The colour of a cell of the matrix: green for all successes, else the
/// colour of the most frequent failure (ties: the first of disconnected,
/// stuck, timeout).
fn outcome_colour(outcomes: &[Outcome]) -> &'static str {
    if outcomes.iter().all(|o| o.is_success()) {
        return "#59a14f";
    }
    let count = |f: fn(&Outcome) -> bool| outcomes.iter().filter(|o| f(o)).count();
    let cut = count(|o| matches!(o, Outcome::Disconnected { .. }));
    let stuck = count(|o| matches!(o, Outcome::Stuck));
    let time = count(|o| matches!(o, Outcome::Timeout));
    if cut >= stuck && cut >= time {
        "#e15759"
    } else if stuck >= time {
        "#edc948"
    } else {
        "#b07aa1"
    }
}

/// The outcome matrix of an evaluation: one panel per scheduler, rows up
/// the side and columns along the top, a coloured cell per rectangle with
/// its outcome (`ok`, `cut`, `stuck`, `time`, or `k/N`), named worlds
/// listed under the panel.
pub fn matrix_svg(report: &EvalReport) -> String {
    let groups = report.by_scheduler();
    let cell = 40.0;
    let mut panels = Vec::new();
    let mut max_h: f64 = 0.0;
    for (scheduler, worlds) in &groups {
        let rows: BTreeSet<u32> = worlds.iter().filter_map(|(r, _)| r.rows).collect();
        let cols: BTreeSet<u32> = worlds.iter().filter_map(|(r, _)| r.cols).collect();
        let named = worlds.iter().filter(|(r, _)| r.rows.is_none()).count();
        // Wide enough for the panel's title (about 7 px a character at 12
        // px), so two panels' titles never run into each other.
        let title = panel_title(*scheduler, worlds);
        let w = (40.0 + cols.len().max(4) as f64 * cell + 20.0)
            .max(40.0 + 7.0 * title.chars().count() as f64 + 20.0);
        let h = 76.0 + rows.len() as f64 * cell + named as f64 * 16.0 + 10.0;
        max_h = max_h.max(h);
        panels.push((title, worlds, rows, cols, w));
    }
    let total_w: f64 = panels.iter().map(|p| p.4).sum::<f64>().max(LEGEND_WIDTH);
    let mut svg = Svg::new(total_w, max_h + 20.0 + LEGEND_HEIGHT);
    svg.text(
        4.0,
        14.0,
        12.0,
        "start",
        &format!("success {}/{}", report.success, report.total),
    );
    let mut ox = 0.0;
    for (title, worlds, rows, cols, w) in &panels {
        svg.text(ox + 40.0, 34.0, 12.0, "start", title);
        svg.text(
            ox + 40.0,
            48.0,
            10.0,
            "start",
            "rows down, columns across",
        );
        let y0 = 76.0;
        for (j, c) in cols.iter().enumerate() {
            svg.text(
                ox + 40.0 + (j as f64 + 0.5) * cell,
                y0 - 6.0,
                10.0,
                "middle",
                &c.to_string(),
            );
        }
        for (i, r) in rows.iter().enumerate() {
            svg.text(
                ox + 34.0,
                y0 + (i as f64 + 0.6) * cell,
                10.0,
                "end",
                &r.to_string(),
            );
        }
        for (r, outcomes) in worlds.iter() {
            let (Some(rr), Some(cc)) = (r.rows, r.cols) else {
                continue;
            };
            let i = rows.iter().position(|&x| x == rr).unwrap_or(0) as f64;
            let j = cols.iter().position(|&x| x == cc).unwrap_or(0) as f64;
            let (x, y) = (ox + 40.0 + j * cell, y0 + i * cell);
            svg.rect(x, y, cell, cell, outcome_colour(outcomes), "white");
            svg.text(
                x + cell / 2.0,
                y + cell * 0.6,
                10.0,
                "middle",
                &cell_text(outcomes),
            );
        }
        let mut ny = y0 + rows.len() as f64 * cell + 16.0;
        for (r, outcomes) in worlds.iter().filter(|(r, _)| r.rows.is_none()) {
            svg.text(
                ox + 4.0,
                ny,
                10.0,
                "start",
                &format!("{}: {}", r.world, cell_text(outcomes)),
            );
            ny += 16.0;
        }
        ox += w;
    }
    legend(&mut svg, max_h + 20.0);
    svg.finish()
}

/// A panel's title: its scheduler and how many of its episodes succeed.
fn panel_title(scheduler: super::Scheduler, worlds: &[super::eval::WorldOutcomes<'_>]) -> String {
    let runs: usize = worlds.iter().map(|(_, o)| o.len()).sum();
    let ok: usize = worlds
        .iter()
        .map(|(_, o)| o.iter().filter(|x| x.is_success()).count())
        .sum();
    format!("{}: {ok}/{runs} succeed", scheduler.name())
}

const LEGEND_WIDTH: f64 = 560.0;
const LEGEND_HEIGHT: f64 = 24.0;

/// The colour legend of [`outcome_colour`], one swatch per colour, at `y`.
fn legend(svg: &mut Svg, y: f64) {
    let entries = [
        ("#59a14f", "every episode succeeds"),
        ("#e15759", "mostly disconnected"),
        ("#edc948", "mostly stuck"),
        ("#b07aa1", "mostly timeout"),
    ];
    let mut x = 4.0;
    for (colour, text) in entries {
        svg.rect(x, y, 12.0, 12.0, colour, "white");
        svg.text(x + 16.0, y + 10.0, 10.0, "start", text);
        x += 140.0;
    }
}
