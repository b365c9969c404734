//! Parsing `.lr` rule files (`grammar/rules.pest`) into [`Table`]s.
//!
//! A key design decision is that the grammar only finds the lines (header
//! lines, rule heads, picture rows, comments) and this module checks what
//! they hold: symbols, sizes, labels, names, duplicates. That way every
//! mistake is reported at its own line and column with a message that names
//! the fix, instead of pest's list of expected rules.

use pest::iterators::Pair;
use pest::Parser;
use pest_derive::Parser;

use crate::diag::{Diagnostic, Error, Result, Source};
use crate::rules::{
    is_word, CellPattern, Combine, Header, Pattern, Table, WindowSize, FORMAT_VERSION,
};
use crate::runtime::{Label, SIDE};

#[derive(Parser)]
#[grammar = "../grammar/rules.pest"]
struct RulesParser;

const ALPHABET: &str = "`@` self (centre only), `o` module, `.` empty, `#` obstacle, `x` not a module, `+` not an obstacle, `?` any";

/// Parses a `.lr` file.
pub fn parse(source: &Source) -> Result<Table> {
    let mut pairs = RulesParser::parse(Rule::file, &source.text)
        .map_err(|e| Error::from(syntax_error(source, &e)))?;
    let file = pairs.next().expect("the file rule matched");
    let mut diags = Vec::new();
    let mut comment = Vec::new();
    let mut header = None;
    let mut rules = Vec::new();
    for pair in file.into_inner() {
        match pair.as_rule() {
            Rule::comment => comment.push(comment_text(pair)),
            Rule::header => match parse_header(source, pair) {
                Ok(h) => header = Some(h),
                Err(d) => diags.extend(d),
            },
            Rule::rule => match parse_rule(source, pair) {
                Ok(r) => rules.push(r),
                Err(d) => diags.push(d),
            },
            _ => {}
        }
    }
    // Rule names must be unique; report the second occurrence.
    let mut seen: Vec<&(usize, crate::rules::Rule)> = Vec::new();
    for r in &rules {
        if let Some(first) = seen.iter().find(|s| s.1.name == r.1.name) {
            let (line, _) = source.line_col(first.0);
            diags.push(
                Diagnostic::at(source, r.0, format!("a second rule named `{}`", r.1.name))
                    .with_note(format!(
                        "the first is on line {line}; rule names are unique"
                    )),
            );
        } else {
            seen.push(r);
        }
    }
    if !diags.is_empty() {
        diags.sort_by_key(|d| d.location.as_ref().map(|l| (l.line, l.col)));
        return Err(Error::Input(diags));
    }
    let header = header.expect("the grammar requires a header");
    let rules = rules.into_iter().map(|(_, r)| r).collect();
    Table::with_comment(header, rules, comment)
}

fn comment_text(pair: Pair<Rule>) -> String {
    let text = pair
        .into_inner()
        .next()
        .map(|p| p.as_str())
        .unwrap_or_default();
    let text = text.strip_prefix(' ').unwrap_or(text);
    text.trim_end().to_string()
}

