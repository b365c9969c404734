//! The automaton shape: a table's decision as a layered, minimised
//! decision diagram over 8-bit chunks of the key.
//!
//! Layer 0 maps the first chunk's byte to a state; layer k maps a state and
//! the next chunk's byte to the next state; the last layer's entries are
//! the answers. A decision is one load per chunk, each depending on the
//! one before, and no branch at all.
//!
//! The states of a layer are the distinct residual decisions: what is left
//! of the decision once the chunks before are known. They are found top
//! down (a state is the set of rules still live and, when the guard is
//! folded in, the state of the guard's own diagram) and then merged bottom
//! up, as a BDD is reduced: two states whose rows of next states (over the
//! byte values a valid window can have) are equal are one.
//!
//! Built here, in the compiler, and written out as data: the construction
//! needs hash maps and a truth table of the guard over 2^24 arrangements of
//! modules, which a `const fn` cannot build in reasonable time.

use std::collections::HashMap;

use crate::rules::Table;
use crate::runtime::guard::{block_joins, proves_connected, BLOCK_CELLS};
use crate::runtime::{CompiledRule, Label, WindowKey, CENTRE};

/// What of the runtime's guard the diagram's answers include.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GuardIn {
    /// The answers are the first match's label, with [`NEEDS_GUARD`] set
    /// when the rule's move must still pass the guard.
    Flag,
    /// As `Flag`, but the flag is clear where the 3×3 block's ring already
    /// proves the move safe (the guard's first test folded in).
    Ring,
    /// The answers are the guarded decisions: nothing is left to do.
    Full,
}

/// The bit of an answer that says the move must still pass the guard.
pub const NEEDS_GUARD: u8 = 0x80;

/// A layered decision diagram over chunks of the key.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagram {
    /// The shift of each layer's chunk, in reading order: layer k reads
    /// `(key >> shifts[k]) & 0xff`.
    pub shifts: Vec<u32>,
    /// `layers[k][256 * s + b]`: the state of layer k + 1 that state s of
    /// layer k goes to on byte b, or for the last layer the answer. Layer 0
    /// has one state. A byte no valid window has maps to 0.
    pub layers: Vec<Vec<u32>>,
    /// The answer when there is no layer (no rule reads the key).
    pub constant: u32,
}

impl Diagram {
    /// Whether some answer still asks for the guard ([`NEEDS_GUARD`]).
    pub fn flagged(&self) -> bool {
        let flag = |a: &u32| a & u32::from(NEEDS_GUARD) != 0;
        match self.layers.last() {
            Some(answers) => answers.iter().any(flag),
            None => flag(&self.constant),
        }
    }

    /// The bytes of one entry of layer `k` as the generated code stores it:
    /// 1 for the answers, else 2 when the next layer has at most 256
    /// states (its first entry's index, a multiple of 256, fits 16 bits),
    /// else 4.
    pub fn entry_bytes(&self, k: usize) -> usize {
        match self.widths().get(k + 1) {
            None => 1,
            Some(&w) if w <= 256 => 2,
            Some(_) => 4,
        }
    }

    /// The bytes of the generated Rust's tables: each layer padded to a
    /// power of two entries (so that a masked index needs no bounds check).
    pub fn rust_table_bytes(&self) -> usize {
        self.layers
            .iter()
            .enumerate()
            .map(|(k, layer)| layer.len().next_power_of_two() * self.entry_bytes(k))
            .sum()
    }

    /// The states of all layers.
    pub fn states(&self) -> usize {
        self.widths().iter().sum()
    }

    /// The number of states of each layer (the first is 1).
    pub fn widths(&self) -> Vec<usize> {
        self.layers.iter().map(|l| l.len() / 256).collect()
    }

    /// The answer for `key` (as the generated code computes it).
    pub fn answer(&self, key: u64) -> u32 {
        if self.layers.is_empty() {
            return self.constant;
        }
        let mut state = 0u32;
        for (layer, &shift) in self.layers.iter().zip(&self.shifts) {
            state = layer[256 * state as usize + ((key >> shift) & 0xff) as usize];
        }
        state
    }
}

/// The key bits of 4 whole cells from `cell` on.
fn cell_chunk(cell: usize) -> u32 {
    2 * cell as u32
}

