//! The bit-sliced shape: a table's decision for a batch of windows at
//! once, as a network of ANDs and ORs over the planes of the batch's key
//! bits (`lrc_runtime::sliced` has the planes, the guard's flood and the
//! labels' way back), written out as straight-line Rust or C.
//!
//! [`program`] builds the network from the rules: each rule is the AND of
//! its literals (a key bit or its complement, one per constrained bit), and
//! an AND of two literals that several rules share is computed once (a
//! greedy cover by the pair most rules share, as common subexpressions are
//! eliminated), which takes `rules/demos.lr`'s 1 248 literals to far fewer
//! ANDs. Consecutive rules with the same label form a run: the run's match
//! is the OR of its rules', and the first run that matches a window gives
//! its label, which is first match wins since a run's rules answer alike.
//! Within a run, a window that an unproved rule (one whose answer needs the
//! guard, [`super::needs_guard`]) matches and no proved one does needs the
//! guard; where a proved rule matches too the guard cannot change the
//! answer (`Table::self_guarded`), so the order of the run's rules does not
//! matter there either.
//!
//! A key design decision is that the network is emitted as code, not as
//! data a loop reads: the ANDs then cost one instruction per 64 windows a
//! word, which is what makes the shape fast, and the text is as long as
//! the table's literals.

use std::collections::BTreeMap;
use std::fmt::Write;

use crate::rules::Table;
use crate::runtime::Label;

/// An input of an AND: a key bit, its complement, a shared AND, or every
/// window (the match of a rule that constrains nothing).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Operand {
    /// Bit b of the key is one (`true`) or zero (`false`).
    Bit(u32, bool),
    /// The AND [`Program::ands`]`[i]`.
    And(usize),
    /// Every window.
    All,
}

/// A run of consecutive rules with the same label.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Run {
    pub label: Label,
    /// The matches of its rules that need no guard.
    pub proved: Vec<Operand>,
    /// The matches of its rules whose answer passes the guard.
    pub unproved: Vec<Operand>,
}

/// A table as the network of the bit-sliced shape (module doc).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Program {
    /// `ands[i]` is the AND of its two operands, each a bit or an earlier AND.
    pub ands: Vec<(Operand, Operand)>,
    /// The runs, in table order.
    pub runs: Vec<Run>,
}

impl Program {
    /// Whether some window's answer may need the guard.
    pub fn guarded(&self) -> bool {
        self.runs
            .iter()
            .any(|r| !r.unproved.is_empty() && r.label != Label::Stay)
    }
}

/// The network of `table` (module doc).
pub(crate) fn program(table: &Table) -> Program {
    let compiled = table.compile();
    let needs_guard = super::needs_guard(table);
    // Each rule's literals, to be covered by shared ANDs.
    let mut terms: Vec<Vec<Operand>> = compiled
        .iter()
        .map(|r| {
            (0..crate::runtime::KEY_BITS)
                .filter(|&b| r.mask >> b & 1 != 0)
                .map(|b| Operand::Bit(b, r.value >> b & 1 != 0))
                .collect()
        })
        .collect();
    let mut ands: Vec<(Operand, Operand)> = Vec::new();
    // Greedy: the pair of operands most rules share becomes one AND,
    // until no pair is shared (ties to the smallest pair, so the same
    // table gives the same network).
    loop {
        let mut counts: BTreeMap<(Operand, Operand), usize> = BTreeMap::new();
        for t in &terms {
            for (i, &a) in t.iter().enumerate() {
                for &b in &t[i + 1..] {
                    *counts.entry((a, b)).or_default() += 1;
                }
            }
        }
        let Some((&pair, &count)) = counts.iter().max_by(|x, y| x.1.cmp(y.1).then(y.0.cmp(x.0)))
        else {
            break;
        };
        if count < 2 {
            break;
        }
        let node = Operand::And(ands.len());
        ands.push(pair);
        for t in &mut terms {
            if t.contains(&pair.0) && t.contains(&pair.1) {
                t.retain(|&o| o != pair.0 && o != pair.1);
                // Operands stay sorted: ANDs after bits, newest last.
                t.push(node);
            }
        }
    }
    // What is left of each rule, chained.
    let matches: Vec<Operand> = terms
        .into_iter()
        .map(|t| {
            let mut it = t.into_iter();
            let Some(mut acc) = it.next() else {
                return Operand::All;
            };
            for o in it {
                ands.push((acc, o));
                acc = Operand::And(ands.len() - 1);
            }
            acc
        })
        .collect();
    let mut runs: Vec<Run> = Vec::new();
    for ((rule, m), &unproved) in compiled.iter().zip(matches).zip(&needs_guard) {
        if runs.last().is_none_or(|r| r.label != rule.action) {
            runs.push(Run {
                label: rule.action,
                proved: Vec::new(),
                unproved: Vec::new(),
            });
        }
        let run = runs.last_mut().expect("pushed above");
        if unproved {
            run.unproved.push(m);
        } else {
            run.proved.push(m);
        }
    }
    Program { ands, runs }
}

