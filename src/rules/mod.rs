//! Rule tables: the values behind the `.lr` language.
//!
//! A [`Table`] is a [`Header`] (name, window, how rules combine, provenance)
//! and an ordered list of [`Rule`]s, each a 5×5 [`Pattern`] of
//! [`CellPattern`]s with an action. Tables come from [`parse`] (a `.lr`
//! file) or from code (the compile step builds them and [`print`]s them).
//!
//! A key design decision is that the table is plain data with one
//! validating constructor, [`Table::new`]: every table that exists prints to
//! text that parses back to the same table (`parse(print(t)) == t`), so the
//! `.lr` text is a faithful, stable interface and `lrc fmt` is a pure
//! function of the table. Execution is separate: [`Table::compile`] lowers
//! each pattern to a (mask, value) pair over the 50-bit window key, and
//! [`TableController`] decides by the header's combining rule.

mod compile;
mod print;

use std::collections::BTreeSet;
use std::fmt;

use crate::diag::{Error, Result, Source};
use crate::runtime::{Label, SIDE};

pub use compile::TableController;
pub use print::print;

/// The version written on a `.lr` file's first line (`lrc-rules 1`).
pub const FORMAT_VERSION: u32 = 1;

/// Parses a `.lr` file. Bad input is a located diagnostic.
pub fn parse(source: &Source) -> Result<Table> {
    crate::syntax::rules::parse(source)
}

/// What one cell of a pattern asks of the window (the shared alphabet).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum CellPattern {
    /// `o`: a module.
    Module,
    /// `.`: empty.
    Empty,
    /// `#`: an obstacle.
    Obstacle,
    /// `x`: not a module (empty or obstacle).
    NotModule,
    /// `+`: not an obstacle (empty or module).
    NotObstacle,
    /// `?`: anything.
    Any,
}

impl CellPattern {
    /// Every cell pattern, in the order of the alphabet's description.
    pub const ALL: [CellPattern; 6] = [
        CellPattern::Module,
        CellPattern::Empty,
        CellPattern::Obstacle,
        CellPattern::NotModule,
        CellPattern::NotObstacle,
        CellPattern::Any,
    ];

    /// The picture symbol.
    pub const fn symbol(self) -> char {
        match self {
            CellPattern::Module => 'o',
            CellPattern::Empty => '.',
            CellPattern::Obstacle => '#',
            CellPattern::NotModule => 'x',
            CellPattern::NotObstacle => '+',
            CellPattern::Any => '?',
        }
    }

    /// The cell pattern drawn as `c` (not `@`, which is the centre only).
    pub fn from_symbol(c: char) -> Option<CellPattern> {
        CellPattern::ALL.into_iter().find(|p| p.symbol() == c)
    }

    /// Whether a cell holding `cell` satisfies this pattern.
    pub const fn admits(self, cell: crate::runtime::Cell) -> bool {
        use crate::runtime::Cell;
        match self {
            CellPattern::Module => matches!(cell, Cell::Module),
            CellPattern::Empty => matches!(cell, Cell::Empty),
            CellPattern::Obstacle => matches!(cell, Cell::Obstacle),
            CellPattern::NotModule => !matches!(cell, Cell::Module),
            CellPattern::NotObstacle => !matches!(cell, Cell::Obstacle),
            CellPattern::Any => true,
        }
    }

    /// The (mask, value) pair over one cell's two bits (robot = bit 0,
    /// obstacle = bit 1). A cell is never both, so `o` and `#` need one bit.
    pub const fn bits(self) -> (u64, u64) {
        match self {
            CellPattern::Module => (0b01, 0b01),
            CellPattern::Empty => (0b11, 0b00),
            CellPattern::Obstacle => (0b10, 0b10),
            CellPattern::NotModule => (0b01, 0b00),
            CellPattern::NotObstacle => (0b10, 0b00),
            CellPattern::Any => (0b00, 0b00),
        }
    }
}

/// A 5×5 picture of cell patterns around the module itself (`@`, the
/// centre, which is always a module and constrains nothing).
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Pattern {
    /// `rows[r][c]`: row r north to south, column c west to east. The
    /// centre entry is kept at `Any` so equal pictures compare equal.
    rows: [[CellPattern; SIDE]; SIDE],
}

impl Pattern {
    /// The pattern that admits every window.
    pub const ANY: Pattern = Pattern {
        rows: [[CellPattern::Any; SIDE]; SIDE],
    };

