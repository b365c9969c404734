//! How much a partial-order reduction could save `lrc verify`: the strong
//! stubborn set of each configuration, computed beside a full search (not in
//! the product path), against the enabled set.
//!
//! Events are "the module at p moves d" (p any cell, d one of the eight
//! directions). An event reads the 5×5 window around p (its decision, its
//! target, the guard's proof) and writes p and p + d. The construction is
//! the standard one (D1, D2): start from one enabled event; for an enabled
//! event add every event that writes its read set or reads its write set;
//! for a disabled one add one necessary enabling set, from its cheapest
//! failing condition: its cell empty → the moves into it; its target a
//! module → that module's moves; its target an obstacle → nothing (it is
//! never enabled); else its decision differs → the events writing its
//! window. The set kept is the smallest over the enabled seeds.
//!
//! What is measured is optimistic for the reduction: neither the visibility
//! of success nor the cycle proviso is added (both only enlarge a set), and
//! events at cells more than 4 cells outside the robot's box are left out.
//! So a share of states where the set is smaller than the enabled set is an
//! upper bound on what a sound reduction would get. The figures are printed
//! (`cargo test --test it verify_stubborn -- --nocapture`): on every sampled
//! state of 2..4 × 2..4 and 2×5..2×8, for both tables, the set is the
//! enabled set.

use crate::verify::table;
use lrc::lattice::{Pos, World};
use lrc::runtime::{Cell, Label};
use lrc::verify::{self, Config, Decisions, Space};

/// Cells more than this far outside the box hold no event.
const MARGIN: i32 = 4;

/// One configuration's events on a grid over its box and the margin.
struct Events<'a> {
    lo: Pos,
    w: i32,
    h: i32,
    cells: Vec<Cell>,
    /// Per cell, the direction its module's move is (index 0..8), if it
    /// decides one that passes every rule, and whether its window proves it
    /// connected (else its read set is the whole robot).
    decided: Vec<Option<(usize, bool)>>,
    _space: &'a Space,
}

