//! Generated C: a rule table as a C99 source file and its header
//! (`lrc emit --c`, `lrc compile --c-file`), for module firmware written
//! in C.
//!
//! The header declares `lrc_label lrc_decide(uint64_t window)`: the window
//! key of `MODEL.md` in, a label out as `MODEL.md`'s number (`LRC_STAY` 0,
//! `LRC_N` 1, … `LRC_NW` 8, clockwise from north). The source decides by
//! the rules in table order (first match wins, no match STAY) and, for a
//! guarded table, passes the move of a rule whose pattern does not prove
//! it safe through the guard of the runtime (`lrc_runtime::guard`): a
//! flood fill over the window's 25 module bits, the same criterion written
//! in C, so `lrc_decide(key)` is `table.controller().decide(key)` for every
//! valid key (bits 50..63 are ignored). An unguarded table (`meta
//! unguarded`), and one whose patterns prove every move, gets no guard.
//!
//! What firmware may rely on: C99, only `<stdint.h>`, no allocation, no
//! global state (the lookup's tables are `static const`), no library call,
//! 32-bit arithmetic in the guard and the lookup (a Cortex-M0 has no
//! 64-bit shifts by a variable, nor a 64-bit multiply), and
//! nothing that needs `int` wider than 16 bits. It compiles without a
//! warning under `-std=c99 -Wall -Wextra -Werror -pedantic`
//! (`tests/emit_c.rs` compiles it, and checks its decisions against the
//! interpreter).
//!
//! Four shapes ([`CShape`]); besides the three below, the automaton of
//! [`super::automaton`] as `static const` tables, one per layer, one load
//! per 8-bit chunk and no branch (the guard folded into its answers), for a
//! table whose diagram fits [`super::automaton::MAX_STATES`]. The chain (default), one `if` per rule in
//! table order, small for a few dozen rules; the packed byte string, a
//! byte per tested cell read by one loop, the smallest for many rules (what
//! a Cortex-M0 with little flash takes: `.ci/run` reports
//! `rules/demos.lr`'s against 2 KB) and the slowest; and the lookup, the rules as bit sets
//! in `const` tables, one table per 8-bit chunk of the key a rule
//! constrains, ANDed, the first match found by a de Bruijn multiply (the
//! layout of `lrc_runtime::lookup`, on 32-bit words): a fixed number of
//! loads and no branch on the rules, the fastest shape, and 1 KB per chunk
//! for up to 32 rules. A prefix ([`CSettings`], `lrc emit --c
//! --prefix NAME`) renames every name the files define (`NAME_decide`,
//! `NAME_label`, `NAME_STAY`, the include guard), so two tables link into
//! one firmware.
//!
//! A key design decision is that the text is pure printable ASCII: the
//! table's own text (comments, name, meta values, the origin path) goes
//! into `//` comments through [`comment_text`], which writes every other
//! character as `<U+XXXX>` and breaks up what C would read even inside a
//! comment (a backslash that splices lines, the trigraph `??/`, `*/` and
//! `/*`), so no table or path can end a comment, hide code behind a bidi
//! control or depend on the compiler's source character set. The name in
//! `LRC_RULES_NAME` is a string literal through [`string_literal`]
//! (octal escapes for its UTF-8 bytes).

use std::fmt::Write;
use std::path::{Path, PathBuf};

use crate::diag::{Error, Result};
use crate::rules::{print, Table};
use crate::runtime::Label;

/// The generated pair of files.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CCode {
    /// The header (`rules.h`): the label type, its values, `lrc_decide`.
    pub header: String,
    /// The source (`rules.c`), which includes the header by its name.
    pub source: String,
}

/// The shape of the generated `lrc_decide` (module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum CShape {
    /// One test per rule, in table order: the smallest code.
    #[default]
    Chain,
    /// Bit sets of rules from one `const` table per 8-bit chunk of the key:
    /// the fastest, and larger.
    Lookup,
    /// The rules as one `const` byte string read by a loop, a byte per
    /// tested cell: the smallest, and the slowest.
    Packed,
    /// A layered decision diagram over 8-bit chunks of the key, one
    /// `const` table per layer ([`super::automaton`]): one load per chunk
    /// and no branch, for the tables whose diagram is small.
    Automaton,
    /// The lookup's `lrc_decide`, and `lrc_decide_many`: batches of 64
    /// windows decided together, bit-sliced ([`super::sliced`]).
    Sliced,
}

/// How to generate C: the shape and the prefix of the names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CSettings {
    shape: CShape,
    prefix: String,
}

impl Default for CSettings {
    fn default() -> Self {
        CSettings {
            shape: CShape::Chain,
            prefix: "lrc".to_string(),
        }
    }
}

impl CSettings {
    /// Default: the chain, names prefixed `lrc` (`lrc_decide`).
    pub fn builder() -> CSettingsBuilder {
        CSettingsBuilder(CSettings::default())
    }

    pub fn shape(&self) -> CShape {
        self.shape
    }

    pub fn prefix(&self) -> &str {
        &self.prefix
    }
}

/// Builds [`CSettings`]; [`CSettingsBuilder::build`] checks them.
#[derive(Clone, Debug)]
pub struct CSettingsBuilder(CSettings);