    /// Builds a pattern from a function of the offset `(dx, dy)` from the
    /// centre (x east, y north, both in -2..=2); the centre is not asked.
    pub fn from_fn(mut cell: impl FnMut(i32, i32) -> CellPattern) -> Pattern {
        let mut rows = [[CellPattern::Any; SIDE]; SIDE];
        for (r, row) in rows.iter_mut().enumerate() {
            for (c, slot) in row.iter_mut().enumerate() {
                let (dx, dy) = (c as i32 - 2, 2 - r as i32);
                if (dx, dy) != (0, 0) {
                    *slot = cell(dx, dy);
                }
            }
        }
        Pattern { rows }
    }

    /// Builds a pattern from five rows of five symbols each, north first,
    /// spaces ignored, `@` at the centre; `None` if that is not what it is.
    /// Handy in code and tests; files go through [`parse`].
    pub fn from_picture(rows: [&str; SIDE]) -> Option<Pattern> {
        let mut out = Pattern::ANY;
        for (r, text) in rows.iter().enumerate() {
            let symbols: Vec<char> = text.chars().filter(|c| !c.is_whitespace()).collect();
            if symbols.len() != SIDE {
                return None;
            }
            for (c, &s) in symbols.iter().enumerate() {
                if (r, c) == (2, 2) {
                    if s != '@' {
                        return None;
                    }
                } else {
                    out.rows[r][c] = CellPattern::from_symbol(s)?;
                }
            }
        }
        Some(out)
    }

    /// The pattern at offset `(dx, dy)`; `None` at the centre or outside.
    pub fn at(&self, dx: i32, dy: i32) -> Option<CellPattern> {
        if (dx, dy) == (0, 0) || !(-2..=2).contains(&dx) || !(-2..=2).contains(&dy) {
            return None;
        }
        Some(self.rows[(2 - dy) as usize][(dx + 2) as usize])
    }

    /// The pattern in row `r` (north first) and column `c` (west first);
    /// `None` at the centre.
    pub fn get(&self, c: usize, r: usize) -> Option<CellPattern> {
        self.at(c as i32 - 2, 2 - r as i32)
    }

    /// The picture rows, north first, symbols separated by spaces, `@` at
    /// the centre: the form a `.lr` file draws.
    pub fn picture(&self) -> [String; SIDE] {
        std::array::from_fn(|r| {
            let symbols: Vec<String> = (0..SIDE)
                .map(|c| match self.get(c, r) {
                    None => "@".to_string(),
                    Some(p) => p.symbol().to_string(),
                })
                .collect();
            symbols.join(" ")
        })
    }
}

impl fmt::Debug for Pattern {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Pattern({:?})", self.picture())
    }
}

/// The window a table's rules see. Only the 5×5 window of `MODEL.md`
/// exists today; the header says so, so a reader of one file knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum WindowSize {
    /// `5x5`.
    #[default]
    FiveByFive,
}

impl WindowSize {
    /// The text written after `window` in a header.
    pub const fn text(self) -> &'static str {
        "5x5"
    }
}

/// How a table's rules combine into one decision.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Combine {
    /// The first rule (in file order) whose pattern matches decides; when
    /// none matches the module stays. The rule of every table lrc writes
    /// and of `lrc::runtime::RuleSet`.
    #[default]
    FirstMatch,
}

impl Combine {
    /// The text written after `combine` in a header.
    pub const fn text(self) -> &'static str {
        "first match wins, no match: STAY"
    }
}

/// A table's header: what it is, how to read it, where it came from.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Header {
    /// The table's name (any text; written as a quoted string).
    pub name: String,
    /// Default: 5x5, the only size.
    pub window: WindowSize,
    /// Default: first match wins, no match means STAY.
    pub combine: Combine,
    /// Provenance, `meta KEY "VALUE"` lines in this order: the source
    /// demonstrations and their hashes, the model and its parameters, the
    /// LOOCV error, counts, the lrc version. Keys are words of letters,
    /// digits, `_`, `-` and `.`, starting with a letter, each at most once.
    pub meta: Vec<(String, String)>,
}

impl Header {
    /// A header with the given name, the default window and combining rule
    /// and no provenance.
    pub fn new(name: impl Into<String>) -> Header {
        Header {
            name: name.into(),
            window: WindowSize::default(),
            combine: Combine::default(),
            meta: Vec::new(),
        }
    }

    /// This header with one more provenance line (checked by [`Table::new`]).
    pub fn with_meta(mut self, key: impl Into<String>, value: impl Into<String>) -> Header {
        self.meta.push((key.into(), value.into()));
        self
    }

    /// The value of provenance key `key`, if present.
    pub fn meta(&self, key: &str) -> Option<&str> {
        self.meta
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }
}

