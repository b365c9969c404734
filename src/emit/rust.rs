//! Generated Rust: a rule table as a self-contained module of `match` code
//! that links against `lrc-runtime` alone (`lrc emit --rust`, `lrc-build`).
//!
//! The module exposes `pub fn decide(key: WindowKey) -> Label` and a unit
//! struct `Rules` implementing the runtime's `Controller`. Four shapes of
//! body exist, all exactly first match wins, no match STAY:
//! - [`Shape::Chain`] (the default): one `match` on the key with a guard
//!   per rule, `k if k & MASK == VALUE`, in table order.
//! - [`Shape::Tree`]: a decision tree of nested `match`es on
//!   the two bits of one cell at a time. Each node holds the rules that can
//!   still match, in table order; it tests a cell the first of them
//!   constrains (the one most of them constrain), drops in each arm the
//!   rules that cell refutes, and answers as soon as the first remaining
//!   rule has nothing left to test. Arms that keep the same rules are one
//!   arm. A node budget bounds the code: past it a node tests its
//!   remaining rules in order, like the chain.
//!
//! - [`Shape::Lookup`]: the rules as `CompiledRule`s and a `static`
//!   `lrc_runtime::lookup::Lookup` the compiler builds from them: one table
//!   load per 8-bit chunk of the key that a rule constrains, ANDed into the
//!   set of matching rules, the first of them its lowest bit. A fixed number
//!   of loads and no branch on the rules: the fastest one-window shape measured
//!   (`docs/guide/emit.md`), and the largest (a 2 KB table per chunk of up
//!   to 64 rules).
//!
//! - [`Shape::Automaton`]: the layered decision diagram of
//!   [`super::automaton`], its tables written out as `static` arrays: one
//!   load per 8-bit chunk of the key and no branch (the guard folded in).
//!   As fast as the lookup on the hand gaits; a usage error for a table
//!   whose diagram passes [`super::automaton::MAX_STATES`] (`rules/demos.lr`).
//!
//! - [`Shape::Sliced`]: the lookup's `decide`, and `decide_many`, which
//!   decides a batch of windows together, bit-sliced ([`super::sliced`]):
//!   the fastest per window for `rules/demos.lr` when a host decides for
//!   many modules at once.
//!
//! A depth limit (`max_depth`) makes the tree test at most that many cells
//! before a chain of the rules left.
//!
//! The chain is the default because `cargo bench -p lrc-example-controller`
//! measured it fastest for `rules/eastward.lr` (1.5× the tree on the
//! decisions its episodes make, 2.9× on uniform random keys, where the
//! tree's branches mispredict) and on uniform keys for `rules/demos.lr`, and
//! it is the smallest (1.6 KB against 52 KB for the tree of
//! `rules/demos.lr`); on the decisions the 60 rules of `rules/demos.lr`
//! make, a tree at most 3 deep is fastest (1.9× the chain).
//!
//! A key design decision is that the text is laid out exactly as rustfmt
//! lays it out (a test runs rustfmt on it), carries the table's provenance,
//! each rule's comment and picture, and names the deciding rule at every
//! answer, so the generated file reads like the `.lr` file it came from and
//! the same table always gives the same bytes. Which shape is faster is
//! measured by the example controller's benchmark (README, "Linking rules
//! into a controller").

use std::fmt::Write;

use super::needs_guard;
use crate::diag::{Error, Result};
use crate::rules::{print, Table};
use crate::runtime::{Label, CENTRE, SIDE};

/// The shape of the generated `decide`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Shape {
    /// Nested `match`es on one cell at a time (module doc).
    Tree,
    /// One `match` with a guard per rule, in table order (module doc).
    #[default]
    Chain,
    /// Chunk tables of rule sets, `lrc_runtime::lookup` (module doc).
    Lookup,
    /// A layered decision diagram over 8-bit chunks of the key, its
    /// tables written out as data ([`super::automaton`], module doc).
    Automaton,
    /// The lookup's `decide`, and `decide_many`: batches of windows
    /// decided together, bit-sliced ([`super::sliced`], module doc).
    Sliced,
}