/// Whether `byte` can be chunk `shift`'s value in a valid window: no cell
/// both a module and an obstacle, the centre a module.
fn valid_byte(shift: u32, byte: u32) -> bool {
    let bits = u64::from(byte) << shift;
    let both = bits & (bits >> 1) & 0x5555_5555_5555_5555;
    // Pairs that straddle the chunk's edge are a cell's robot and obstacle
    // bits only when the shift is even.
    let both = if shift.is_multiple_of(2) {
        both
    } else {
        both & !(1 << shift)
    };
    let centre = 1u64 << (2 * CENTRE);
    let covers = |bit: u64| bit >> shift & 0xff != 0;
    both == 0
        && (!covers(centre) || bits & centre != 0)
        && (!covers(centre << 1) || bits & (centre << 1) == 0)
}

/// The rules' view a state keeps: the rules still live, as a bit set.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct Live(Vec<u64>);

/// The guard's own diagram over the same chunks, with its answer (whether
/// the window proves the move safe) at the end.
struct GuardDiagram {
    /// `next[k][256 * s + b]`, as [`Diagram::layers`]; the last layer's
    /// entries are 0 or 1.
    next: Vec<Vec<u32>>,
}

/// The robot bits (bit k: cell k) that chunk `shift`'s byte holds.
fn robots_of(shift: u32, byte: u32) -> u32 {
    let bits = u64::from(byte) << shift;
    let mut robots = 0u32;
    for k in 0..25 {
        robots |= ((bits >> (2 * k) & 1) as u32) << k;
    }
    robots
}

/// The diagram of `proves(robots)` (bit k: cell k a module), a function of
/// the robot bits of `cells` alone, over the chunks `shifts`.
fn guard_diagram(shifts: &[u32], cells: &[usize], proves: impl Fn(u32) -> bool) -> GuardDiagram {
    // The cells each chunk holds, in reading order: index bit i of the truth
    // table is order[i], the first chunk's cells the highest bits.
    let per_chunk: Vec<Vec<usize>> = shifts
        .iter()
        .map(|&s| {
            cells
                .iter()
                .copied()
                .filter(|&k| (s..s + 8).contains(&(2 * k as u32)))
                .collect()
        })
        .collect();
    let order: Vec<usize> = per_chunk.iter().flatten().rev().copied().collect();
    assert_eq!(
        order.len(),
        cells.len(),
        "the chunks cover the guard's cells"
    );
    let n = order.len();
    let mut ids: Vec<u32> = (0..1u32 << n)
        .map(|i| {
            let robots = order
                .iter()
                .enumerate()
                .fold(0u32, |acc, (bit, &k)| acc | ((i >> bit) & 1) << k);
            u32::from(proves(robots))
        })
        .collect();
    // Bottom up: the states of layer k are the distinct slices of the
    // table below a prefix of the first k chunks.
    let mut next = vec![Vec::new(); shifts.len()];
    for k in (0..shifts.len()).rev() {
        let cells_here = &per_chunk[k];
        let group = 1usize << cells_here.len();
        let mut seen: HashMap<&[u32], u32> = HashMap::new();
        let mut rows: Vec<&[u32]> = Vec::new();
        let mut parent = Vec::with_capacity(ids.len() / group);
        for slice in ids.chunks(group) {
            let id = *seen.entry(slice).or_insert_with(|| {
                rows.push(slice);
                rows.len() as u32 - 1
            });
            parent.push(id);
        }
        // Within a group, index bit j is cells_here[len - 1 - j] (the
        // chunk's cells were reversed with the rest).
        let len = cells_here.len();
        let slot: Vec<usize> = (0..256u32)
            .map(|b| {
                let robots = robots_of(shifts[k], b);
                cells_here.iter().enumerate().fold(0usize, |acc, (i, &c)| {
                    acc | (((robots >> c) & 1) as usize) << (len - 1 - i)
                })
            })
            .collect();
        let mut table = vec![0u32; 256 * rows.len()];
        for (s, row) in rows.iter().enumerate() {
            for (b, &j) in slot.iter().enumerate() {
                table[256 * s + b] = row[j];
            }
        }
        next[k] = table;
        ids = parent;
    }
    GuardDiagram { next }
}

