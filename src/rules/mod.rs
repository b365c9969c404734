//! Rule tables: the values behind the `.lr` language.
//!
//! A [`Table`] is a [`Header`] (name, window, how rules combine, provenance)
//! and an ordered list of [`Rule`]s, each a 5×5 [`Pattern`] of
//! [`CellPattern`]s with an action. Tables come from [`parse`] (a `.lr`
//! file: the syntax layer's spanned AST, read and checked once here) or
//! from code (the compile step builds them and [`print`]s them).
//!
//! A key design decision is that the table is plain data with one
//! invariant, stated once in [`Table::problems`] and enforced by both ways
//! in ([`Table::new`] and [`parse`]): every table that exists prints to
//! text that parses back to the same table (`parse(print(t)) == t`), so the
//! `.lr` text is a faithful, stable interface and `lrc fmt` is a pure
//! function of the table. Execution is separate: [`Table::compile`] lowers
//! each pattern to a (mask, value) pair over the 50-bit window key, and
//! [`TableController`] decides by the header's combining rule.

mod compile;
mod print;
mod proof;
mod read;

use std::collections::HashMap;
use std::fmt;

use crate::diag::{Error, Result, Source};
use crate::runtime::{Label, SIDE};

pub use compile::TableController;
pub use print::print;
pub use proof::{counterexample, unproved_window};
pub use read::parse;

/// The meta key by which a table opts out of the runtime's guard
/// (`meta unguarded "WHY"`): its moves are executed even where the window
/// cannot prove that the robot stays connected.
pub const UNGUARDED: &str = "unguarded";