impl<'a> Events<'a> {
    fn of(space: &'a Space, c: Config, d: &Decisions) -> Events<'a> {
        let ps: Vec<Pos> = c.positions().collect();
        let (x0, x1) = (
            ps.iter().map(|p| p.x).min().unwrap(),
            ps.iter().map(|p| p.x).max().unwrap(),
        );
        let (y0, y1) = (
            ps.iter().map(|p| p.y).min().unwrap(),
            ps.iter().map(|p| p.y).max().unwrap(),
        );
        let lo = Pos::new(x0 - MARGIN, y0 - MARGIN);
        let (w, h) = (x1 - x0 + 1 + 2 * MARGIN, y1 - y0 + 1 + 2 * MARGIN);
        let mut cells = Vec::with_capacity((w * h) as usize);
        let mut decided = Vec::with_capacity((w * h) as usize);
        for y in 0..h {
            for x in 0..w {
                let p = Pos::new(lo.x + x, lo.y + y);
                let cell = space.cell(c, p);
                cells.push(cell);
                decided.push(if cell == Cell::Module {
                    d.decided(space.window(c, p)).and_then(|m| {
                        let connected = m.proved_connected || c.connected_without(p);
                        let k = Label::DIRECTIONS.iter().position(|&l| l == m.dir).unwrap();
                        connected.then_some((k, m.proved_connected))
                    })
                } else {
                    None
                });
            }
        }
        Events {
            lo,
            w,
            h,
            cells,
            decided,
            _space: space,
        }
    }

    fn index(&self, p: Pos) -> Option<usize> {
        let (x, y) = (p.x - self.lo.x, p.y - self.lo.y);
        (x >= 0 && y >= 0 && x < self.w && y < self.h).then(|| (y * self.w + x) as usize)
    }

    fn pos(&self, i: usize) -> Pos {
        Pos::new(self.lo.x + i as i32 % self.w, self.lo.y + i as i32 / self.w)
    }

    fn enabled(&self, e: usize) -> bool {
        self.decided[e / 8].is_some_and(|(k, _)| k == e % 8)
    }

    fn all_enabled(&self) -> Vec<usize> {
        (0..self.decided.len())
            .filter_map(|i| self.decided[i].map(|(k, _)| 8 * i + k))
            .collect()
    }

    /// The events writing a cell of the window around `p`: those whose cell
    /// or target lies in it.
    fn writers_of_window(&self, p: Pos, out: &mut impl FnMut(usize)) {
        for dy in -3..=3 {
            for dx in -3..=3 {
                let q = p.offset(dx, dy);
                let Some(qi) = self.index(q) else { continue };
                for (k, &d) in Label::DIRECTIONS.iter().enumerate() {
                    let t = q.step(d);
                    let inside = |r: Pos| (r.x - p.x).abs() <= 2 && (r.y - p.y).abs() <= 2;
                    if inside(q) || inside(t) {
                        out(8 * qi + k);
                    }
                }
            }
        }
    }

    /// The events reading `cell`: those whose window holds it.
    fn readers_of(&self, cell: Pos, out: &mut impl FnMut(usize)) {
        for dy in -2..=2 {
            for dx in -2..=2 {
                if let Some(qi) = self.index(cell.offset(dx, dy)) {
                    for k in 0..8 {
                        out(8 * qi + k);
                    }
                }
            }
        }
    }

    /// The enabled events of the stubborn closure of `seed`, stopping once
    /// it holds `stop` of them.
    fn closure(&self, seed: usize, stop: usize) -> usize {
        let mut in_set = vec![false; self.cells.len() * 8];
        let mut work = vec![seed];
        in_set[seed] = true;
        let mut enabled = 0;
        while let Some(e) = work.pop() {
            let p = self.pos(e / 8);
            let dir = Label::DIRECTIONS[e % 8];
            let mut add = |f: usize| {
                if !in_set[f] {
                    in_set[f] = true;
                    work.push(f);
                }
            };
            if self.enabled(e) {
                enabled += 1;
                // A move the window does not prove connected reads the
                // whole robot.
                let proved = self.decided[e / 8].is_some_and(|(_, proved)| proved);
                if enabled >= stop || !proved {
                    return stop;
                }
                self.writers_of_window(p, &mut add);
                self.readers_of(p, &mut add);
                self.readers_of(p.step(dir), &mut add);
            } else if self.cells[e / 8] != Cell::Module {
                // Moves into p.
                for (k, &d) in Label::DIRECTIONS.iter().enumerate() {
                    if let Some(qi) = self.index(p.step(d.reverse())) {
                        add(8 * qi + k);
                    }
                }
            } else {
                let t = p.step(dir);
                match self.index(t).map(|ti| (ti, self.cells[ti])) {
                    // The module at the target moving away.
                    Some((ti, Cell::Module)) => (0..8).for_each(|k| add(8 * ti + k)),
                    // Never enabled.
                    Some((_, Cell::Obstacle)) => {}
                    // Past the margin: left out.
                    None => {}
                    Some((_, Cell::Empty)) => self.writers_of_window(p, &mut add),
                }
            }
        }
        enabled
    }

    /// The fewest enabled events of a stubborn set over the enabled seeds
    /// (the enabled set's size when none is smaller).
    fn smallest(&self) -> (usize, usize) {
        let all = self.all_enabled();
        let best = all
            .iter()
            .map(|&s| self.closure(s, all.len()))
            .min()
            .unwrap_or(0);
        (best, all.len())
    }
}

struct Share {
    states: usize,
    with_moves: usize,
    smaller: usize,
    enabled: usize,
    kept: usize,
}

/// The share over at most `sample` states of the full search of `world`,
/// spread evenly over its state list.
fn measure(c: &dyn lrc::runtime::Controller, world: &World, sample: usize) -> Share {
    let d = Decisions::new(c);
    let ex = verify::explore(world, &d, 5, 400_000, |_| {}).unwrap();
    let n = ex.expanded;
    let step = (n / sample).max(1);
    let mut s = Share {
        states: 0,
        with_moves: 0,
        smaller: 0,
        enabled: 0,
        kept: 0,
    };
    for i in (0..n).step_by(step) {
        if ex.success[i] {
            continue;
        }
        let events = Events::of(&ex.space, ex.config(i as u32), &d);
        let (best, all) = events.smallest();
        // The closure always holds its seed: a state with a move keeps one.
        assert!(all == 0 || best >= 1);
        assert!(best <= all);
        s.states += 1;
        if all > 0 {
            s.with_moves += 1;
            s.enabled += all;
            s.kept += best;
            if best < all {
                s.smaller += 1;
            }
        }
    }
    s
}

#[test]
fn stubborn_sets_are_measured_against_the_enabled_sets() {
    let mut starts: Vec<(u32, u32)> = Vec::new();
    for rows in 2..=4 {
        for cols in 2..=4 {
            starts.push((rows, cols));
        }
    }
    for k in 5..=8 {
        starts.push((2, k));
    }
    println!("table     start  sampled  with a move  smaller  share  enabled  kept");
    for name in ["rules/eastward.lr", "rules/demos.lr"] {
        let c = table(name);
        for &(rows, cols) in &starts {
            let s = measure(&c, &World::rectangle(rows, cols), 300);
            println!(
                "{:<8}  {:>5}  {:>7}  {:>11}  {:>7}  {:>4.1}%  {:>7}  {:>4}",
                name.trim_start_matches("rules/").trim_end_matches(".lr"),
                format!("{rows}x{cols}"),
                s.states,
                s.with_moves,
                s.smaller,
                100.0 * s.smaller as f64 / s.with_moves.max(1) as f64,
                s.enabled,
                s.kept
            );
            assert!(s.with_moves > 0);
            // See `the_closure_spans_the_connected_robot`.
            assert_eq!(s.smaller, 0, "{name} {rows}x{cols}");
        }
    }
}

/// Why no state has a smaller set: a module's move towards an edge
/// neighbour is disabled by its occupied target, so its necessary enabling
/// set is that neighbour's moves, and so on along the robot: from the seed's
/// module the closure takes every module's events, since the robot is
/// connected. Even the two ends of a row of 12, each rolling inwards with
/// the ten between them staying, are not separated.
#[test]
fn the_closure_spans_the_connected_robot() {
    let roll_inwards = lrc::runtime::FnController(|k: lrc::runtime::WindowKey| {
        let floor = k.at(0, -1) == Some(Cell::Obstacle);
        if floor && k.at(-1, 0) != Some(Cell::Module) {
            Label::NE
        } else if floor && k.at(1, 0) != Some(Cell::Module) {
            Label::NW
        } else {
            Label::Stay
        }
    });
    let row = World::rectangle(1, 12);
    let space = Space::of(&row);
    let d = Decisions::new(&roll_inwards);
    let c = Config::encode(&row.modules().iter().copied().collect::<Vec<_>>()).unwrap();
    let events = Events::of(&space, c, &d);
    assert_eq!(events.all_enabled().len(), 2, "both ends decide a move");
    assert_eq!(events.smallest(), (2, 2));
}