/// How to generate: the shape and, for trees, the node budget.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RustSettings {
    shape: Shape,
    max_nodes: usize,
    max_depth: usize,
}

impl Default for RustSettings {
    fn default() -> Self {
        RustSettings {
            shape: Shape::Chain,
            max_nodes: 4096,
            max_depth: usize::MAX,
        }
    }
}

impl RustSettings {
    /// Default: the chain; a tree would have at most 4096 matches.
    pub fn builder() -> RustSettingsBuilder {
        RustSettingsBuilder(RustSettings::default())
    }

    pub fn shape(&self) -> Shape {
        self.shape
    }

    pub fn max_nodes(&self) -> usize {
        self.max_nodes
    }

    pub fn max_depth(&self) -> usize {
        self.max_depth
    }
}

/// Builds [`RustSettings`]; [`RustSettingsBuilder::build`] checks them.
#[derive(Clone, Debug)]
pub struct RustSettingsBuilder(RustSettings);

impl RustSettingsBuilder {
    /// Default [`Shape::Chain`].
    pub fn shape(mut self, shape: Shape) -> Self {
        self.0.shape = shape;
        self
    }

    /// The most `match`es a tree may have before its remaining nodes test
    /// their rules in order. Default 4096; at least 1.
    pub fn max_nodes(mut self, max_nodes: usize) -> Self {
        self.0.max_nodes = max_nodes;
        self
    }

    /// The most cells a tree tests on the way to a node before the node
    /// tests its remaining rules in order. Default no limit; at least 1.
    pub fn max_depth(mut self, max_depth: usize) -> Self {
        self.0.max_depth = max_depth;
        self
    }

    pub fn build(self) -> Result<RustSettings> {
        if self.0.max_depth == 0 {
            return Err(Error::usage("a decision tree needs a depth of at least 1"));
        }
        if self.0.max_nodes == 0 {
            return Err(Error::usage(
                "a decision tree needs a node budget of at least 1",
            ));
        }
        Ok(self.0)
    }
}

/// The Rust module of `table`, read from `origin` (the path as the user
/// named it, shown in the provenance comment). A usage error only for
/// [`Shape::Automaton`], when the table's automaton passes
/// [`super::automaton::MAX_STATES`].
pub fn generate(table: &Table, origin: &str, settings: &RustSettings) -> Result<String> {
    if settings.shape == Shape::Automaton {
        let diagram = super::automaton::automaton(table)
            .map_err(|e| Error::usage(format!("{e}; use --shape lookup")))?;
        let mut out = String::new();
        preamble(&mut out, table, origin, settings);
        automaton(&mut out, table, &diagram);
        return Ok(out);
    }
    let mut out = String::new();
    preamble(&mut out, table, origin, settings);
    let rules: Vec<Candidate> = table
        .compile()
        .iter()
        .enumerate()
        .map(|(rule, c)| Candidate {
            rule,
            mask: c.mask,
            value: c.value,
        })
        .collect();
    let names: Vec<&str> = table.rules().iter().map(|r| r.name.as_str()).collect();
    let actions: Vec<Label> = table.rules().iter().map(|r| r.action).collect();
    let body = match settings.shape {
        Shape::Lookup => {
            lookup(&mut out, table);
            return Ok(out);
        }
        Shape::Sliced => {
            lookup(&mut out, table);
            out.push('\n');
            super::sliced::rust(&mut out, &super::sliced::program(table));
            return Ok(out);
        }
        Shape::Automaton => unreachable!("generated above"),
        Shape::Chain => Node::Chain(rules),
        Shape::Tree => {
            let mut budget = settings.max_nodes;
            build(rules, &mut budget, settings.max_depth)
        }
    };
    let uses_bits = body.has_split();
    // A guarded table guards only the rules whose pattern does not prove
    // their move safe (`Table::self_guarded`): elsewhere the guard could
    // never change the answer, so it costs nothing there.
    let guarded = needs_guard(table);
    let uses_guard = guarded
        .iter()
        .zip(&actions)
        .any(|(&g, &a)| g && a != Label::Stay);
    let key = if body.reads_key() || uses_guard {
        "key"
    } else {
        "_key"
    };
    if uses_bits {
        let _ = writeln!(out, "use lrc_runtime::bits;");
    }
    if uses_guard {
        let _ = writeln!(out, "use lrc_runtime::guard;");
    }
    let _ = writeln!(out, "use lrc_runtime::{{Controller, Label, WindowKey}};");
    out.push('\n');
    controller_impl(&mut out);
    decide_doc(&mut out, table);
    let _ = writeln!(out, "pub fn decide({key}: WindowKey) -> Label {{");
    // `decide`, then each deferred subtree as a function, in the order
    // they are called (numbered from 1), until none is left.
    let mut pending = vec![body];
    let mut written = 0;
    let mut next_id = 1;
    while written < pending.len() {
        let node = pending[written].clone();
        if written > 0 {
            out.push_str(
                "\n/// The rest of the tree below the tests on the way here: the rules\n\
                 /// that can still match, in table order.\n",
            );
            let _ = writeln!(out, "fn subtree_{written}(key: WindowKey) -> Label {{");
        }
        let emitter = Emitter {
            names: &names,
            actions: &actions,
            guarded: &guarded,
            first_subtree: next_id,
        };
        let mut later = Vec::new();
        emitter.body(&mut out, &node, 1, 0, &mut later);
        out.push_str("}\n");
        next_id += later.len();
        pending.extend(later);
        written += 1;
    }
    Ok(out)
}