fn parse_header(source: &Source, pair: Pair<Rule>) -> std::result::Result<Header, Vec<Diagnostic>> {
    let start = pair.as_span().start();
    let mut diags = Vec::new();
    let mut name: Option<String> = None;
    let mut window_seen = false;
    let mut combine_seen = false;
    let mut meta: Vec<(String, String)> = Vec::new();
    for line in pair.into_inner() {
        let at = line.as_span().start();
        let kind = line.as_rule();
        let mut parts = line.into_inner();
        match kind {
            Rule::magic => {
                let v = parts.next().expect("magic has a version");
                if v.as_str() != FORMAT_VERSION.to_string() {
                    diags.push(
                        Diagnostic::at(
                            source,
                            v.as_span().start(),
                            format!("unknown format version `{}`", v.as_str()),
                        )
                        .with_note(format!("this lrc reads `lrc-rules {FORMAT_VERSION}`")),
                    );
                }
            }
            Rule::name_line => {
                if name.is_some() {
                    diags.push(Diagnostic::at(
                        source,
                        at,
                        "the header names the table twice",
                    ));
                }
                match unquote(source, parts.next().expect("a name")) {
                    Ok(s) => name = Some(s),
                    Err(d) => diags.push(d),
                }
            }
            Rule::window_line => {
                let w = parts.next().expect("a size");
                if window_seen {
                    diags.push(Diagnostic::at(
                        source,
                        at,
                        "the header gives the window twice",
                    ));
                }
                window_seen = true;
                if w.as_str() != WindowSize::FiveByFive.text() {
                    diags.push(
                        Diagnostic::at(
                            source,
                            w.as_span().start(),
                            format!("unsupported window `{}`", w.as_str()),
                        )
                        .with_note("modules see a 5x5 window (MODEL.md): write `window 5x5`"),
                    );
                }
            }
            Rule::combine_line => {
                let c = parts.next().expect("a combining rule");
                if combine_seen {
                    diags.push(Diagnostic::at(
                        source,
                        at,
                        "the header gives the combining rule twice",
                    ));
                }
                combine_seen = true;
                if c.as_str().trim_end() != Combine::FirstMatch.text() {
                    diags.push(
                        Diagnostic::at(
                            source,
                            c.as_span().start(),
                            format!("unknown combining rule `{}`", c.as_str().trim_end()),
                        )
                        .with_note(format!("write `combine {}`", Combine::FirstMatch.text())),
                    );
                }
            }
            Rule::meta_line => {
                let key = parts.next().expect("a key");
                let value = parts.next().expect("a value");
                let k = key.as_str().to_string();
                if !is_word(&k, true) {
                    diags.push(
                        Diagnostic::at(
                            source,
                            key.as_span().start(),
                            format!("meta key `{k}` is not a word"),
                        )
                        .with_note(
                            "a key is letters, digits, `_`, `-`, `.`, starting with a letter",
                        ),
                    );
                } else if meta.iter().any(|(m, _)| *m == k) {
                    diags.push(Diagnostic::at(
                        source,
                        key.as_span().start(),
                        format!("meta key `{k}` is given twice"),
                    ));
                }
                match unquote(source, value) {
                    Ok(v) => meta.push((k, v)),
                    Err(d) => diags.push(d),
                }
            }
            _ => {}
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
            Diagnostic::at(source, start, "the header is incomplete")
                .with_note(format!("missing: {}", missing.join(", ")))
                .with_note("a reader of one file must know its window and how its rules combine"),
        );
    }
    if !diags.is_empty() {
        return Err(diags);
    }
    let mut header = Header::new(name.unwrap_or_default());
    header.meta = meta;
    Ok(header)
}