/// The choices of [`build`]: the chunks (cell-aligned, reading order) and
/// how much of the guard the answers include.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plan {
    pub shifts: Vec<u32>,
    pub guard: GuardIn,
}

/// The cells a plan must cover: those the rules constrain and those the
/// folded-in part of the guard reads.
pub fn needed_cells(rules: &[CompiledRule], guard: GuardIn, guarded: bool) -> Vec<usize> {
    let constrained = crate::runtime::lookup::constrained_bits(rules);
    (0..25)
        .filter(|&k| {
            k != CENTRE
                && (constrained >> (2 * k) & 3 != 0
                    || guarded
                        && match guard {
                            GuardIn::Flag => false,
                            GuardIn::Ring => BLOCK_CELLS.contains(&k),
                            GuardIn::Full => true,
                        })
        })
        .collect()
}

/// The fewest runs of 4 consecutive cells that hold `cells` (sorted),
/// greedily from the lowest (optimal for points on a line), as key shifts.
pub fn cover(cells: &[usize]) -> Vec<u32> {
    let mut shifts = Vec::new();
    let mut end = 0;
    for &k in cells {
        if shifts.is_empty() || k >= end {
            // A chunk may not run past the key's 25 cells.
            let start = k.min(21);
            shifts.push(cell_chunk(start));
            end = start + 4;
        }
    }
    shifts
}

/// The most states (all layers together) an automaton may have: 512 states
/// of 256 entries are 128K entries, 256 KB of 16-bit entries, past what a
/// level-2 cache holds beside anything else.
pub const MAX_STATES: usize = 512;

/// The most states one layer may reach before merging, while the search
/// tries an order: past it the order is given up (its merged layer would
/// most likely not fit [`MAX_STATES`] either).
const MAX_UNMERGED: usize = 16 * MAX_STATES;

/// Why a table has no automaton within [`MAX_STATES`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TooLarge {
    /// The fewest states an order the search tried needed, when one
    /// finished.
    pub states: Option<usize>,
}

impl std::fmt::Display for TooLarge {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.states {
            Some(n) => write!(
                f,
                "the table's automaton needs {n} states, more than the {MAX_STATES} the shape allows"
            ),
            None => write!(
                f,
                "the table's automaton needs more than the {MAX_STATES} states the shape allows in every chunk order tried"
            ),
        }
    }
}

/// The automaton of `table`: the chunk order with the fewest states (a
/// search over the sets of chunks read first, as a BDD's variable order,
/// exact over the orders of the chunks), and the guard folded into the
/// answers when the table has one and that is not larger than keeping it
/// as a flag (answers with [`NEEDS_GUARD`]).
pub fn automaton(table: &Table) -> std::result::Result<Diagram, TooLarge> {
    let rules = table.compile();
    let needs = super::needs_guard(table);
    let guarded = needs.iter().any(|&g| g);
    let flag_chunks = cover(&needed_cells(&rules, GuardIn::Flag, guarded));
    let flagged = best_order(&rules, &needs, &flag_chunks);
    if !guarded {
        return flagged.map(|(_, d)| d);
    }
    // Folded in, the guard reads every cell: the order is chosen on the
    // rules over those chunks, and the guard joins it once.
    let all_chunks = cover(&needed_cells(&rules, GuardIn::Full, true));
    let folded = best_order(&rules, &needs, &all_chunks).and_then(|(order, _)| {
        let plan = Plan {
            shifts: order,
            guard: GuardIn::Full,
        };
        let d = build_capped(&rules, &needs, &plan, MAX_UNMERGED)
            .map_err(|_| TooLarge { states: None })?;
        let states = d.states();
        if states > MAX_STATES {
            return Err(TooLarge {
                states: Some(states),
            });
        }
        Ok(d)
    });
    match (folded, flagged) {
        (Ok(f), Ok((_, g))) => Ok(if f.states() <= g.states() { f } else { g }),
        (Ok(f), Err(_)) => Ok(f),
        (Err(_), Ok((_, g))) => Ok(g),
        (Err(a), Err(b)) => Err(TooLarge {
            states: match (a.states, b.states) {
                (Some(x), Some(y)) => Some(x.min(y)),
                (x, y) => x.or(y),
            },
        }),
    }
}