/// The Rust of `decide_many`: the network over a batch's planes, for the
/// sliced shape of [`super::rust`].
pub(crate) fn rust(out: &mut String, p: &Program) {
    let operand = |o: Operand| match o {
        Operand::Bit(b, true) => format!("p[{b}]"),
        Operand::Bit(b, false) => format!("not(p[{b}])"),
        Operand::And(i) => format!("t{i}"),
        Operand::All => "ALL".to_string(),
    };
    let mut body = String::new();
    for (i, &(a, b)) in p.ands.iter().enumerate() {
        let line = match (a, b) {
            (x, Operand::Bit(bit, false)) | (Operand::Bit(bit, false), x) => {
                format!("andn({}, p[{bit}])", operand(x))
            }
            (x, y) => format!("and({}, {})", operand(x), operand(y)),
        };
        let _ = writeln!(body, "        let t{i} = {line};");
    }
    let guarded = p.guarded();
    let writes_bits = guarded || p.runs.iter().any(|r| r.label != Label::Stay);
    let _ = writeln!(
        body,
        "        let {}bits = [NONE; 4];",
        if writes_bits { "mut " } else { "" }
    );
    if guarded {
        body.push_str("        let mut need = NONE;\n");
    }
    let last = p.runs.len().saturating_sub(1);
    for (r, run) in p.runs.iter().enumerate() {
        let _ = writeln!(body, "        // The run of {}.", run.label);
        let or_of = |name: &str, ops: &[Operand], body: &mut String| {
            let _ = writeln!(body, "        let {name} = {};", operand(ops[0]));
            for &o in &ops[1..] {
                let _ = writeln!(body, "        let {name} = or({name}, {});", operand(o));
            }
        };
        let all: Vec<Operand> = run.proved.iter().chain(&run.unproved).copied().collect();
        or_of("run", &all, &mut body);
        // The windows no earlier run matched.
        match (r, r == last) {
            (0, true) => body.push_str("        let hit = run;\n"),
            (0, false) => {
                let _ = writeln!(
                    body,
                    "        let hit = run;\n        let {}undecided = not(run);",
                    if last > 1 { "mut " } else { "" }
                );
            }
            (_, true) => body.push_str("        let hit = and(run, undecided);\n"),
            (_, false) => body.push_str(
                "        let hit = and(run, undecided);\n        undecided = andn(undecided, run);\n",
            ),
        }
        let n = run.label.index();
        for j in 0..4 {
            if n >> j & 1 != 0 {
                let _ = writeln!(body, "        bits[{j}] = or(bits[{j}], hit);");
            }
        }
        if guarded && run.label != Label::Stay && !run.unproved.is_empty() {
            if run.proved.is_empty() {
                body.push_str("        need = or(need, hit);\n");
            } else {
                or_of("proved", &run.proved, &mut body);
                body.push_str("        need = or(need, andn(hit, proved));\n");
            }
        }
    }
    if guarded {
        body.push_str(
            "        if any(need) {\n\
             \x20           let stay = guard_fails(&p, need);\n\
             \x20           for b in &mut bits {\n\
             \x20               *b = andn(*b, stay);\n\
             \x20           }\n\
             \x20       }\n",
        );
    }
    body.push_str("        write_labels(&bits, out);\n");
    let reads_planes = body.contains("p[") || guarded;
    // The runtime's names the body calls, in rustfmt's order (functions,
    // then constants).
    let uses: Vec<&str> = [
        "and(",
        "andn(",
        "any(",
        "guard_fails(",
        "not(",
        "or(",
        "ALL",
        "NONE",
    ]
    .into_iter()
    .filter(|name| body.contains(name))
    .map(|name| name.trim_end_matches('('))
    .chain(reads_planes.then_some("planes"))
    .chain(["write_labels", "BATCH"])
    .collect();
    let mut uses = uses;
    uses.sort_by_key(|u| (u.starts_with(|c: char| c.is_uppercase()), *u));
    out.push_str(
        "/// What the modules that see `keys` do, `out[j]` for `keys[j]`: each\n\
         /// as [`decide`] decides, the keys taken `BATCH` at a time and\n\
         /// decided together, one bit of each key in every word (the runtime's\n\
         /// `sliced`). Panics unless `out` is as long as `keys`.\n\
         pub fn decide_many(keys: &[WindowKey], out: &mut [Label]) {\n",
    );
    let line = format!("    use lrc_runtime::sliced::{{{}}};", uses.join(", "));
    if line.len() <= 100 {
        let _ = writeln!(out, "{line}");
    } else {
        let _ = writeln!(
            out,
            "    use lrc_runtime::sliced::{{\n        {},\n    }};",
            uses.join(", ")
        );
    }
    out.push_str("    assert_eq!(keys.len(), out.len(), \"one label per key\");\n");
    if reads_planes {
        out.push_str(
            "    for (keys, out) in keys.chunks(BATCH).zip(out.chunks_mut(BATCH)) {\n\
             \x20       let p = planes(keys);\n",
        );
    } else {
        // No rule reads the key: every window gets the same label.
        out.push_str("    for out in out.chunks_mut(BATCH) {\n");
    }
    out.push_str(&body);
    out.push_str("    }\n}\n");
}