/// The longest prefix: the external name `PREFIX_decide` stays within the
/// 31 significant characters C99 promises for external names (internal
/// ones get 63, `PREFIX_proves_connected` included).
pub const MAX_PREFIX: usize = 24;

impl CSettingsBuilder {
    /// Default [`CShape::Chain`].
    pub fn shape(mut self, shape: CShape) -> Self {
        self.0.shape = shape;
        self
    }

    /// The prefix of every name the files define: `PREFIX_decide`,
    /// `PREFIX_label`, and upper-cased `PREFIX_STAY`, `PREFIX_RULES_NAME`,
    /// `PREFIX_RULES_H`. Default `lrc`. An ASCII letter, then letters,
    /// digits and `_`, at most [`MAX_PREFIX`] characters.
    pub fn prefix(mut self, prefix: impl Into<String>) -> Self {
        self.0.prefix = prefix.into();
        self
    }

    pub fn build(self) -> Result<CSettings> {
        let p = &self.0.prefix;
        let identifier = p.starts_with(|c: char| c.is_ascii_alphabetic())
            && p.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !identifier || p.len() > MAX_PREFIX {
            return Err(Error::usage(format!(
                "the C prefix {p:?} is not a name: use an ASCII letter, then letters, digits and `_`, at most {MAX_PREFIX} characters"
            )));
        }
        Ok(self.0)
    }
}

/// The names a prefix gives: `lower` for functions and types, `upper` for
/// macros.
struct Names {
    lower: String,
    upper: String,
}

impl Names {
    fn of(settings: &CSettings) -> Names {
        Names {
            lower: settings.prefix.clone(),
            upper: settings.prefix.to_ascii_uppercase(),
        }
    }

    /// `text` with `lrc_` and `LRC_` replaced by the prefix (the fixed texts
    /// below are written with the default names), but for the lines that
    /// begin with [`RAW`]: they hold the table's own text (names, comments,
    /// paths), which is kept as it is, the marker dropped.
    fn apply(&self, text: &str) -> String {
        let mut out = String::with_capacity(text.len());
        for line in text.split_inclusive('\n') {
            match line.strip_prefix(RAW) {
                Some(raw) => out.push_str(raw),
                None => out.push_str(
                    &line
                        .replace("lrc_", &format!("{}_", self.lower))
                        .replace("LRC_", &format!("{}_", self.upper)),
                ),
            }
        }
        out
    }
}

/// The mark of a line that carries the table's own text (see
/// [`Names::apply`]); never in the output, since [`comment_text`] and
/// [`string_literal`] write every control character escaped.
const RAW: char = '\u{0}';

impl Names {
    /// A line naming the table, with its macro's name already prefixed.
    fn name_define(&self, table: &Table) -> String {
        format!(
            "{RAW}#define {}_RULES_NAME {}\n",
            self.upper,
            string_literal(&table.header().name)
        )
    }
}

/// Where the header of the C file `path` goes (`rules.c` → `rules.h`), and
/// the name the source includes it by. A usage error when `path` does not
/// end in `.c` or its file name is not one `#include "…"` carries
/// portably (ASCII letters, digits, `_`, `-`, `.`).
pub fn header_path(path: &Path) -> Result<(PathBuf, String)> {
    let shown = path.display();
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| Error::usage(format!("the C file {shown} has no file name")))?;
    let Some(stem) = name.strip_suffix(".c").filter(|s| !s.is_empty()) else {
        return Err(Error::usage(format!(
            "the C file {shown} must be named NAME.c (its header is written beside it as NAME.h)"
        )));
    };
    let portable = stem
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if !portable || !stem.starts_with(|c: char| c.is_ascii_alphanumeric()) {
        return Err(Error::usage(format!(
            "the C file's name {:?} is not one `#include` carries portably: use ASCII letters, digits, `_`, `-` and `.`, starting with a letter or digit",
            name
        )));
    }
    let header = format!("{stem}.h");
    Ok((path.with_file_name(&header), header))
}

/// The C of `table`, read from `origin` (the path as the user named it,
/// shown in a comment); the source includes the header as `header_name`
/// (see [`header_path`]).
pub fn generate(table: &Table, origin: &str, header_name: &str) -> CCode {
    generate_with(table, origin, header_name, &CSettings::default())
        .expect("the chain fits every table")
}

/// [`generate`] in the shape and with the prefix of `settings`. A usage
/// error only for [`CShape::Automaton`], when the table's automaton passes
/// [`super::automaton::MAX_STATES`].
pub fn generate_with(
    table: &Table,
    origin: &str,
    header_name: &str,
    settings: &CSettings,
) -> Result<CCode> {
    let diagram = match settings.shape {
        CShape::Automaton => Some(
            super::automaton::automaton(table)
                .map_err(|e| Error::usage(format!("{e}; use --shape lookup")))?,
        ),
        _ => None,
    };
    let names = Names::of(settings);
    Ok(CCode {
        header: names.apply(&header(
            table,
            origin,
            &names,
            settings.shape == CShape::Sliced,
        )),
        source: names.apply(&source(
            table,
            origin,
            header_name,
            settings.shape,
            diagram.as_ref(),
        )),
    })
}