/// The comment block: origin, provenance, the rules with their pictures.
fn preamble(out: &mut String, table: &Table, origin: &str, settings: &RustSettings) {
    let _ = writeln!(
        out,
        "// Generated by lrc {} from {}; do not edit: change the .lr file and",
        env!("CARGO_PKG_VERSION"),
        comment_text(origin)
    );
    let _ = writeln!(out, "// generate again.");
    let shape_text = match settings.shape {
        Shape::Tree if settings.max_depth < usize::MAX => format!(
            "a decision tree over the cells the rules test, at most {} deep",
            settings.max_depth
        ),
        Shape::Tree => "a decision tree over the cells the rules test".to_string(),
        Shape::Chain => "one match arm per rule, in table order".to_string(),
        Shape::Lookup => {
            "the set of matching rules from one table per 8-bit chunk of the key".to_string()
        }
        Shape::Automaton => {
            "a layered decision diagram, one table load per 8-bit chunk of the key".to_string()
        }
        Shape::Sliced => {
            "the lookup's; `decide_many` decides batches of keys bit-sliced".to_string()
        }
    };
    let _ = writeln!(out, "// Shape of `decide`: {shape_text}.");
    out.push_str("//\n");
    // The table's own text, comments, header and pictures, line by line:
    // the generated module reads like the file it came from.
    for line in print(table).lines() {
        if line.is_empty() {
            out.push_str("//\n");
        } else {
            let _ = writeln!(out, "// {}", comment_text(line));
        }
    }
    out.push_str(
        "//\n\
         // Cell k = 5c + r of the window (column c west to east, row r north to\n\
         // south) is `key.cell_bits(k)`: bit 0 a module, bit 1 an obstacle.\n\
         \n",
    );
}