/// The order of `chunks` whose flagged diagram has the fewest states, with
/// that diagram. The number of states after a set of chunks does not depend
/// on the order they were read in, so a search over sets (`2^n` of them,
/// `n` at most 7) finds the best of the `n!` orders: one build per set not
/// yet seen as a prefix of an earlier build.
fn best_order(
    rules: &[CompiledRule],
    needs: &[bool],
    chunks: &[u32],
) -> std::result::Result<(Vec<u32>, Diagram), TooLarge> {
    let n = chunks.len();
    let full = (1usize << n) - 1;
    // width[set]: the merged states after reading `set` first (None: too
    // many to try).
    let mut width: Vec<Option<Option<usize>>> = vec![None; 1 << n];
    for set in 0..full {
        if width[set].is_some() {
            continue;
        }
        let mut order: Vec<usize> = (0..n).filter(|i| set >> i & 1 != 0).collect();
        order.extend((0..n).filter(|i| set >> i & 1 == 0));
        let plan = Plan {
            shifts: order.iter().map(|&i| chunks[i]).collect(),
            guard: GuardIn::Flag,
        };
        match build_capped(rules, needs, &plan, MAX_UNMERGED) {
            Ok(d) => {
                let mut prefix = 0;
                for (&w, &i) in d.widths().iter().zip(&order) {
                    width[prefix] = Some(Some(w));
                    prefix |= 1 << i;
                }
            }
            // The set read before the layer that grew too large is given
            // up, and `set` with it when it holds that set (an order of
            // `set` that passes is not looked for).
            Err(layer) => {
                let given_up = order[..layer].iter().fold(0, |acc, &i| acc | 1 << i);
                width[given_up].get_or_insert(None);
                width[set].get_or_insert(None);
            }
        }
    }
    // The cheapest path from the empty set to all chunks.
    let mut best: Vec<Option<(usize, Vec<usize>)>> = vec![None; 1 << n];
    best[0] = Some((0, Vec::new()));
    for set in 0..full {
        let (Some((cost, order)), Some(Some(w))) = (best[set].clone(), width[set]) else {
            continue;
        };
        for i in (0..n).filter(|i| set >> i & 1 == 0) {
            let next = set | 1 << i;
            let cost = cost + w;
            if best[next].as_ref().is_none_or(|(c, _)| cost < *c) {
                let mut o = order.clone();
                o.push(i);
                best[next] = Some((cost, o));
            }
        }
    }
    let Some((_, order)) = best[full].clone() else {
        return Err(TooLarge { states: None });
    };
    let shifts: Vec<u32> = order.iter().map(|&i| chunks[i]).collect();
    let plan = Plan {
        shifts: shifts.clone(),
        guard: GuardIn::Flag,
    };
    let d =
        build_capped(rules, needs, &plan, MAX_UNMERGED).map_err(|_| TooLarge { states: None })?;
    if d.states() > MAX_STATES {
        return Err(TooLarge {
            states: Some(d.states()),
        });
    }
    Ok((shifts, d))
}

/// The diagram of `table`'s decision under `plan`.
pub fn build(table: &Table, plan: &Plan) -> Diagram {
    let rules = table.compile();
    let needs = super::needs_guard(table);
    build_capped(&rules, &needs, plan, usize::MAX).expect("no cap to pass")
}