/// The first lines of both files.
fn banner(out: &mut String, origin: &str, what: &str) {
    let _ = writeln!(
        out,
        "// {what}, generated by lrc {} from",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(out, "{RAW}// {}", comment_text(origin));
    out.push_str("// Do not edit: change the .lr file and generate again.\n");
}

fn header(table: &Table, origin: &str, names: &Names, batch: bool) -> String {
    let mut out = String::new();
    banner(&mut out, origin, "The rule table as C99");
    let guarded = table.header().guarded();
    out.push_str(
        "//\n\
         // lrc_decide(window): what a module that sees `window` does. The window\n\
         // is MODEL.md's key: cell k = 5c + r of the 5x5 view (column c west to\n\
         // east, row r north to south) owns bit 2k (a module) and bit 2k + 1 (an\n\
         // obstacle); bits 50..63 are ignored. The label is MODEL.md's number.\n",
    );
    if guarded {
        out.push_str(
            "// A move is returned only where the window proves that the other\n\
             // modules stay connected (the guard); elsewhere the answer is STAY.\n",
        );
    } else {
        out.push_str(
            "// The table is unguarded (meta unguarded): a move may disconnect the\n\
             // robot.\n",
        );
    }
    out.push_str(
        "\n\
         #ifndef LRC_RULES_H\n\
         #define LRC_RULES_H\n\
         \n\
         #include <stdint.h>\n\
         \n\
         // A decision: STAY or one of the eight directions, clockwise from north.\n\
         typedef uint8_t lrc_label;\n\
         \n",
    );
    for label in Label::ALL {
        let _ = writeln!(
            out,
            "#define LRC_{} ((lrc_label){})",
            label.name(),
            label.index()
        );
    }
    out.push_str("\n// The table's name (UTF-8).\n");
    out.push_str(&names.name_define(table));
    let _ = writeln!(
        out,
        "// 1 when lrc_decide guards its moves, 0 for an unguarded table.\n#define LRC_RULES_GUARDED {}",
        u8::from(guarded)
    );
    out.push_str("\nlrc_label lrc_decide(uint64_t window);\n");
    if batch {
        out.push_str(
            "\n\
             // out[j] = lrc_decide(windows[j]) for j < count, the windows decided 64 at\n\
             // a time, bit-sliced: for a host deciding for many modules.\n\
             void lrc_decide_many(const uint64_t *windows, lrc_label *out, uint32_t count);\n",
        );
    }
    out.push_str("\n#endif\n");
    out
}

fn source(
    table: &Table,
    origin: &str,
    header_name: &str,
    shape: CShape,
    diagram: Option<&super::automaton::Diagram>,
) -> String {
    let mut out = String::new();
    banner(&mut out, origin, "The rule table as C99");
    out.push_str("//\n");
    // The table's own text, comments, header and pictures, line by line:
    // the generated file reads like the file it came from.
    for line in print(table).lines() {
        if line.is_empty() {
            out.push_str("//\n");
        } else {
            let _ = writeln!(out, "{RAW}// {}", comment_text(line));
        }
    }
    out.push('\n');
    // The header name was checked by `header_path`; a caller that did not
    // check it still gets a file that cannot break out of the directive.
    let _ = writeln!(out, "{RAW}#include {}", string_literal(header_name));
    out.push('\n');
    let needs_guard = super::needs_guard(table);
    // The automaton folds the guard into its answers unless it keeps it
    // as a flag on them.
    let calls_guard = match diagram {
        Some(d) => d.flagged(),
        None => needs_guard.iter().any(|&g| g),
    };
    if calls_guard {
        out.push_str(&guard_source());
        out.push('\n');
    }
    let guarded = table.header().guarded();
    out.push_str(
        "// What a module that sees `window` does: the action of the first rule\n\
         // whose pattern matches, STAY when none does",
    );
    if guarded {
        out.push_str(
            ", and STAY for a move the\n\
             // window cannot prove keeps the robot connected (the guard, called for\n\
             // the rules whose pattern does not prove it).\n",
        );
    } else {
        out.push_str(".\n// The table is unguarded: a move may disconnect the robot.\n");
    }
    match shape {
        CShape::Chain => {
            out.push_str("lrc_label lrc_decide(uint64_t window)\n{\n");
            chain(&mut out, table, &needs_guard);
            out.push_str("}\n");
        }
        CShape::Lookup => lookup(&mut out, table, &needs_guard),
        CShape::Sliced => {
            lookup(&mut out, table, &needs_guard);
            super::sliced::c(&mut out, &super::sliced::program(table));
        }
        CShape::Packed => packed(&mut out, table, &needs_guard),
        CShape::Automaton => automaton(&mut out, diagram.expect("built for the shape")),
    }
    out
}

/// The automaton's tables, one `static const` array per layer, and
/// `lrc_decide`: one load per chunk, each indexed by the state the one
/// before gave and the chunk's byte.
fn automaton(out: &mut String, d: &super::automaton::Diagram) {
    let flagged = d.flagged();
    let Some(last) = d.layers.len().checked_sub(1) else {
        let n = d.constant & 0x7f;
        let label = Label::from_index(n as u8)
            .expect("answers are labels")
            .name();
        if flagged {
            let _ = writeln!(
                out,
                "lrc_label lrc_decide(uint64_t window)\n{{\n    return lrc_guarded(window, LRC_{label});\n}}"
            );
        } else {
            let _ = writeln!(
                out,
                "lrc_label lrc_decide(uint64_t window)\n{{\n    (void)window;\n    return LRC_{label};\n}}"
            );
        }
        return;
    };
    let widths = d.widths();
    for (k, (layer, &shift)) in d.layers.iter().zip(&d.shifts).enumerate() {
        let is_last = k == last;
        let kind = match d.entry_bytes(k) {
            1 => "uint8_t",
            2 => "uint16_t",
            _ => "uint32_t",
        };
        let what = if is_last && flagged {
            "the answer: the label, plus 128 for a move that must pass the guard"
        } else if is_last {
            "the answer, a label"
        } else {
            "the first entry of the next layer's state"
        };
        let _ = writeln!(
            out,
            "// Layer {k}: {} state(s) of 256 entries, one per value of the window's\n\
             // bits {shift}..{}; {what}.",
            widths[k],
            shift + 7
        );
        let name = if is_last {
            "lrc_answers".to_string()
        } else {
            format!("lrc_layer{k}")
        };
        let _ = writeln!(out, "static const {kind} {name}[{}] = {{", layer.len());
        for row in layer.chunks(12) {
            let cells: Vec<String> = row
                .iter()
                .map(|&v| {
                    if is_last {
                        format!("{v}u")
                    } else {
                        format!("{}u", 256 * v)
                    }
                })
                .collect();
            let _ = writeln!(out, "    {},", cells.join(", "));
        }
        out.push_str("};\n\n");
    }
    out.push_str("lrc_label lrc_decide(uint64_t window)\n{\n");
    for (k, &shift) in d.shifts.iter().enumerate() {
        let byte = format!("((uint32_t)(window >> {shift}) & 0xffu)");
        let index = if k == 0 {
            byte
        } else {
            format!("row | {byte}")
        };
        if k == last && flagged {
            let _ = writeln!(out, "    uint8_t answer = lrc_answers[{index}];");
        } else if k == last {
            let _ = writeln!(out, "    return lrc_answers[{index}];");
        } else if k == 0 {
            let _ = writeln!(out, "    uint32_t row = lrc_layer0[{index}];");
        } else {
            let _ = writeln!(out, "    row = lrc_layer{k}[{index}];");
        }
    }
    if flagged {
        out.push_str(
            "    if (answer >= 128u) {\n\
             \x20       return lrc_guarded(window, (lrc_label)(answer - 128u));\n\
             \x20   }\n\
             \x20   return answer;\n",
        );
    }
    out.push_str("}\n");
}

/// The body of the first-match function: one test per rule in table
/// order, up to the first rule that tests nothing (it always matches).
fn chain(out: &mut String, table: &Table, needs_guard: &[bool]) {
    let compiled = table.compile();
    let mut tested = false;
    for ((rule, c), &guard) in table.rules().iter().zip(compiled.iter()).zip(needs_guard) {
        let action = if guard {
            format!("lrc_guarded(window, LRC_{})", rule.action.name())
        } else {
            format!("LRC_{}", rule.action.name())
        };
        let _ = writeln!(out, "{RAW}    // {}", comment_text(&rule.name));
        if c.mask == 0 {
            if !tested && !guard {
                out.push_str("    (void)window;\n");
            }
            let _ = writeln!(out, "    return {action};");
            return;
        }
        tested = true;
        let _ = writeln!(
            out,
            "    if ((window & UINT64_C(0x{:013x})) == UINT64_C(0x{:013x})) {{\n        return {action};\n    }}",
            c.mask, c.value
        );
    }
    if !tested {
        out.push_str("    (void)window;\n");
    }
    out.push_str("    return LRC_STAY;\n");
}

/// The tests a byte of the packed shape can make on one cell, by the code in
/// its top three bits, each as `mask << 2 | value` over the cell's two bits
/// (bit 0 a module, bit 1 an obstacle): every (mask, value) with value
/// within a non-zero mask. `x`, `o`, `+`, `#` and `.` are the first five.
const PACKED_TESTS: [u8; 8] = [
    0b01_00, 0b01_01, 0b10_00, 0b10_10, 0b11_00, 0b11_01, 0b11_10, 0b11_11,
];

/// The first value of a packed byte's low five bits that is not a cell
/// (cells are 0..24): 25.. mark a rule's start.
const PACKED_FIRST_HEAD: u8 = 25;

/// A rule's first byte in the packed shape: its answer `a` (the label, plus
/// 9 when its move passes the guard; [`PACKED_END`] after the last rule) as
/// `25 + a / 8` in the low five bits and `a % 8` in the top three.
fn packed_head(answer: u8) -> u8 {
    debug_assert!(answer <= PACKED_END);
    (PACKED_FIRST_HEAD + answer / 8) | (answer % 8) << 5
}

/// The answer of the head after the last rule.
const PACKED_END: u8 = 18;

/// What a rule's answer adds to its label when its move passes the guard
/// (labels are 0..8).
const PACKED_GUARDED: u8 = 9;

/// The packed shape: the rules in table order as one byte string, each a
/// head byte (its answer) and a byte per tested cell (the cell's number in
/// the low five bits, the test's code in [`PACKED_TESTS`] in the top three),
/// read by one loop: about one byte per tested cell in all, the smallest
/// code for a table of many rules, at the price of reading every rule up
/// to the first that matches.
fn packed(out: &mut String, table: &Table, needs_guard: &[bool]) {
    let compiled = table.compile();
    let any_guard = needs_guard.iter().any(|&g| g);
    let mut bytes: Vec<(String, Vec<u8>)> = Vec::new();
    for ((rule, c), &guard) in table.rules().iter().zip(&compiled).zip(needs_guard) {
        let answer = c.action.index() + if guard { PACKED_GUARDED } else { 0 };
        let mut code = vec![packed_head(answer)];
        for cell in 0..25u8 {
            let mask = (c.mask >> (2 * cell)) & 3;
            if mask == 0 {
                continue;
            }
            let value = (c.value >> (2 * cell)) & 3;
            let test = PACKED_TESTS
                .iter()
                .position(|&t| u64::from(t) == mask << 2 | value)
                .expect("a value lies within its mask") as u8;
            code.push(cell | test << 5);
        }
        let last = c.mask == 0;
        let shown = format!(
            "{} -> {}{}",
            comment_text(&rule.name),
            c.action.name(),
            if guard { ", guarded" } else { "" }
        );
        bytes.push((shown, code));
        if last {
            // It matches every window: the rules after it are never read.
            break;
        }
    }
    let total = bytes.iter().map(|(_, b)| b.len()).sum::<usize>() + 1;
    let (head, end, guarded) = (PACKED_FIRST_HEAD, PACKED_END, PACKED_GUARDED);
    let _ = write!(
        out,
        "// The rules in table order, each a head byte, then a byte per cell it\n\
         // tests. A head's low five bits are {head} + a / 8 and its top three a % 8,\n\
         // for its answer a: the label, plus {guarded} when its move passes the guard\n\
         // ({end} after the last rule). A cell byte's low five bits are the cell\n\
         // (0..24), its top three the test's code in lrc_cell_tests.\n",
    );
    let _ = writeln!(out, "static const uint8_t lrc_rules[{total}] = {{");
    for (name, code) in &bytes {
        let _ = writeln!(out, "{RAW}    // {name}");
        for row in code.chunks(12) {
            let cells: Vec<String> = row.iter().map(|b| format!("0x{b:02x}")).collect();
            let _ = writeln!(out, "    {},", cells.join(", "));
        }
    }
    let _ = writeln!(out, "    0x{:02x}\n}};\n", packed_head(PACKED_END));
    out.push_str(
        "// A cell test by its code: (mask << 2) | value over the cell's two bits\n\
         // (bit 0 a module, bit 1 an obstacle).\n",
    );
    let tests: Vec<String> = PACKED_TESTS.iter().map(|t| t.to_string()).collect();
    let _ = writeln!(
        out,
        "static const uint8_t lrc_cell_tests[8] = {{{}}};\n",
        tests.join(", ")
    );
    let _ = write!(
        out,
        "lrc_label lrc_decide(uint64_t window)\n\
         {{\n\
         \x20   // Two 32-bit halves: a Cortex-M0 shifts 64 bits by a library call.\n\
         \x20   uint32_t low = (uint32_t)window;\n\
         \x20   uint32_t high = (uint32_t)(window >> 32);\n\
         \x20   const uint8_t *at = lrc_rules;\n\
         \x20   uint32_t answer;\n\
         \x20   uint32_t matches;\n\
         \x20   uint32_t cell;\n\
         \x20   uint32_t test;\n\
         \x20   for (;;) {{\n\
         \x20       answer = ((((uint32_t)*at & 31u) - {head}u) << 3) | ((uint32_t)*at >> 5);\n\
         \x20       ++at;\n\
         \x20       if (answer == {end}u) {{\n\
         \x20           return LRC_STAY;\n\
         \x20       }}\n\
         \x20       matches = 1u;\n\
         \x20       while (((uint32_t)*at & 31u) < {head}u) {{\n\
         \x20           cell = (uint32_t)*at & 31u;\n\
         \x20           cell = (cell < 16u ? low >> (2u * cell) : high >> (2u * cell - 32u)) & 3u;\n\
         \x20           test = lrc_cell_tests[*at >> 5];\n\
         \x20           ++at;\n\
         \x20           if ((cell & (test >> 2)) != (test & 3u)) {{\n\
         \x20               // The rule fails: pass its other cells untested.\n\
         \x20               while (((uint32_t)*at & 31u) < {head}u) {{\n\
         \x20                   ++at;\n\
         \x20               }}\n\
         \x20               matches = 0u;\n\
         \x20           }}\n\
         \x20       }}\n\
         \x20       if (matches != 0u) {{\n",
    );
    if any_guard {
        let _ = write!(
            out,
            "            if (answer >= {guarded}u) {{\n\
             \x20               return lrc_guarded(window, (lrc_label)(answer - {guarded}u));\n\
             \x20           }}\n",
        );
    }
    out.push_str(
        "            return (lrc_label)answer;\n\
         \x20       }\n\
         \x20   }\n\
         }\n",
    );
}

/// The multiplier of the de Bruijn sequence B(2, 5): `(x * DE_BRUIJN) >> 27`
/// is distinct for each of the 32 one-bit words x, so it finds the lowest
/// set bit of a word portably (C99 has no count of trailing zeros).
const DE_BRUIJN: u32 = 0x077c_b531;

/// The body of the lookup shape: the chunk tables, the answers by de
/// Bruijn index, `lrc_decide`.
fn lookup(out: &mut String, table: &Table, needs_guard: &[bool]) {
    let compiled = table.compile();
    let words = compiled.len().div_ceil(32);
    let any_guard = needs_guard.iter().any(|&g| g);
    // As the runtime's lookup: with one word and its high bits free, the
    // words also carry the 3x3 block the guard reads first, and a last
    // rule that matches every window and says STAY.
    let carries = any_guard && words == 1 && compiled.len() <= C_BLOCK_SHIFT as usize;
    let sentinel = compiled.len() < 32 * words;
    let shifts: Vec<u32> = {
        let mut left = crate::runtime::lookup::covered_bits(&compiled, carries);
        let mut shifts = Vec::new();
        while left != 0 {
            let start = left.trailing_zeros();
            shifts.push(start);
            left &= !(0xff << start);
        }
        shifts
    };
    if compiled.is_empty() {
        out.push_str("lrc_label lrc_decide(uint64_t window)\n{\n    (void)window;\n    return LRC_STAY;\n}\n");
        return;
    }
    // admits[w][c][v]: bit i when rule 32w + i admits value v of chunk c.
    let mut admits = vec![vec![[0u32; 256]; shifts.len()]; words];
    let mut answers = vec![[0u8; 32]; words];
    for (i, (rule, &guard)) in compiled.iter().zip(needs_guard).enumerate() {
        let (w, bit) = (i / 32, i % 32);
        for (c, &shift) in shifts.iter().enumerate() {
            let (mask, value) = ((rule.mask >> shift) & 0xff, (rule.value >> shift) & 0xff);
            for v in 0..256u64 {
                if v & mask == value {
                    admits[w][c][v as usize] |= 1 << bit;
                }
            }
        }
        let slot = ((1u32 << bit).wrapping_mul(DE_BRUIJN) >> 27) as usize;
        answers[w][slot] = rule.action.index() | if guard { 0x80 } else { 0 };
    }
    for (c, &shift) in shifts.iter().enumerate() {
        for v in 0..256u32 {
            let entry = &mut admits[words - 1][c][v as usize];
            if sentinel {
                // The STAY rule, bit 31: its answer is 0, STAY, already.
                *entry |= 1 << 31;
            }
            if carries {
                // Bit 22 + j: the robot bit of the block's cell j where
                // the chunk covers it, else one.
                for (j, &cell) in crate::runtime::guard::BLOCK_CELLS.iter().enumerate() {
                    let at = 2 * cell as u32;
                    let covered = (shift..shift + 8).contains(&at);
                    if !covered || (v >> (at - shift)) & 1 != 0 {
                        *entry |= 1 << (C_BLOCK_SHIFT as usize + j);
                    }
                }
            }
        }
    }
    out.push_str("// The rules in table order, bit i of word w being rule 32w + i:\n");
    for (i, rule) in table.rules().iter().enumerate() {
        let _ = writeln!(
            out,
            "{RAW}//   word {}, bit {:2}: {}",
            i / 32,
            i % 32,
            comment_text(&rule.name)
        );
    }
    if sentinel {
        let _ = writeln!(
            out,
            "//   word {}, bit 31: every window, STAY (after the table's rules)",
            words - 1
        );
    }
    if carries {
        let _ = writeln!(
            out,
            "// Bits {}..{} of word 0: the 3x3 block around the centre, for the guard.",
            C_BLOCK_SHIFT,
            C_BLOCK_SHIFT + 8
        );
    }
    out.push_str("// For each 8-bit chunk of the window that a rule constrains (the window\n// shifted right by ");
    let shown: Vec<String> = shifts.iter().map(u32::to_string).collect();
    let _ = write!(out, "{}", shown.join(", "));
    out.push_str("), the rules\n// each of its 256 values admits.\n");
    let _ = writeln!(
        out,
        "static const uint32_t lrc_admits[{words}][{}][256] = {{",
        shifts.len().max(1)
    );
    for word in &admits {
        out.push_str("    {\n");
        if word.is_empty() {
            // No rule constrains a bit: a never-read row keeps the array valid C.
            out.push_str("        {0u}\n");
        }
        for chunk in word {
            out.push_str("        {\n");
            for row in chunk.chunks(8) {
                let cells: Vec<String> = row.iter().map(|x| format!("0x{x:08x}u")).collect();
                let _ = writeln!(out, "            {},", cells.join(", "));
            }
            out.push_str("        },\n");
        }
        out.push_str("    },\n");
    }
    out.push_str("};\n\n");
    out.push_str(
        "// The answer of the rule of each bit, at the bit's de Bruijn index: the\n\
         // label, plus 128 when its move passes the guard.\n",
    );
    let _ = writeln!(out, "static const uint8_t lrc_answers[{words}][32] = {{");
    for word in &answers {
        let cells: Vec<String> = word.iter().map(u8::to_string).collect();
        let _ = writeln!(out, "    {{{}}},", cells.join(", "));
    }
    out.push_str("};\n\n");
    out.push_str("lrc_label lrc_decide(uint64_t window)\n{\n");
    for (c, shift) in shifts.iter().enumerate() {
        let _ = writeln!(
            out,
            "    uint32_t chunk{c} = (uint32_t)(window >> {shift}) & 0xffu;"
        );
    }
    out.push_str("    uint32_t alive;\n    uint8_t answer;\n");
    if carries {
        out.push_str("    uint32_t rules;\n");
    }
    for w in 0..words {
        let mut present = if (w + 1) * 32 <= compiled.len() {
            u32::MAX
        } else {
            (1u32 << (compiled.len() - 32 * w)) - 1
        };
        if sentinel && w + 1 == words {
            present |= 1 << 31;
        }
        let terms: Vec<String> = (0..shifts.len())
            .map(|c| format!("lrc_admits[{w}][{c}][chunk{c}]"))
            .collect();
        if terms.is_empty() {
            let _ = writeln!(out, "    alive = UINT32_C(0x{present:08x});");
            out.push_str("    (void)window;\n");
        } else {
            let _ = writeln!(out, "    alive = {};", terms.join("\n        & "));
        }
        out.push_str("    if (alive != 0u) {\n");
        let bits = if carries {
            let _ = writeln!(
                out,
                "        rules = alive & UINT32_C(0x{:08x});",
                !(0x1ffu32 << C_BLOCK_SHIFT)
            );
            "rules"
        } else {
            "alive"
        };
        let _ = writeln!(
            out,
            "        answer = lrc_answers[{w}][(({bits} & (0u - {bits})) * UINT32_C(0x{DE_BRUIJN:08x})) >> 27];"
        );
        if carries {
            // One test: a guarded rule whose ring does not settle it.
            let _ = writeln!(
                out,
                "        if ((((uint32_t)answer >> 7) & (lrc_block_joins_at((alive >> {C_BLOCK_SHIFT}) & 0777u) ^ 1u)) != 0u) {{\n\
                 \x20           return lrc_guarded(window, (lrc_label)(answer & 127u));\n\
                 \x20       }}\n\
                 \x20       return (lrc_label)(answer & 127u);"
            );
        } else if any_guard {
            out.push_str(
                "        if (answer >= 128u) {\n\
                 \x20           return lrc_guarded(window, (lrc_label)(answer - 128u));\n\
                 \x20       }\n\
                 \x20       return answer;",
            );
            out.push('\n');
        } else {
            out.push_str("        return answer;\n");
        }
        out.push_str("    }\n");
    }
    out.push_str("    return LRC_STAY;\n}\n");
}

/// Where the C lookup's one word carries the 3x3 block: bits 22..30, below
/// the STAY rule's bit 31 (so at most 22 rules).
const C_BLOCK_SHIFT: u32 = 22;

/// `lrc_runtime::guard::proves_connected` in C, on 32-bit words, and the
/// same algorithm: the ring's table bit, else a flood six steps between
/// tests. The table is the runtime's (`guard::block_joins`), written out.
fn guard_source() -> String {
    let words: Vec<String> = (0..16u32)
        .map(|w| {
            let bits = (0..32u32)
                .filter(|&i| crate::runtime::guard::block_joins(32 * w + i))
                .fold(0u32, |acc, i| acc | 1 << i);
            format!("UINT32_C(0x{bits:08x})")
        })
        .collect();
    let rows: Vec<String> = words
        .chunks(4)
        .map(|row| format!("    {},", row.join(", ")))
        .collect();
    format!(
        "\
// The guard (lrc_runtime::guard): whether the window proves that the modules
// other than the centre stay one group when the centre leaves, i.e. its edge
// neighbours are joined by modules inside the window without the centre. Bit
// k of a 25-bit cell set is cell k = 5c + r.
#define LRC_CELLS UINT32_C(0x1ffffff)
#define LRC_ROW0 UINT32_C(0x0108421)
#define LRC_ROW4 UINT32_C(0x1084210)
#define LRC_CENTRE UINT32_C(0x0001000)
#define LRC_EDGE UINT32_C(0x0022880)

// Bit b: whether the ring of the 3x3 block b around the centre (bit 3c + r
// the cell of column c + 1 and row r + 1, bit 4 the centre, ignored) joins
// the centre's edge neighbours: at most one of them is a module, or one run
// of ring cells holds them all.
static const uint32_t lrc_block_joins[16] = {{
{}
}};

static uint32_t lrc_block_joins_at(uint32_t block)
{{
    return (lrc_block_joins[(block >> 5) & 15u] >> (block & 31u)) & 1u;
}}

// The even bits of x (the module bits of 16 cells), gathered low.
static uint32_t lrc_even_bits(uint32_t x)
{{
    x &= UINT32_C(0x55555555);
    x = (x | (x >> 1)) & UINT32_C(0x33333333);
    x = (x | (x >> 2)) & UINT32_C(0x0f0f0f0f);
    x = (x | (x >> 4)) & UINT32_C(0x00ff00ff);
    x = (x | (x >> 8)) & UINT32_C(0x0000ffff);
    return x;
}}

// The ring's table bit; else a flood from the lowest edge neighbour through
// the other modules, six steps between tests (a test per step would branch
// as often as windows differ), true when it reaches every edge neighbour.
static int lrc_proves_connected(uint64_t window)
{{
    uint32_t modules = lrc_even_bits((uint32_t)window)
        | (lrc_even_bits((uint32_t)(window >> 32)) << 16);
    uint32_t others = modules & LRC_CELLS & ~LRC_CENTRE;
    uint32_t edge = others & LRC_EDGE;
    uint32_t reach = edge & (0u - edge);
    uint32_t before;
    int step;
    if (lrc_block_joins_at(((others >> 6) & 07u) | ((others >> 8) & 070u)
            | ((others >> 10) & 0700u))) {{
        return 1;
    }}
    for (;;) {{
        before = reach;
        for (step = 0; step < 6; ++step) {{
            before = reach;
            // North is k - 1 and south k + 1 within a column; a shift
            // across a column's end is dropped.
            reach = (reach | ((reach >> 1) & ~LRC_ROW4)
                | ((reach << 1) & ~LRC_ROW0) | (reach >> 5) | (reach << 5))
                & others;
        }}
        if ((reach & edge) == edge) {{
            return 1;
        }}
        if (reach == before) {{
            return 0;
        }}
    }}
}}

// `label`, or STAY when the window cannot prove the move keeps the robot
// connected: the answer of a rule whose pattern does not prove it.
static lrc_label lrc_guarded(uint64_t window, lrc_label label)
{{
    return lrc_proves_connected(window) ? label : LRC_STAY;
}}
",
        rows.join("\n")
    )
}

/// `s` as text inside a C `//` comment: printable ASCII stays, but for a
/// backslash (a line splice before a line's end), the second `?` of `??`
/// (trigraphs: `??/` is a backslash), the `/` of `*/` and the `*` of `/*`;
/// those and every other character (controls, line breaks, bidi controls,
/// anything outside ASCII) become `<U+XXXX>`.
pub fn comment_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut prev = '\0';
    for c in s.chars() {
        let breaks = match c {
            '\\' => true,
            '?' => prev == '?',
            '/' => prev == '*',
            '*' => prev == '/',
            ' '..='~' => false,
            _ => true,
        };
        if breaks {
            let _ = write!(out, "<U+{:04X}>", u32::from(c));
            prev = '>';
        } else {
            out.push(c);
            prev = c;
        }
    }
    out
}