/// The header, the `Rules` controller and `decide` of the lookup shape.
fn lookup(out: &mut String, table: &Table) {
    let compiled = table.compile();
    let guarded = needs_guard(table);
    let words = compiled.len().div_ceil(64);
    let carries =
        crate::runtime::lookup::carries_block(compiled.len(), words, guarded.iter().any(|&g| g));
    let chunks = crate::runtime::lookup::chunk_count(&compiled, carries);
    out.push_str(
        "use lrc_runtime::lookup::Lookup;\n\
         use lrc_runtime::{CompiledRule, Controller, Label, WindowKey};\n\
         \n",
    );
    controller_impl(out);
    out.push_str(
        "/// The rules in table order: the bits each constrains (`mask`), what\n\
         /// they must be (`value`) and its action.\n",
    );
    if compiled.is_empty() {
        out.push_str("const RULES: [CompiledRule; 0] = [];\n\n");
    } else {
        let _ = writeln!(out, "const RULES: [CompiledRule; {}] = [", compiled.len());
    }
    for (rule, c) in table.rules().iter().zip(&compiled) {
        let _ = writeln!(out, "    // {}", comment_text(&rule.name));
        let _ = writeln!(
            out,
            "    CompiledRule {{\n        mask: {},\n        value: {},\n        action: Label::{},\n    }},",
            hex(c.mask),
            hex(c.value),
            label_variant(c.action)
        );
    }
    if !compiled.is_empty() {
        out.push_str("];\n\n");
    }
    let mut guard_words = vec![0u64; words];
    for (i, _) in guarded.iter().enumerate().filter(|(_, &g)| g) {
        guard_words[i / 64] |= 1 << (i % 64);
    }
    let guard_words: Vec<String> = guard_words.iter().map(|&w| hex(w)).collect();
    out.push_str(
        "/// For each 8-bit chunk of the key a rule constrains, the set of rules\n\
         /// each of its values admits, built by the compiler from `RULES`; bit i\n\
         /// of the last argument: rule i's move passes the runtime's guard (a\n\
         /// one-word lookup with such a rule also covers the 3×3 block around\n\
         /// the centre, which the guard reads first).\n",
    );
    // Laid out as rustfmt lays it out (lines of at most 100 columns).
    let head = format!("static LOOKUP: Lookup<{words}, {chunks}> = Lookup::new(");
    let array = format!("[{}]", guard_words.join(", "));
    let one_line = format!("{head}&RULES, {array});");
    if one_line.len() <= 100 {
        let _ = writeln!(out, "{one_line}");
    } else if array.len() + 5 <= 100 {
        let _ = writeln!(out, "{head}\n    &RULES,\n    {array},\n);");
    } else {
        let _ = writeln!(out, "{head}\n    &RULES,\n    [");
        for w in &guard_words {
            let _ = writeln!(out, "        {w},");
        }
        let _ = writeln!(out, "    ],\n);");
    }
    out.push('\n');
    decide_doc(out, table);
    let _ = writeln!(
        out,
        "pub fn decide(key: WindowKey) -> Label {{\n    LOOKUP.decide(key)\n}}"
    );
}