/// [`build`] on compiled rules and, per rule, whether its move passes the
/// guard; `Err(k)` when layer k + 1 passes `cap` states before merging.
pub fn build_capped(
    rules: &[CompiledRule],
    needs: &[bool],
    plan: &Plan,
    cap: usize,
) -> std::result::Result<Diagram, usize> {
    let shifts = &plan.shifts;
    let layers = shifts.len();
    let words = rules.len().div_ceil(64).max(1);
    let guarded = needs.iter().any(|&g| g);
    // Per chunk and byte, the rules admitting it.
    let admits: Vec<Vec<Vec<u64>>> = shifts
        .iter()
        .map(|&s| {
            (0..256u64)
                .map(|b| {
                    let mut set = vec![0u64; words];
                    for (i, r) in rules.iter().enumerate() {
                        if b & (r.mask >> s & 0xff) == r.value >> s & 0xff {
                            set[i / 64] |= 1 << (i % 64);
                        }
                    }
                    set
                })
                .collect()
        })
        .collect();
    // settled[k]: the rules that constrain nothing after layer k.
    let settled: Vec<Vec<u64>> = (0..layers)
        .map(|k| {
            let later = shifts[k + 1..]
                .iter()
                .fold(0u64, |acc, &s| acc | (0xff << s));
            let mut set = vec![0u64; words];
            for (i, r) in rules.iter().enumerate() {
                if r.mask & later == 0 {
                    set[i / 64] |= 1 << (i % 64);
                }
            }
            set
        })
        .collect();
    let guard = match (guarded, plan.guard) {
        (false, _) | (true, GuardIn::Flag) => None,
        (true, GuardIn::Ring) => Some(guard_diagram(shifts, &BLOCK_CELLS_NO_CENTRE, |robots| {
            block_joins(block_of(robots))
        })),
        (true, GuardIn::Full) => {
            let cells: Vec<usize> = (0..25).filter(|&k| k != CENTRE).collect();
            Some(guard_diagram(shifts, &cells, |robots| {
                proves_connected(robots_key(robots))
            }))
        }
    };
    let mut all = vec![0u64; words];
    for i in 0..rules.len() {
        all[i / 64] |= 1 << (i % 64);
    }
    // With no chunk at all, the first rule (if any) decides.
    if layers == 0 {
        let mut live = all;
        if let Some(first) = first_bit(&live, &vec![u64::MAX; words]) {
            clear_after(&mut live, first);
        }
        let answer = answer_of(rules, needs, plan.guard, guard.is_some(), &Live(live), 0);
        return Ok(Diagram {
            shifts: Vec::new(),
            layers: Vec::new(),
            constant: answer,
        });
    }
    // Top down: the distinct (live rules, guard state) of each layer.
    type State = (Live, u32);
    let mut states: Vec<Vec<State>> = vec![vec![(Live(all), 0)]];
    let mut edges: Vec<Vec<u32>> = Vec::with_capacity(layers);
    for k in 0..layers {
        let mut index: HashMap<State, u32> = HashMap::new();
        let mut next: Vec<State> = Vec::new();
        let mut table = vec![0u32; 256 * states[k].len()];
        for (s, (live, g)) in states[k].iter().enumerate() {
            for b in 0..256u32 {
                if !valid_byte(shifts[k], b) {
                    continue;
                }
                let mut set: Vec<u64> = live
                    .0
                    .iter()
                    .zip(&admits[k][b as usize])
                    .map(|(l, a)| l & a)
                    .collect();
                // The first live rule with nothing left to test decides
                // over every rule after it.
                if let Some(first) = first_bit(&set, &settled[k]) {
                    clear_after(&mut set, first);
                }
                let g2 = guard
                    .as_ref()
                    .map_or(0, |d| d.next[k][256 * *g as usize + b as usize]);
                let state = (Live(set), g2);
                let id = match index.get(&state) {
                    Some(&id) => id,
                    None => {
                        if next.len() >= cap {
                            return Err(k + 1);
                        }
                        next.push(state.clone());
                        index.insert(state, next.len() as u32 - 1);
                        next.len() as u32 - 1
                    }
                };
                table[256 * s + b as usize] = id;
            }
        }
        edges.push(table);
        states.push(next);
    }
    let answers: Vec<u32> = states[layers]
        .iter()
        .map(|(live, g)| answer_of(rules, needs, plan.guard, guard.is_some(), live, *g))
        .collect();
    Ok(minimise(shifts.clone(), edges, answers))
}