// Errors are rare and built once per bad file; boxing them buys nothing.
#[allow(clippy::result_large_err)]
fn unquote(source: &Source, pair: Pair<Rule>) -> std::result::Result<String, Diagnostic> {
    let inner = pair.into_inner().next().expect("a string has an inside");
    let base = inner.as_span().start();
    let mut out = String::new();
    let mut chars = inner.as_str().char_indices();
    while let Some((_, c)) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        match chars.next() {
            Some((_, '"')) => out.push('"'),
            Some((_, '\\')) => out.push('\\'),
            Some((_, 't')) => out.push('\t'),
            Some((i, other)) => {
                return Err(Diagnostic::at(
                    source,
                    base + i - 1,
                    format!("unknown escape `\\{other}` in a string"),
                )
                .with_note(r#"strings know `\"`, `\\` and `\t`"#))
            }
            None => unreachable!("the grammar pairs every backslash"),
        }
    }
    Ok(out)
}

#[allow(clippy::result_large_err)]
fn parse_rule(
    source: &Source,
    pair: Pair<Rule>,
) -> std::result::Result<(usize, crate::rules::Rule), Diagnostic> {
    let mut comment = Vec::new();
    let mut head = None;
    let mut rows = Vec::new();
    for part in pair.into_inner() {
        match part.as_rule() {
            Rule::comment => comment.push(comment_text(part)),
            Rule::rule_head => head = Some(part),
            Rule::row => rows.push(part.into_inner().next().expect("a row has text")),
            _ => {}
        }
    }
    let head = head.expect("a rule has a head");
    let head_span = head.as_span();
    let head_end = head_span.end();
    let mut words = head.into_inner();
    let name_pair = words.next().expect("a rule has a name");
    let name = name_pair.as_str().to_string();
    let name_at = name_pair.as_span().start();
    if !is_word(&name, false) {
        return Err(
            Diagnostic::at(source, name_at, format!("`{name}` is not a rule name"))
                .with_note("a rule name is letters, digits, `_` and `-`, starting with a letter"),
        );
    }
    let action = match words.next() {
        None => {
            return Err(
                Diagnostic::at(source, head_end, format!("rule `{name}` has no action")).with_note(
                    "write `rule NAME -> DIR`, DIR one of STAY, N, NE, E, SE, S, SW, W, NW",
                ),
            )
        }
        Some(a) => match a.as_str().parse::<Label>() {
            Ok(l) => l,
            Err(e) => {
                return Err(Diagnostic::at(
                    source,
                    a.as_span().start(),
                    format!("unknown action `{}`", a.as_str()),
                )
                .with_note(e.to_string()))
            }
        },
    };
    if rows.len() != SIDE {
        let at = rows
            .get(SIDE)
            .map_or(head_span.start(), |r| r.as_span().start());
        return Err(Diagnostic::at(
            source,
            at,
            format!(
                "rule `{name}` draws {} pattern row{}, a pattern has 5",
                rows.len(),
                if rows.len() == 1 { "" } else { "s" }
            ),
        )
        .with_note("draw the 5x5 window as five indented rows of five symbols, north first"));
    }
    let mut pattern_rows = [[CellPattern::Any; SIDE]; SIDE];
    for (r, row) in rows.iter().enumerate() {
        let base = row.as_span().start();
        let text = row.as_str().trim_end();
        let symbols: Vec<(usize, char)> = text
            .char_indices()
            .filter(|(_, c)| !c.is_whitespace())
            .collect();
        if symbols.len() != SIDE {
            let at = symbols.get(SIDE).map_or(base + text.len(), |s| base + s.0);
            return Err(Diagnostic::at(
                source,
                at,
                format!(
                    "pattern row {} of rule `{name}` has {} symbol{}, a row has 5",
                    r + 1,
                    symbols.len(),
                    if symbols.len() == 1 { "" } else { "s" }
                ),
            ));
        }
        for (c, &(i, s)) in symbols.iter().enumerate() {
            let centre = (r, c) == (2, 2);
            match (centre, s) {
                (true, '@') => {}
                (true, other) => {
                    return Err(Diagnostic::at(
                        source,
                        base + i,
                        format!("the centre of rule `{name}` is `{other}`, it must be `@`"),
                    )
                    .with_note("`@` is the module itself, always at the centre of the window"))
                }
                (false, '@') => {
                    return Err(Diagnostic::at(
                        source,
                        base + i,
                        format!("`@` off the centre in rule `{name}`"),
                    )
                    .with_note("`@` is the module itself: row 3, column 3 only"))
                }
                (false, other) => match CellPattern::from_symbol(other) {
                    Some(p) => pattern_rows[r][c] = p,
                    None => {
                        return Err(Diagnostic::at(
                            source,
                            base + i,
                            format!("unknown pattern symbol `{other}` in rule `{name}`"),
                        )
                        .with_note(ALPHABET))
                    }
                },
            }
        }
    }
    let pattern = Pattern::from_fn(|dx, dy| pattern_rows[(2 - dy) as usize][(dx + 2) as usize]);
    let rule = crate::rules::Rule {
        name,
        action,
        pattern,
        comment,
    };
    Ok((name_at, rule))
}

/// A pest failure as a diagnostic: what the line was expected to be.
fn syntax_error(source: &Source, e: &pest::error::Error<Rule>) -> Diagnostic {
    let offset = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    };
    let expected: Vec<Rule> = match &e.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => positives.clone(),
        pest::error::ErrorVariant::CustomError { .. } => Vec::new(),
    };
    let before = &source.text[..offset.min(source.text.len())];
    let header_started = before
        .lines()
        .any(|l| l.trim_start().starts_with("lrc-rules"));
    let mut offset = offset;
    if offset >= source.text.len() && header_started {
        // Failing at the end: point at the last line that says something.
        let trimmed = source.text.trim_end();
        offset = trimmed.rfind('\n').map_or(0, |i| i + 1);
        offset += trimmed[offset..].len() - trimmed[offset..].trim_start().len();
    }
    let line_text = source.text[offset..].lines().next().unwrap_or("").trim();
    let first_word = line_text.split_whitespace().next().unwrap_or("");
    let (message, note) = if !header_started || expected.contains(&Rule::magic) {
        (
            "expected the header's first line `lrc-rules 1`".to_string(),
            "a .lr file starts with comments (`// ...`), then `lrc-rules 1`, `name`, `window`, `combine` and `meta` lines",
        )
    } else if expected.contains(&Rule::string) || expected.contains(&Rule::string_inner) {
        (
            "expected a string in double quotes".to_string(),
            "names and meta values are written \"like this\"",
        )
    } else if matches!(first_word, "name" | "window" | "combine" | "meta") {
        (
            format!("header line `{first_word}` after the header has ended"),
            "the header's lines come together right after `lrc-rules 1`, with no comment or rule between them",
        )
    } else if line_text.starts_with("//") {
        (
            "a comment here must be followed by a rule".to_string(),
            "comments go above the header (about the file) or above a rule (about that rule)",
        )
    } else {
        (
            format!("expected a rule, found `{line_text}`"),
            "a rule is `rule NAME -> DIR` followed by its 5x5 picture, each row indented",
        )
    };
    Diagnostic::at(source, offset, message).with_note(note)
}
