//! Reading a parsed `.lr` file (the spanned AST of [`crate::syntax::rules`])
//! into a [`Table`], every mistake a located diagnostic.
//!
//! A key design decision is that each check lives in one place: the
//! picture grammar in [`Pattern::from_rows`] (which `Pattern::from_picture`
//! uses too), the table invariant (names, keys, uniqueness) in
//! [`Table::problems`] (which `Table::new` uses too). This module only adds
//! what a file has and a table built in code does not: the format version,
//! the header lines, the action words, and the source positions that turn
//! a problem into a message at its line and column.

use crate::diag::{Diagnostic, Error, Result, Source};
use crate::runtime::{Label, SIDE};
use crate::syntax::rules::{HeaderLine, RuleAst, RulesFileAst, StringLit};
use crate::syntax::Word;

use super::{
    Combine, Header, Pattern, PictureError, Problem, Rule, Table, WindowSize, FORMAT_VERSION,
};

const ALPHABET: &str = "`@` self (centre only), `o` module, `.` empty, `#` obstacle, `x` not a module, `+` not an obstacle, `?` any";

/// Parses a `.lr` file into a table. Bad input is a located diagnostic;
/// every mistake of the file is reported, in file order.
pub fn parse(source: &Source) -> Result<Table> {
    read(source, crate::syntax::rules::parse(source)?)
}

/// Checks the AST of `source` and builds its table.
fn read(source: &Source, ast: RulesFileAst) -> Result<Table> {
    let mut diags = Vec::new();
    let header = read_header(source, &ast, &mut diags);
    // The rules that read well, each with its AST (for positions).
    let mut rules: Vec<(Rule, &RuleAst)> = Vec::new();
    for rule in &ast.rules {
        match read_rule(source, rule) {
            Ok(r) => rules.push((r, rule)),
            Err(d) => diags.push(d),
        }
    }
    let (rule_values, rule_asts): (Vec<Rule>, Vec<&RuleAst>) = rules.into_iter().unzip();
    let table = Table {
        header: header.value,
        rules: rule_values,
        comment: ast.comment.clone(),
    };
    for problem in table.problems() {
        diags.push(locate(source, problem, &header.meta_keys, &rule_asts, &ast));
    }
    if diags.is_empty() {
        return Ok(table);
    }
    diags.sort_by_key(|d| d.location.as_ref().map(|l| (l.line, l.col)));
    Err(Error::Input(diags))
}

/// A header and where its meta keys stand (in the order of `meta`).
struct ReadHeader {
    value: Header,
    meta_keys: Vec<usize>,
}

fn read_header(source: &Source, ast: &RulesFileAst, diags: &mut Vec<Diagnostic>) -> ReadHeader {
    let mut name: Option<String> = None;
    let mut window_seen = false;
    let mut combine_seen = false;
    let mut meta = Vec::new();
    let mut meta_keys = Vec::new();
    for line in &ast.header.lines {
        match line {
            HeaderLine::Magic { version } => {
                if version.text != FORMAT_VERSION.to_string() {
                    diags.push(
                        Diagnostic::at(
                            source,
                            version.offset,
                            format!("unknown format version `{}`", version.text),
                        )
                        .with_note(format!("this lrc reads `lrc-rules {FORMAT_VERSION}`")),
                    );
                }
            }
            HeaderLine::Name { at, name: text } => {
                if name.is_some() {
                    diags.push(Diagnostic::at(
                        source,
                        *at,
                        "the header names the table twice",
                    ));
                }
                match decode(source, text) {
                    Ok(s) => name = Some(s),
                    Err(d) => diags.push(d),
                }
            }
            HeaderLine::Window { at, size } => {
                if window_seen {
                    diags.push(Diagnostic::at(
                        source,
                        *at,
                        "the header gives the window twice",
                    ));
                }
                window_seen = true;
                if size.text != WindowSize::FiveByFive.text() {
                    diags.push(
                        Diagnostic::at(
                            source,
                            size.offset,
                            format!("unsupported window `{}`", size.text),
                        )
                        .with_note("modules see a 5x5 window (MODEL.md): write `window 5x5`"),
                    );
                }
            }
            HeaderLine::Combine { at, text } => {
                if combine_seen {
                    diags.push(Diagnostic::at(
                        source,
                        *at,
                        "the header gives the combining rule twice",
                    ));
                }
                combine_seen = true;
                if text.text != Combine::FirstMatch.text() {
                    diags.push(
                        Diagnostic::at(
                            source,
                            text.offset,
                            format!("unknown combining rule `{}`", text.text),
                        )
                        .with_note(format!("write `combine {}`", Combine::FirstMatch.text())),
                    );
                }
            }
            HeaderLine::Meta { key, value } => match decode(source, value) {
                Ok(v) => {
                    meta.push((key.text.clone(), v));
                    meta_keys.push(key.offset);
                }
                Err(d) => diags.push(d),
            },
        }
    }
    let mut missing = Vec::new();
    if name.is_none() {
        missing.push("`name \"...\"`");
    }
    if !window_seen {
        missing.push("`window 5x5`");
    }
    if !combine_seen {
        missing.push("`combine first match wins, no match: STAY`");
    }
    if !missing.is_empty() {
        diags.push(
            Diagnostic::at(source, ast.header.offset, "the header is incomplete")
                .with_note(format!("missing: {}", missing.join(", ")))
                .with_note("a reader of one file must know its window and how its rules combine"),
        );
    }
    let mut value = Header::new(name.unwrap_or_default());
    value.meta = meta;
    ReadHeader { value, meta_keys }
}