/// The header, the `Rules` controller, the layers' tables and `decide` of
/// the automaton shape.
fn automaton(out: &mut String, table: &Table, d: &super::automaton::Diagram) {
    use super::automaton::NEEDS_GUARD;
    let last = d.layers.len().checked_sub(1);
    // The answers the last layer (or the constant) holds.
    let answers: Vec<u32> = match last {
        Some(l) => d.layers[l].clone(),
        None => vec![d.constant],
    };
    let flagged = answers.iter().any(|&a| a & u32::from(NEEDS_GUARD) != 0);
    if flagged {
        out.push_str(
            "use lrc_runtime::guard;
",
        );
    }
    out.push_str(
        "use lrc_runtime::{Controller, Label, WindowKey};

",
    );
    controller_impl(out);
    // Short names for the labels, so that the answers' table is laid out
    // many to a line.
    let mut used: Vec<u8> = answers.iter().map(|&a| (a & 0x7f) as u8).collect();
    used.sort_unstable();
    used.dedup();
    let label_const = |n: u8| Label::from_index(n).expect("answers are labels").name();
    if !flagged {
        for &n in &used {
            let label = Label::from_index(n).expect("answers are labels");
            let _ = writeln!(
                out,
                "const {}: Label = Label::{};",
                label_const(n),
                label_variant(label)
            );
        }
        out.push('\n');
    }
    let widths = d.widths();
    for (k, (layer, &shift)) in d.layers.iter().zip(&d.shifts).enumerate() {
        let len = layer.len().next_power_of_two();
        let is_last = Some(k) == last;
        let kind = match d.entry_bytes(k) {
            1 if flagged => "u8",
            1 => "Label",
            2 => "u16",
            _ => "u32",
        };
        let _ = writeln!(
            out,
            "/// Layer {k}: {} state{} of 256 entries, one per value of the key's\n\
             /// bits {shift}..{}; {}.",
            widths[k],
            if widths[k] == 1 { "" } else { "s" },
            shift + 7,
            if is_last && flagged {
                "the answer: the label, plus 128 for a move that must pass the guard"
            } else if is_last {
                "the answer"
            } else {
                "the first entry of the next layer's state"
            }
        );
        let items: Vec<String> = (0..len)
            .map(|i| {
                let v = layer.get(i).copied().unwrap_or(0);
                if is_last && !flagged {
                    label_const(v as u8).to_string()
                } else if is_last {
                    v.to_string()
                } else {
                    (256 * v).to_string()
                }
            })
            .collect();
        let name = if is_last {
            "ANSWERS".to_string()
        } else {
            format!("LAYER_{k}")
        };
        let _ = writeln!(out, "static {name}: [{kind}; {len}] = [");
        fill_lines(out, &items);
        out.push_str(
            "];

",
        );
    }
    if table.header().guarded() && !flagged {
        out.push_str(
            "/// What a module that sees `key` does: the action of the first rule\n\
             /// whose pattern matches, STAY when none does, and STAY for a move\n\
             /// the window cannot prove keeps the robot connected (the runtime's\n\
             /// guard, folded into the answers where a rule needs it).\n",
        );
    } else {
        decide_doc(out, table);
    }
    let Some(last) = last else {
        let n = (d.constant & 0x7f) as u8;
        let label = Label::from_index(n).expect("answers are labels");
        if flagged {
            let _ = writeln!(
                out,
                "pub fn decide(key: WindowKey) -> Label {{\n    guard(key, Label::{})\n}}",
                label_variant(label)
            );
        } else {
            let _ = writeln!(
                out,
                "pub fn decide(_key: WindowKey) -> Label {{\n    {}\n}}",
                label_const(n)
            );
        }
        return;
    };
    out.push_str("pub fn decide(key: WindowKey) -> Label {\n    let k = key.bits();\n");
    // Each index is masked to its table's length (a power of two), which
    // it never passes, so that no bounds check is left.
    for (k, (layer, &shift)) in d.layers.iter().zip(&d.shifts).enumerate() {
        let len = layer.len().next_power_of_two();
        let byte = format!("((k >> {shift}) & 0xff) as usize");
        let index = if k == 0 {
            byte
        } else {
            format!("(row | {byte}) & {}", len - 1)
        };
        if k == last {
            if flagged {
                let _ = writeln!(out, "    let answer = ANSWERS[{index}];");
            } else {
                let _ = writeln!(out, "    ANSWERS[{index}]");
            }
        } else {
            let _ = writeln!(out, "    let row = LAYER_{k}[{index}] as usize;");
        }
    }
    if flagged {
        out.push_str(
            "    let label = Label::from_index(answer & 0x7f).unwrap_or(Label::Stay);\n\
             \x20   if answer & 0x80 != 0 {\n\
             \x20       guard(key, label)\n\
             \x20   } else {\n\
             \x20       label\n\
             \x20   }\n",
        );
    }
    out.push_str("}\n");
}

/// The items of an array of short literals, laid out as rustfmt lays them
/// out: as many to a line as fit in 99 columns, indented by four.
fn fill_lines(out: &mut String, items: &[String]) {
    let mut line = String::from("   ");
    for item in items {
        if line.len() + 1 + item.len() + 1 > 99 {
            out.push_str(&line);
            out.push('\n');
            line = String::from("   ");
        }
        line.push(' ');
        line.push_str(item);
        line.push(',');
    }
    if line.len() > 3 {
        out.push_str(&line);
        out.push('\n');
    }
}