/// `s` as a C string literal: printable ASCII stays but `"`, `\` and `?`
/// (no trigraph can form), which are escaped; every other byte of its
/// UTF-8 is a three-digit octal escape (which no following digit extends).
pub fn string_literal(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for &b in s.as_bytes() {
        match b {
            b'"' | b'\\' | b'?' => {
                out.push('\\');
                out.push(char::from(b));
            }
            b' '..=b'~' => out.push(char::from(b)),
            _ => {
                let _ = write!(out, "\\{b:03o}");
            }
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_keep_plain_text_and_break_what_c_reads_in_a_comment() {
        assert_eq!(
            comment_text("rule swing -> NE  ? ? o"),
            "rule swing -> NE  ? ? o"
        );
        assert_eq!(comment_text("a\nb\rc\td"), "a<U+000A>b<U+000D>c<U+0009>d");
        assert_eq!(
            comment_text("end */ start /*"),
            "end *<U+002F> start /<U+002A>"
        );
        assert_eq!(comment_text("**//**"), "**<U+002F>/<U+002A>*");
        assert_eq!(comment_text("what??/"), "what?<U+003F>/");
        assert_eq!(comment_text("???"), "?<U+003F>?");
        assert_eq!(comment_text("splice\\"), "splice<U+005C>");
        assert_eq!(
            comment_text("\u{202E}evil\u{2066}\u{2069}"),
            "<U+202E>evil<U+2066><U+2069>"
        );
        assert_eq!(comment_text("5\u{d7}5 \u{1F916}"), "5<U+00D7>5 <U+1F916>");
        assert_eq!(
            comment_text("\u{7f}\u{85}\u{2028}"),
            "<U+007F><U+0085><U+2028>"
        );
        for s in ["a*/b", "??=", "x\\", "\u{202A}"] {
            let t = comment_text(s);
            assert!(t.bytes().all(|b| (b' '..=b'~').contains(&b)), "{t}");
            assert!(!t.contains("*/") && !t.contains("??") && !t.contains('\\'));
        }
    }

    #[test]
    fn strings_escape_quotes_backslashes_question_marks_and_bytes() {
        assert_eq!(string_literal("eastward"), "\"eastward\"");
        assert_eq!(string_literal("a\"b\\c"), "\"a\\\"b\\\\c\"");
        assert_eq!(string_literal("??/"), "\"\\?\\?/\"");
        assert_eq!(string_literal("\n1"), "\"\\0121\"");
        assert_eq!(string_literal("\u{202E}"), "\"\\342\\200\\256\"");
        assert_eq!(string_literal("*/"), "\"*/\"");
    }

    #[test]
    fn the_header_lies_beside_the_source() {
        let (path, name) = header_path(Path::new("out/rules.c")).unwrap();
        assert_eq!(path, Path::new("out/rules.h"));
        assert_eq!(name, "rules.h");
        assert_eq!(header_path(Path::new("a.b-c_1.c")).unwrap().1, "a.b-c_1.h");
        for bad in [
            "rules.rs",
            "rules",
            ".c",
            "x/.hidden.c",
            "a b.c",
            "a\"b.c",
            "a\nb.c",
            "\u{202E}.c",
        ] {
            let e = header_path(Path::new(bad)).unwrap_err();
            assert_eq!(e.exit_code(), 2, "{bad}");
        }
    }
}