// Errors are rare and built once per bad file; boxing them buys nothing.
#[allow(clippy::result_large_err)]
fn decode(source: &Source, text: &StringLit) -> std::result::Result<String, Diagnostic> {
    text.decode().map_err(|bad| {
        Diagnostic::at(
            source,
            bad.offset,
            format!("unknown escape `\\{}` in a string", bad.found),
        )
        .with_note(r#"strings know `\"`, `\\` and `\t`"#)
    })
}

#[allow(clippy::result_large_err)]
fn read_rule(source: &Source, ast: &RuleAst) -> std::result::Result<Rule, Diagnostic> {
    let name = &ast.name.text;
    let action = match &ast.action {
        None => {
            return Err(
                Diagnostic::at(source, ast.head.1, format!("rule `{name}` has no action"))
                    .with_note(
                        "write `rule NAME -> DIR`, DIR one of STAY, N, NE, E, SE, S, SW, W, NW",
                    ),
            )
        }
        Some(a) => match a.text.parse::<Label>() {
            Ok(l) => l,
            Err(e) => {
                return Err(Diagnostic::at(
                    source,
                    a.offset,
                    format!("unknown action `{}`", a.text),
                )
                .with_note(e.to_string()))
            }
        },
    };
    let rows: Vec<&str> = ast.rows.iter().map(|w| w.text.as_str()).collect();
    let pattern =
        Pattern::from_rows(&rows).map_err(|e| picture_error(source, ast, &ast.rows, e))?;
    Ok(Rule {
        name: name.clone(),
        action,
        pattern,
        comment: ast.comment.clone(),
    })
}

/// A picture error of rule `ast` at its place in the source.
fn picture_error(source: &Source, ast: &RuleAst, rows: &[Word], e: PictureError) -> Diagnostic {
    let name = &ast.name.text;
    let at = |row: usize, byte: usize| rows[row].offset + byte;
    match e {
        PictureError::Rows { rows: n } => {
            let at = rows.get(SIDE).map_or(ast.head.0, |r| r.offset);
            Diagnostic::at(
                source,
                at,
                format!(
                    "rule `{name}` draws {n} pattern row{}, a pattern has 5",
                    if n == 1 { "" } else { "s" }
                ),
            )
            .with_note("draw the 5x5 window as five indented rows of five symbols, north first")
        }
        PictureError::Symbols { row, symbols, byte } => Diagnostic::at(
            source,
            at(row, byte),
            format!(
                "pattern row {} of rule `{name}` has {symbols} symbol{}, a row has 5",
                row + 1,
                if symbols == 1 { "" } else { "s" }
            ),
        ),
        PictureError::CentreNotSelf { row, byte, found } => Diagnostic::at(
            source,
            at(row, byte),
            format!("the centre of rule `{name}` is `{found}`, it must be `@`"),
        )
        .with_note("`@` is the module itself, always at the centre of the window"),
        PictureError::SelfOffCentre { row, byte } => Diagnostic::at(
            source,
            at(row, byte),
            format!("`@` off the centre in rule `{name}`"),
        )
        .with_note("`@` is the module itself: row 3, column 3 only"),
        PictureError::UnknownSymbol { row, byte, found } => Diagnostic::at(
            source,
            at(row, byte),
            format!("unknown pattern symbol `{found}` in rule `{name}`"),
        )
        .with_note(ALPHABET),
    }
}

/// A break of the table invariant at the place in the file it concerns.
fn locate(
    source: &Source,
    problem: Problem,
    meta_keys: &[usize],
    rules: &[&RuleAst],
    ast: &RulesFileAst,
) -> Diagnostic {
    let (offset, note) = match &problem {
        Problem::MetaKey { index, .. } | Problem::MetaValueLines { index, .. } => {
            (meta_keys[*index], problem.note())
        }
        Problem::DuplicateMetaKey { index, .. } => (meta_keys[*index], None),
        Problem::RuleName { index, .. } | Problem::RuleComment { index, .. } => {
            (rules[*index].name.offset, problem.note())
        }
        Problem::DuplicateRule { index, first, .. } => {
            let (line, _) = source.line_col(rules[*first].name.offset);
            (
                rules[*index].name.offset,
                Some(format!(
                    "the first is on line {line}; rule names are unique"
                )),
            )
        }
        Problem::NameLines | Problem::FileComment => (ast.header.offset, problem.note()),
    };
    let d = Diagnostic::at(source, offset, problem.message());
    match note {
        Some(n) => d.with_note(n),
        None => d,
    }
}