/// `Rules`, the table as the runtime's `Controller`.
fn controller_impl(out: &mut String) {
    out.push_str(
        "/// The table as a controller: [`decide`] behind the runtime's `Controller`.\n\
         #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]\n\
         pub struct Rules;\n\
         \n\
         impl Controller for Rules {\n\
         \x20   #[inline]\n\
         \x20   fn decide(&self, key: WindowKey) -> Label {\n\
         \x20       decide(key)\n\
         \x20   }\n\
         }\n\
         \n",
    );
}

/// The doc comment of `decide`.
fn decide_doc(out: &mut String, table: &Table) {
    if table.header().guarded() {
        out.push_str(
            "/// What a module that sees `key` does: the action of the first rule\n\
             /// whose pattern matches, STAY when none does, and STAY for a move\n\
             /// the window cannot prove keeps the robot connected (the runtime's\n\
             /// guard, called for the rules whose pattern does not prove it).\n",
        );
    } else {
        out.push_str(
            "/// What a module that sees `key` does: the action of the first rule\n\
             /// whose pattern matches, STAY when none does. The table is\n\
             /// unguarded (`meta unguarded`): a move may disconnect the robot.\n",
        );
    }
}

/// `text` as it may stand in a `//` comment: every character that would
/// end the comment early (a line break), that rustc refuses in a comment
/// (the bidirectional controls of `text_direction_codepoint_in_comment`)
/// or that hides what the line says (other control characters, line and
/// paragraph separators, a byte-order mark) written as its escape, such as
/// `\u{202e}` or `\n`. Other text, backslashes included, is kept as it is.
fn comment_text(text: &str) -> std::borrow::Cow<'_, str> {
    let hidden = |c: char| {
        c.is_control()
            || matches!(
                c,
                '\u{061c}'
                    | '\u{200e}'
                    | '\u{200f}'
                    | '\u{202a}'..='\u{202e}'
                    | '\u{2066}'..='\u{2069}'
                    | '\u{2028}'
                    | '\u{2029}'
                    | '\u{feff}'
            )
    };
    if !text.contains(hidden) {
        return text.into();
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if hidden(c) {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out.into()
}

/// A rule that can still match at a node: its index and the constraints
/// not yet tested on the way there.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Candidate {
    rule: usize,
    mask: u64,
    value: u64,
}

/// The decision code before it is text.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Node {
    /// The rule that decides (`None`: no rule matches, STAY).
    Answer(Option<usize>),
    /// A `match` on cell `cell`; each arm lists the cell values it takes
    /// (0 empty, 1 module, 2 obstacle).
    Split {
        cell: usize,
        arms: Vec<(Vec<u64>, Node)>,
    },
    /// The rules tested in order on their remaining constraints.
    Chain(Vec<Candidate>),
}

impl Node {
    fn has_split(&self) -> bool {
        matches!(self, Node::Split { .. })
    }

    /// Whether the code reads the key at all (a chain whose first rule
    /// tests nothing does not).
    fn reads_key(&self) -> bool {
        match self {
            Node::Answer(_) => false,
            Node::Split { .. } => true,
            Node::Chain(c) => c.first().is_some_and(|c| c.mask != 0),
        }
    }
}

const CELL_VALUES: [u64; 3] = [0, 1, 2];

/// The decision tree of `cands` (rules in table order), spending at most
/// `budget` splits and at most `depth` levels of them.
fn build(cands: Vec<Candidate>, budget: &mut usize, depth: usize) -> Node {
    let Some(first) = cands.first() else {
        return Node::Answer(None);
    };
    if first.mask == 0 {
        return Node::Answer(Some(first.rule));
    }
    if *budget == 0 || depth == 0 {
        return Node::Chain(cands);
    }
    *budget -= 1;
    let cell = split_cell(&cands);
    let shift = 2 * cell;
    let mut arms: Vec<(Vec<u64>, Vec<Candidate>)> = Vec::new();
    for v in CELL_VALUES {
        let kept: Vec<Candidate> = cands
            .iter()
            .filter(|c| (v << shift) & c.mask == c.value & (3 << shift))
            .map(|c| Candidate {
                rule: c.rule,
                mask: c.mask & !(3 << shift),
                value: c.value & !(3 << shift),
            })
            .collect();
        match arms.iter_mut().find(|(_, k)| *k == kept) {
            Some((values, _)) => values.push(v),
            None => arms.push((vec![v], kept)),
        }
    }
    let arms = arms
        .into_iter()
        .map(|(values, kept)| (values, build(kept, budget, depth - 1)))
        .collect();
    Node::Split { cell, arms }
}