/// One rule: a named pattern, its action, and the comment that says its
/// part in the gait.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Rule {
    /// A word of letters, digits, `_` and `-`, starting with a letter;
    /// unique in its table.
    pub name: String,
    /// What a module whose window matches does.
    pub action: Label,
    pub pattern: Pattern,
    /// Comment lines (without `//`), printed above the rule. No line holds
    /// a line break or ends in white space.
    pub comment: Vec<String>,
}

impl Rule {
    /// A rule without a comment.
    pub fn new(name: impl Into<String>, pattern: Pattern, action: Label) -> Rule {
        Rule {
            name: name.into(),
            action,
            pattern,
            comment: Vec::new(),
        }
    }

    /// This rule with a comment (one entry per line).
    pub fn with_comment(mut self, lines: impl IntoIterator<Item = impl Into<String>>) -> Rule {
        self.comment = lines.into_iter().map(Into::into).collect();
        self
    }
}

/// A rule table: a header and rules in order.
///
/// **Invariant** (checked by [`Table::new`]): names and keys are words as
/// [`Rule::name`] and [`Header::meta`] say, rule names and meta keys are
/// unique, comment lines are single trimmed-at-the-end lines. Every table
/// therefore prints to text that parses back to itself.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Table {
    header: Header,
    rules: Vec<Rule>,
    comment: Vec<String>,
}

impl Table {
    /// Checks the invariant and builds the table. A violation is a usage
    /// error naming the offending rule or key.
    pub fn new(header: Header, rules: Vec<Rule>) -> Result<Table> {
        Table::with_comment(header, rules, Vec::<String>::new())
    }

    /// As [`Table::new`], with a file comment printed above the header.
    pub fn with_comment(
        header: Header,
        rules: Vec<Rule>,
        comment: impl IntoIterator<Item = impl Into<String>>,
    ) -> Result<Table> {
        let comment: Vec<String> = comment.into_iter().map(Into::into).collect();
        check_comment(&comment, "the file comment")?;
        if header.name.contains(['\n', '\r']) {
            return Err(Error::usage("a table name must be one line"));
        }
        let mut keys = BTreeSet::new();
        for (k, v) in &header.meta {
            if !is_word(k, true) {
                return Err(Error::usage(format!(
                    "meta key `{k}` is not a word (letters, digits, `_`, `-`, `.`, starting with a letter)"
                )));
            }
            if !keys.insert(k.as_str()) {
                return Err(Error::usage(format!("meta key `{k}` is given twice")));
            }
            if v.contains(['\n', '\r']) {
                return Err(Error::usage(format!("meta `{k}` must be one line")));
            }
        }
        let mut names = BTreeSet::new();
        for rule in &rules {
            if !is_word(&rule.name, false) {
                return Err(Error::usage(format!(
                    "rule name `{}` is not a word (letters, digits, `_`, `-`, starting with a letter)",
                    rule.name
                )));
            }
            if !names.insert(rule.name.as_str()) {
                return Err(Error::usage(format!("two rules are named `{}`", rule.name)));
            }
            check_comment(
                &rule.comment,
                &format!("the comment of rule `{}`", rule.name),
            )?;
        }
        Ok(Table {
            header,
            rules,
            comment,
        })
    }

    pub fn header(&self) -> &Header {
        &self.header
    }

    /// The rules, in the order they are tried.
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }

    /// The file comment (lines without `//`).
    pub fn comment(&self) -> &[String] {
        &self.comment
    }

    /// The rule named `name`.
    pub fn rule(&self, name: &str) -> Option<&Rule> {
        self.rules.iter().find(|r| r.name == name)
    }
}

fn check_comment(lines: &[String], what: &str) -> Result<()> {
    for line in lines {
        if line.contains(['\n', '\r']) || line.trim_end() != line {
            return Err(Error::usage(format!(
                "{what} has a line with a line break or trailing white space: {line:?}"
            )));
        }
    }
    Ok(())
}

/// Whether `s` is a word: a letter, then letters, digits, `_`, `-` (and `.`
/// when `dots`).
pub(crate) fn is_word(s: &str, dots: bool) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || (dots && c == '.'))
}

/// A `.lr` source in canonical form.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Formatted {
    /// The canonical text (`print(parse(source))`).
    pub text: String,
    /// Whether the source already was exactly that text.
    pub canonical: bool,
}

/// Parses `source` and prints it canonically (`lrc fmt`).
pub fn format(source: &Source) -> Result<Formatted> {
    let text = print(&parse(source)?);
    let canonical = text == source.text;
    Ok(Formatted { text, canonical })
}

#[cfg(test)]
mod tests;