/// The answer of a final state: the first live rule's label, STAY for
/// none; with the guard folded in, STAY for a move the guard refuses
/// (`g`, the guard diagram's answer, 0), else [`NEEDS_GUARD`] on a move
/// that must still pass it.
fn answer_of(
    rules: &[CompiledRule],
    needs: &[bool],
    mode: GuardIn,
    folded: bool,
    live: &Live,
    g: u32,
) -> u32 {
    let Some(i) = first_bit(&live.0, &vec![u64::MAX; live.0.len()]) else {
        return 0;
    };
    let label = rules[i].action;
    let answer = u32::from(label.index());
    let must = needs.get(i).copied().unwrap_or(false) && label != Label::Stay;
    match (must, mode, folded) {
        (false, _, _) => answer,
        (true, GuardIn::Full, true) if g == 1 => answer,
        (true, GuardIn::Full, true) => 0,
        (true, GuardIn::Ring, true) if g == 1 => answer,
        (true, _, _) => answer | u32::from(NEEDS_GUARD),
    }
}

/// The block cells but the centre: what the ring reads.
const BLOCK_CELLS_NO_CENTRE: [usize; 8] = [6, 7, 8, 11, 13, 16, 17, 18];

/// The guard's 9-bit block (bit j: `BLOCK_CELLS[j]`) of robot bits.
fn block_of(robots: u32) -> u32 {
    BLOCK_CELLS
        .iter()
        .enumerate()
        .fold(0, |acc, (j, &k)| acc | ((robots >> k) & 1) << j)
}

/// The key whose modules are `robots` (and the centre), the rest empty.
fn robots_key(robots: u32) -> WindowKey {
    let mut bits = 1u64 << (2 * CENTRE);
    for k in 0..25 {
        bits |= u64::from((robots >> k) & 1) << (2 * k);
    }
    WindowKey::from_bits(bits).expect("a valid key")
}

/// The lowest bit set in both `a` and `b`.
fn first_bit(a: &[u64], b: &[u64]) -> Option<usize> {
    a.iter()
        .zip(b)
        .enumerate()
        .find(|(_, (x, y))| *x & *y != 0)
        .map(|(w, (x, y))| 64 * w + (x & y).trailing_zeros() as usize)
}

/// Clears every bit above `i`.
fn clear_after(set: &mut [u64], i: usize) {
    let (w, bit) = (i / 64, i % 64);
    if bit < 63 {
        set[w] &= (1u64 << (bit + 1)) - 1;
    }
    for x in &mut set[w + 1..] {
        *x = 0;
    }
}