/// The cell to test: one the first rule still constrains, the one the
/// most remaining rules constrain (the lowest index on a tie).
fn split_cell(cands: &[Candidate]) -> usize {
    let first = cands[0].mask;
    (0..SIDE * SIDE)
        .filter(|&k| k != CENTRE && first >> (2 * k) & 3 != 0)
        .max_by_key(|&k| {
            let n = cands.iter().filter(|c| c.mask >> (2 * k) & 3 != 0).count();
            (n, std::cmp::Reverse(k))
        })
        .expect("the first rule constrains some cell")
}

/// Nested matches in one function before a subtree gets its own.
const MAX_LEVEL: usize = 3;

/// Writes nodes as rustfmt lays them out.
struct Emitter<'a> {
    names: &'a [&'a str],
    actions: &'a [Label],
    /// Per rule, whether its answer goes through the runtime's guard.
    guarded: &'a [bool],
    /// The number of the first subtree function this emitter defers.
    first_subtree: usize,
}

impl Emitter<'_> {
    /// `node` as the tail expression of a block at `depth` indents, inside
    /// `level` enclosing matches of its function.
    fn body(
        &self,
        out: &mut String,
        node: &Node,
        depth: usize,
        level: usize,
        later: &mut Vec<Node>,
    ) {
        let pad = "    ".repeat(depth);
        match node {
            Node::Answer(rule) => {
                if let Some(r) = rule {
                    let _ = writeln!(out, "{pad}// {}", self.names[*r]);
                }
                let _ = writeln!(out, "{pad}{}", self.answer(*rule));
            }
            Node::Split { cell, arms } => {
                let _ = writeln!(out, "{pad}// {}", cell_name(*cell));
                let _ = writeln!(out, "{pad}match key.cell_bits({cell}) {{");
                self.arms(out, arms, depth + 1, level + 1, later);
                let _ = writeln!(out, "{pad}}}");
            }
            Node::Chain(cands) => self.chain(out, cands, depth),
        }
    }

    fn arms(
        &self,
        out: &mut String,
        arms: &[(Vec<u64>, Node)],
        depth: usize,
        level: usize,
        later: &mut Vec<Node>,
    ) {
        let pad = "    ".repeat(depth);
        // The arm that takes the obstacle value is written last, as `_`
        // (a cell's bits are never 3).
        let mut ordered: Vec<&(Vec<u64>, Node)> = arms.iter().collect();
        ordered.sort_by_key(|(values, _)| values.contains(&2));
        for (values, node) in ordered {
            let pattern = if values.contains(&2) {
                "_".to_string()
            } else {
                let names: Vec<&str> = values.iter().map(|&v| value_name(v)).collect();
                names.join(" | ")
            };
            match node {
                Node::Answer(rule) => {
                    if let Some(r) = rule {
                        let _ = writeln!(out, "{pad}// {}", self.names[*r]);
                    }
                    arm(out, &pad, &pattern, &self.answer(*rule));
                }
                // Deeper subtrees become functions of their own, so that
                // no line outgrows rustfmt's width.
                Node::Split { .. } if level >= MAX_LEVEL => {
                    later.push(node.clone());
                    let id = self.first_subtree + later.len() - 1;
                    let _ = writeln!(out, "{pad}{pattern} => subtree_{id}(key),");
                }
                _ => {
                    let _ = writeln!(out, "{pad}{pattern} => {{");
                    self.body(out, node, depth + 1, level, later);
                    let _ = writeln!(out, "{pad}}}");
                }
            }
        }
    }

    fn chain(&self, out: &mut String, cands: &[Candidate], depth: usize) {
        let pad = "    ".repeat(depth);
        // Rules with nothing left to test after the first: unreachable.
        let live: Vec<&Candidate> = match cands.iter().position(|c| c.mask == 0) {
            Some(i) => cands[..=i].iter().collect(),
            None => cands.iter().collect(),
        };
        match live.first() {
            None => return self.body(out, &Node::Answer(None), depth, 0, &mut Vec::new()),
            Some(c) if c.mask == 0 => {
                let answer = Node::Answer(Some(c.rule));
                return self.body(out, &answer, depth, 0, &mut Vec::new());
            }
            Some(_) => {}
        }
        let _ = writeln!(out, "{pad}match key.bits() {{");
        let inner = "    ".repeat(depth + 1);
        let mut ends_in_wildcard = false;
        for c in &live {
            let _ = writeln!(out, "{inner}// {}", self.names[c.rule]);
            let action = self.answer(Some(c.rule));
            if c.mask == 0 {
                let _ = writeln!(out, "{inner}_ => {action},");
                ends_in_wildcard = true;
            } else {
                let lhs = format!("k if k & {} == {}", hex(c.mask), hex(c.value));
                arm(out, &inner, &lhs, &action);
            }
        }
        if !ends_in_wildcard {
            let _ = writeln!(out, "{inner}_ => Label::Stay,");
        }
        let _ = writeln!(out, "{pad}}}");
    }

    fn answer(&self, rule: Option<usize>) -> String {
        match rule {
            Some(r) if self.guarded[r] && self.actions[r] != Label::Stay => {
                format!("guard(key, Label::{})", label_variant(self.actions[r]))
            }
            Some(r) => format!("Label::{}", label_variant(self.actions[r])),
            None => "Label::Stay".to_string(),
        }
    }
}