/// The version written on a `.lr` file's first line (`lrc-rules 1`).
pub const FORMAT_VERSION: u32 = 1;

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
        Pattern::from_rows(&rows).ok()
    }

    /// Builds a pattern from its picture rows, north first, symbols
    /// separated by any white space, `@` at the centre: the one reading of
    /// a picture, for files and code alike. The error says which row and
    /// byte of it is wrong.
    pub fn from_rows(rows: &[&str]) -> std::result::Result<Pattern, PictureError> {
        if rows.len() != SIDE {
            return Err(PictureError::Rows { rows: rows.len() });
        }
        let mut out = Pattern::ANY;
        for (r, text) in rows.iter().enumerate() {
            let text = text.trim_end();
            let symbols: Vec<(usize, char)> = text
                .char_indices()
                .filter(|(_, c)| !c.is_whitespace())
                .collect();
            if symbols.len() != SIDE {
                return Err(PictureError::Symbols {
                    row: r,
                    symbols: symbols.len(),
                    byte: symbols.get(SIDE).map_or(text.len(), |s| s.0),
                });
            }
            for (c, &(byte, found)) in symbols.iter().enumerate() {
                match ((r, c) == (2, 2), found) {
                    (true, '@') => {}
                    (true, found) => {
                        return Err(PictureError::CentreNotSelf {
                            row: r,
                            byte,
                            found,
                        })
                    }
                    (false, '@') => return Err(PictureError::SelfOffCentre { row: r, byte }),
                    (false, found) => match CellPattern::from_symbol(found) {
                        Some(p) => out.rows[r][c] = p,
                        None => {
                            return Err(PictureError::UnknownSymbol {
                                row: r,
                                byte,
                                found,
                            })
                        }
                    },
                }
            }
        }
        Ok(out)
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

/// Why picture rows are not a pattern; `row` counts from 0 (north) and
/// `byte` is an offset into that row's text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PictureError {
    /// Not five rows.
    Rows { rows: usize },
    /// A row without five symbols; `byte` is the sixth symbol or the end.
    Symbols {
        row: usize,
        symbols: usize,
        byte: usize,
    },
    /// The centre is not `@`.
    CentreNotSelf {
        row: usize,
        byte: usize,
        found: char,
    },
    /// `@` somewhere else.
    SelfOffCentre { row: usize, byte: usize },
    /// A symbol outside the alphabet.
    UnknownSymbol {
        row: usize,
        byte: usize,
        found: char,
    },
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

    /// Whether the table's moves pass the runtime's guard
    /// ([`crate::runtime::guard`]): every table's do, unless its header has
    /// a `meta unguarded "WHY"` line.
    pub fn guarded(&self) -> bool {
        self.meta(UNGUARDED).is_none()
    }

    /// The value of meta line `key`, if the header has one.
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
        let table = Table {
            header,
            rules,
            comment: comment.into_iter().map(Into::into).collect(),
        };
        match table.problems().first() {
            None => Ok(table),
            Some(p) => Err(Error::usage(match p.note() {
                None => p.message(),
                Some(note) => format!("{} ({note})", p.message()),
            })),
        }
    }

    /// Every break of the invariant, in header-then-rule order. A meta
    /// key or rule name that is not a word is not also reported as a
    /// duplicate.
    pub(crate) fn problems(&self) -> Vec<Problem> {
        let mut out = Vec::new();
        let one_line = |s: &str| !s.contains(['\n', '\r']);
        let comment_ok = |lines: &[String]| lines.iter().all(|l| one_line(l) && l.trim_end() == l);
        if !comment_ok(&self.comment) {
            out.push(Problem::FileComment);
        }
        if !one_line(&self.header.name) {
            out.push(Problem::NameLines);
        }
        // The first index of each key and name seen so far, so that the
        // check is linear in the table (a table may have 100,000 rules).
        let mut keys: HashMap<&str, usize> = HashMap::new();
        for (index, (key, value)) in self.header.meta.iter().enumerate() {
            let first = *keys.entry(key.as_str()).or_insert(index);
            let key = key.clone();
            if !is_word(&key, true) {
                out.push(Problem::MetaKey { index, key });
            } else if first < index {
                out.push(Problem::DuplicateMetaKey { index, key });
            } else if !one_line(value) {
                out.push(Problem::MetaValueLines { index, key });
            }
        }
        let mut names: HashMap<&str, usize> = HashMap::new();
        for (index, rule) in self.rules.iter().enumerate() {
            let first = *names.entry(rule.name.as_str()).or_insert(index);
            let name = rule.name.clone();
            if !is_word(&name, false) {
                out.push(Problem::RuleName { index, name });
            } else if first < index {
                out.push(Problem::DuplicateRule { index, first, name });
            } else if !comment_ok(&rule.comment) {
                out.push(Problem::RuleComment { index, name });
            }
        }
        out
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

/// A break of the table invariant; `index` is that of the meta line or
/// rule concerned.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Problem {
    /// The file comment has a line with a line break or trailing space.
    FileComment,
    /// The table name has a line break.
    NameLines,
    MetaKey {
        index: usize,
        key: String,
    },
    DuplicateMetaKey {
        index: usize,
        key: String,
    },
    MetaValueLines {
        index: usize,
        key: String,
    },
    RuleName {
        index: usize,
        name: String,
    },
    /// `first` is the index of the rule that has the name already.
    DuplicateRule {
        index: usize,
        first: usize,
        name: String,
    },
    RuleComment {
        index: usize,
        name: String,
    },
}

impl Problem {
    /// What is wrong, in the words a diagnostic shows.
    pub(crate) fn message(&self) -> String {
        match self {
            Problem::FileComment => {
                "the file comment has a line with a line break or trailing white space".into()
            }
            Problem::NameLines => "a table name must be one line".into(),
            Problem::MetaKey { key, .. } => format!("meta key `{key}` is not a word"),
            Problem::DuplicateMetaKey { key, .. } => format!("meta key `{key}` is given twice"),
            Problem::MetaValueLines { key, .. } => format!("meta `{key}` must be one line"),
            Problem::RuleName { name, .. } => format!("`{name}` is not a rule name"),
            Problem::DuplicateRule { name, .. } => format!("a second rule named `{name}`"),
            Problem::RuleComment { name, .. } => format!(
                "the comment of rule `{name}` has a line with a line break or trailing white space"
            ),
        }
    }

    /// How to mend it, where there is more to say than the message.
    pub(crate) fn note(&self) -> Option<String> {
        match self {
            Problem::MetaKey { .. } => {
                Some("a key is letters, digits, `_`, `-`, `.`, starting with a letter".into())
            }
            Problem::RuleName { .. } => {
                Some("a rule name is letters, digits, `_` and `-`, starting with a letter".into())
            }
            Problem::DuplicateRule { .. } => Some("rule names are unique".into()),
            _ => None,
        }
    }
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