/// Merges, bottom up, the states whose rows are equal on valid bytes.
fn minimise(shifts: Vec<u32>, edges: Vec<Vec<u32>>, answers: Vec<u32>) -> Diagram {
    let layers = edges.len();
    let valid: Vec<Vec<usize>> = shifts
        .iter()
        .map(|&s| (0..256).filter(|&b| valid_byte(s, b as u32)).collect())
        .collect();
    let mut out: Vec<Vec<u32>> = vec![Vec::new(); layers];
    // `rename[s]`: the merged id of state s of the layer below.
    let mut rename: Vec<u32> = answers;
    for k in (0..layers).rev() {
        let width = edges[k].len() / 256;
        let mut seen: HashMap<Vec<u32>, u32> = HashMap::new();
        let mut table = Vec::new();
        let mut mine = Vec::with_capacity(width);
        for s in 0..width {
            let row: Vec<u32> = valid[k]
                .iter()
                .map(|&b| rename[edges[k][256 * s + b] as usize])
                .collect();
            let id = match seen.get(&row) {
                Some(&id) => id,
                None => {
                    let id = (table.len() / 256) as u32;
                    let mut full = vec![0u32; 256];
                    for (&b, &v) in valid[k].iter().zip(&row) {
                        full[b] = v;
                    }
                    table.extend(full);
                    seen.insert(row, id);
                    id
                }
            };
            mine.push(id);
        }
        out[k] = table;
        rename = mine;
    }
    // Layer 0 has one state after merging, since it had one before.
    Diagram {
        shifts,
        layers: out,
        constant: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::{Cell, Controller};

    fn table(text: &str) -> Table {
        crate::rules::parse(&crate::diag::Source::new("t.lr", text)).unwrap()
    }

    fn file(path: &str) -> Table {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
        table(&std::fs::read_to_string(path).unwrap())
    }

    /// Valid keys, every cell uniform, from a fixed seed.
    fn keys(n: usize) -> Vec<WindowKey> {
        let mut state = 7u64;
        let cells = [Cell::Empty, Cell::Module, Cell::Obstacle];
        (0..n)
            .map(|_| {
                WindowKey::from_fn(|_, _| {
                    state = state
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    cells[(state >> 33) as usize % 3]
                })
            })
            .collect()
    }

    /// The label `d` decides for `key`, the guard called where it says so.
    fn decide(d: &Diagram, key: WindowKey) -> Label {
        let a = d.answer(key.bits());
        let label = Label::from_index((a & 0x7f) as u8).expect("a label");
        if a & u32::from(NEEDS_GUARD) != 0 {
            crate::runtime::guard(key, label)
        } else {
            label
        }
    }

    const ANYTHING_NE: &str = "lrc-rules 1\nname \"ne\"\nwindow 5x5\ncombine first match wins, no match: STAY\n\nrule anything -> NE\n  ? ? ? ? ?\n  ? ? ? ? ?\n  ? ? @ ? ?\n  ? ? ? ? ?\n  ? ? ? ? ?\n";

    #[test]
    fn every_plan_decides_as_the_interpreter() {
        let tables = [
            file("rules/eastward.lr"),
            file("rules/eastward-obstacles.lr"),
            table(ANYTHING_NE),
        ];
        for t in &tables {
            let rules = t.compile();
            let needs = crate::emit::needs_guard(t);
            let guarded = needs.iter().any(|&g| g);
            let ctl = t.controller();
            for mode in [GuardIn::Flag, GuardIn::Ring, GuardIn::Full] {
                let shifts = cover(&needed_cells(&rules, mode, guarded));
                let d = build(
                    t,
                    &Plan {
                        shifts,
                        guard: mode,
                    },
                );
                for k in keys(5000) {
                    assert_eq!(decide(&d, k), ctl.decide(k), "{mode:?}\n{k}");
                }
            }
            let chosen = automaton(t).expect("small tables fit");
            for k in keys(5000) {
                assert_eq!(decide(&chosen, k), ctl.decide(k), "\n{k}");
            }
        }
    }

    #[test]
    fn the_guard_alone_folds_into_a_small_diagram() {
        // One guarded rule that always moves: the flag needs no chunk, the
        // folded guard reads all 24 cells.
        let t = table(ANYTHING_NE);
        let chosen = automaton(&t).unwrap();
        let folded = build(
            &t,
            &Plan {
                shifts: cover(&needed_cells(&t.compile(), GuardIn::Full, true)),
                guard: GuardIn::Full,
            },
        );
        assert_eq!(folded.shifts.len(), 6);
        assert!(!folded.flagged());
        assert_eq!(folded.widths(), [1, 5, 15, 26, 16, 7]);
        // The folded diagram is the runtime's guard on every arrangement
        // of modules around the centre (obstacles do not count for it).
        let mut differ = 0u32;
        for robots in 0..1u32 << 24 {
            let robots = (robots & 0xfff) | (robots >> 12) << 13;
            let key = robots_key(robots);
            let want = crate::runtime::guard(key, Label::NE);
            differ += u32::from(decide(&folded, key) != want);
        }
        assert_eq!(differ, 0);
        // The flag needs no chunk: a constant that calls the guard.
        assert_eq!(chosen.states(), 0);
        assert!(chosen.flagged());
    }

    #[test]
    fn a_table_too_large_is_refused_and_small_ones_are_sized() {
        let demos = automaton(&file("rules/demos.lr"));
        assert!(demos.is_err(), "rules/demos.lr fits after all");
        let east = automaton(&file("rules/eastward.lr")).unwrap();
        // 11 rules over 4 chunks; the first layer has one state.
        assert_eq!(east.shifts.len(), 4);
        assert_eq!(east.widths()[0], 1);
        eprintln!("eastward: {:?} {:?}", east.shifts, east.widths());
    }

    #[test]
    fn bytes_no_window_has_are_known() {
        // Chunk 0 holds cells 0..3: a cell with both bits is no window's.
        assert!(valid_byte(0, 0b01_10_00_01));
        assert!(!valid_byte(0, 0b11));
        // Chunk at bit 24 holds the centre, which is a module.
        assert!(valid_byte(24, 0b01));
        assert!(!valid_byte(24, 0b00));
        assert_eq!((0..256).filter(|&b| valid_byte(0, b)).count(), 81);
    }
}