/// One match arm `lhs => rhs,` at indentation `pad`, laid out as rustfmt
/// lays it out: a body that would pass its 100 columns goes into a block.
fn arm(out: &mut String, pad: &str, lhs: &str, rhs: &str) {
    let line = format!("{pad}{lhs} => {rhs},");
    if line.chars().count() <= 100 {
        let _ = writeln!(out, "{line}");
    } else {
        let _ = writeln!(out, "{pad}{lhs} => {{\n{pad}    {rhs}\n{pad}}}");
    }
}

/// The runtime's variant name of a label (`Stay`, `N`, …).
fn label_variant(label: Label) -> &'static str {
    match label {
        Label::Stay => "Stay",
        other => other.name(),
    }
}

fn value_name(v: u64) -> &'static str {
    match v {
        0 => "bits::EMPTY",
        1 => "bits::MODULE",
        _ => "bits::OBSTACLE",
    }
}

/// `cell 17, (1, 0): east`: where a tested cell lies.
fn cell_name(k: usize) -> String {
    let (c, r) = (k / SIDE, k % SIDE);
    let (dx, dy) = (c as i32 - 2, 2 - r as i32);
    let ns = match dy {
        2 => "two north",
        1 => "north",
        0 => "",
        -1 => "south",
        _ => "two south",
    };
    let ew = match dx {
        2 => "two east",
        1 => "east",
        0 => "",
        -1 => "west",
        _ => "two west",
    };
    let place = match (ns, ew) {
        ("", e) => e.to_string(),
        (n, "") => n.to_string(),
        (n, e) if dx.abs() == 1 && dy.abs() == 1 => format!("{n}-{e}"),
        (n, e) => format!("{n} and {e}"),
    };
    format!("cell {k}, (dx, dy) = ({dx}, {dy}): {place}")
}

/// A 50-bit constant in hex, digits grouped by four from the right.
fn hex(v: u64) -> String {
    let digits = format!("{v:x}");
    let mut groups = Vec::new();
    let mut end = digits.len();
    while end > 4 {
        groups.push(&digits[end - 4..end]);
        end -= 4;
    }
    groups.push(&digits[..end]);
    groups.reverse();
    format!("0x{}", groups.join("_"))
}