/// The C of `lrc_decide_many` and its helpers: batches of 64 windows, one
/// `uint64_t` per plane (a C compiler has no portable vectors), the same
/// network, the transpose, the guard's flood and the labels' way back
/// written out (shifts by constants only, 32-bit ones by a variable, so a
/// Cortex-M0 needs no library call).
pub(crate) fn c(out: &mut String, p: &Program) {
    let guarded = p.guarded();
    out.push_str(
        "\n// lrc_decide_many: the windows on their side, 64 at a time. p[b] bit j is\n\
         // bit b of window j: the transpose of the 64 x 64 bit matrix of the\n\
         // windows, in six rounds of block swaps.\n\
         static void lrc_planes(const uint64_t *windows, uint32_t count, uint64_t p[64])\n\
         {\n\
         \x20   uint64_t t;\n\
         \x20   uint32_t i;\n\
         \x20   for (i = 0u; i < 64u; ++i) {\n\
         \x20       p[i] = i < count ? windows[i] : UINT64_C(0);\n\
         \x20   }\n",
    );
    let masks = [
        (32, 0x0000_0000_ffff_ffffu64),
        (16, 0x0000_ffff_0000_ffff),
        (8, 0x00ff_00ff_00ff_00ff),
        (4, 0x0f0f_0f0f_0f0f_0f0f),
        (2, 0x3333_3333_3333_3333),
        (1, 0x5555_5555_5555_5555),
    ];
    for (w, mask) in masks {
        let _ = writeln!(
            out,
            "    for (i = 0u; i < 64u; ++i) {{\n\
             \x20       if ((i & {w}u) == 0u) {{\n\
             \x20           t = ((p[i] >> {w}) ^ p[i + {w}u]) & UINT64_C(0x{mask:016x});\n\
             \x20           p[i] ^= t << {w};\n\
             \x20           p[i + {w}u] ^= t;\n\
             \x20       }}\n\
             \x20   }}"
        );
    }
    out.push_str(
        "}\n\
         \n\
         // One label per window from the planes of the labels' numbers.\n\
         static void lrc_write_labels(const uint64_t bits[4], lrc_label *out, uint32_t count)\n\
         {\n\
         \x20   uint32_t i, j, n, word[4];\n\
         \x20   for (i = 0u; i < count; ++i) {\n\
         \x20       n = 0u;\n\
         \x20       for (j = 0u; j < 4u; ++j) {\n\
         \x20           word[j] = i < 32u ? (uint32_t)bits[j] : (uint32_t)(bits[j] >> 32);\n\
         \x20           n |= ((word[j] >> (i & 31u)) & 1u) << j;\n\
         \x20       }\n\
         \x20       out[i] = (lrc_label)n;\n\
         \x20   }\n\
         }\n",
    );
    if guarded {
        // Bit 0: a north neighbour (r > 0), 1 south (r < 4), 2 west
        // (c > 0), 3 east (c < 4), for cells k = 5c + r.
        let sides: Vec<String> = (0..25)
            .map(|k| {
                let (c, r) = (k / 5, k % 5);
                let bits = u8::from(r > 0)
                    | u8::from(r < 4) << 1
                    | u8::from(c > 0) << 2
                    | u8::from(c < 4) << 3;
                format!("{bits}u")
            })
            .collect();
        let sides = format!(
            "    {},\n    {},",
            sides[..13].join(", "),
            sides[13..].join(", ")
        );
        out.push_str(
            &"\n\
             // Which neighbours cell k = 5c + r has inside the window: bit 0 north\n\
             // (r > 0), 1 south (r < 4), 2 west (c > 0), 3 east (c < 4). A table, since\n\
             // a Cortex-M0 divides by a library call.\n\
             static const uint8_t lrc_sides[25] = {\n\
             SIDES\n\
             };\n\
             \n\
             // Cell k and its neighbours inside the window, of reach.\n\
             static uint64_t lrc_spread(const uint64_t reach[25], int k)\n\
             {\n\
             \x20   uint64_t x = reach[k];\n\
             \x20   if ((lrc_sides[k] & 1u) != 0u) {\n\
             \x20       x |= reach[k - 1];\n\
             \x20   }\n\
             \x20   if ((lrc_sides[k] & 2u) != 0u) {\n\
             \x20       x |= reach[k + 1];\n\
             \x20   }\n\
             \x20   if ((lrc_sides[k] & 4u) != 0u) {\n\
             \x20       x |= reach[k - 5];\n\
             \x20   }\n\
             \x20   if ((lrc_sides[k] & 8u) != 0u) {\n\
             \x20       x |= reach[k + 5];\n\
             \x20   }\n\
             \x20   return x;\n\
             }\n\
             \n\
             // The windows of need whose move the guard refuses: a flood from one\n\
             // edge neighbour (the first of W, N, S, E that is a module) through the\n\
             // other modules, swept forwards and backwards until no window of need\n\
             // grows or every one has joined its edge neighbours.\n\
             static uint64_t lrc_guard_fails(const uint64_t p[64], uint64_t need)\n\
             {\n\
             \x20   static const int edge[4] = {7, 11, 13, 17};\n\
             \x20   uint64_t others[25], reach[25], seeded = UINT64_C(0), grew, next, joined;\n\
             \x20   int k;\n\
             \x20   for (k = 0; k < 25; ++k) {\n\
             \x20       others[k] = k == 12 ? UINT64_C(0) : p[2 * k];\n\
             \x20   }\n\
             \x20   // The seeds, and nothing elsewhere (each cell written once, so that\n\
             \x20   // no compiler makes the loop a call of memset).\n\
             \x20   for (k = 0; k < 25; ++k) {\n\
             \x20       if (k == 7 || k == 11 || k == 13 || k == 17) {\n\
             \x20           reach[k] = others[k] & ~seeded;\n\
             \x20           seeded |= others[k];\n\
             \x20       } else {\n\
             \x20           reach[k] = others[k] & ~others[k];\n\
             \x20       }\n\
             \x20   }\n\
             \x20   for (;;) {\n\
             \x20       for (k = 0; k < 25; ++k) {\n\
             \x20           reach[k] = lrc_spread(reach, k) & others[k];\n\
             \x20       }\n\
             \x20       grew = UINT64_C(0);\n\
             \x20       for (k = 24; k >= 0; --k) {\n\
             \x20           next = lrc_spread(reach, k) & others[k];\n\
             \x20           grew |= next & ~reach[k];\n\
             \x20           reach[k] = next;\n\
             \x20       }\n\
             \x20       joined = ~UINT64_C(0);\n\
             \x20       for (k = 0; k < 4; ++k) {\n\
             \x20           joined &= reach[edge[k]] | ~others[edge[k]];\n\
             \x20       }\n\
             \x20       if ((need & ~(joined | ~grew)) == UINT64_C(0)) {\n\
             \x20           return need & ~joined;\n\
             \x20       }\n\
             \x20   }\n\
             }\n"
            .replace("SIDES", &sides),
        );
    }
    let operand = |o: Operand| match o {
        Operand::Bit(b, true) => format!("p[{b}]"),
        Operand::Bit(b, false) => format!("~p[{b}]"),
        Operand::And(i) => format!("t{i}"),
        Operand::All => "~UINT64_C(0)".to_string(),
    };
    let mut body = String::new();
    for (i, &(a, b)) in p.ands.iter().enumerate() {
        let _ = writeln!(
            body,
            "        const uint64_t t{i} = {} & {};",
            operand(a),
            operand(b)
        );
    }
    let last = p.runs.len().saturating_sub(1);
    for (r, run) in p.runs.iter().enumerate() {
        let _ = writeln!(body, "        // The run of {}.", run.label);
        let all: Vec<Operand> = run.proved.iter().chain(&run.unproved).copied().collect();
        let or_of = |name: &str, ops: &[Operand]| {
            let terms: Vec<String> = ops.iter().map(|&o| operand(o)).collect();
            format!("        {name} = {};\n", terms.join("\n            | "))
        };
        body.push_str(&or_of("run", &all));
        body.push_str(if r == 0 {
            "        hit = run;\n"
        } else {
            "        hit = run & undecided;\n"
        });
        if r != last {
            body.push_str(if r == 0 {
                "        undecided = ~run;\n"
            } else {
                "        undecided &= ~run;\n"
            });
        }
        let n = run.label.index();
        for j in 0..4 {
            if n >> j & 1 != 0 {
                let _ = writeln!(body, "        bits[{j}] |= hit;");
            }
        }
        if guarded && run.label != Label::Stay && !run.unproved.is_empty() {
            if run.proved.is_empty() {
                body.push_str("        need |= hit;\n");
            } else {
                body.push_str(&or_of("proved", &run.proved));
                body.push_str("        need |= hit & ~proved;\n");
            }
        }
    }
    if guarded {
        body.push_str(
            "        if (need != UINT64_C(0)) {\n\
             \x20           stay = lrc_guard_fails(p, need);\n\
             \x20           for (j = 0u; j < 4u; ++j) {\n\
             \x20               bits[j] &= ~stay;\n\
             \x20           }\n\
             \x20       }\n",
        );
    }
    let proved = p.runs.iter().any(|r| {
        guarded && r.label != Label::Stay && !r.unproved.is_empty() && !r.proved.is_empty()
    });
    out.push_str(
        "\n\
         // What the modules that see windows[0..count) do, out[j] for windows[j]:\n\
         // each as lrc_decide decides, 64 windows at a time, one bit of each in\n\
         // every word.\n\
         void lrc_decide_many(const uint64_t *windows, lrc_label *out, uint32_t count)\n\
         {\n\
         \x20   uint64_t p[64], bits[4]",
    );
    let mut vars = Vec::new();
    if !p.runs.is_empty() {
        vars.push("run");
        vars.push("hit");
    }
    if p.runs.len() > 1 {
        vars.push("undecided");
    }
    if guarded {
        vars.extend(["need", "stay"]);
    }
    if proved {
        vars.push("proved");
    }
    for v in &vars {
        let _ = write!(out, ", {v}");
    }
    out.push_str(";\n    uint32_t n");
    if guarded {
        out.push_str(", j");
    }
    out.push_str(
        ";\n\
         \x20   while (count > 0u) {\n\
         \x20       n = count < 64u ? count : 64u;\n\
         \x20       lrc_planes(windows, n, p);\n\
         \x20       bits[0] = bits[1] = bits[2] = bits[3] = UINT64_C(0);\n",
    );
    if guarded {
        out.push_str("        need = UINT64_C(0);\n");
    }
    // The network's constants are declared in a block of their own.
    out.push_str("        {\n");
    for line in body.lines() {
        let _ = writeln!(out, "    {line}");
    }
    out.push_str(
        "        }\n\
         \x20       lrc_write_labels(bits, out, n);\n\
         \x20       windows += n;\n\
         \x20       out += n;\n\
         \x20       count -= n;\n\
         \x20   }\n\
         }\n",
    );
}
