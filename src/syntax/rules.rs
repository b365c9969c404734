//! Parsing `.lr` rule files (`grammar/rules.pest`) into a spanned AST.
//!
//! A key design decision is that the grammar only finds the lines (header
//! lines, rule heads, picture rows, comments) and this layer only says what
//! each line holds, as words with their byte offsets. What the words mean
//! (the version, the window, symbols, sizes, labels, names, duplicates) is
//! checked once, by `crate::rules` when it reads the AST into a table, so
//! every mistake is reported at its own line and column with a message that
//! names the fix, instead of pest's list of expected rules. This module
//! knows nothing of rule tables.

use pest::iterators::Pair;
use pest::Parser;
use pest_derive::Parser;

use super::Word;
use crate::diag::{Diagnostic, Error, Result, Source};

#[derive(Parser)]
#[grammar = "../grammar/rules.pest"]
struct RulesParser;

/// A quoted string as written: the text between the quotes, escapes and
/// all, and the offset of its first character.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StringLit(pub Word);

/// Why a string's escapes do not decode: the offset of the backslash and
/// the character after it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BadEscape {
    pub offset: usize,
    pub found: char,
}

impl StringLit {
    /// The string's value: `\"`, `\\` and `\t` decoded.
    pub fn decode(&self) -> std::result::Result<String, BadEscape> {
        let mut out = String::new();
        let mut chars = self.0.text.char_indices();
        while let Some((_, c)) = chars.next() {
            if c != '\\' {
                out.push(c);
                continue;
            }
            match chars.next() {
                Some((_, '"')) => out.push('"'),
                Some((_, '\\')) => out.push('\\'),
                Some((_, 't')) => out.push('\t'),
                Some((i, found)) => {
                    return Err(BadEscape {
                        offset: self.0.offset + i - 1,
                        found,
                    })
                }
                None => unreachable!("the grammar pairs every backslash"),
            }
        }
        Ok(out)
    }
}

/// One line of the header; `at` is where the line's keyword starts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum HeaderLine {
    /// `lrc-rules VERSION`.
    Magic { version: Word },
    /// `name "..."`.
    Name { at: usize, name: StringLit },
    /// `window SIZE`.
    Window { at: usize, size: Word },
    /// `combine TEXT` (the text trimmed at the end).
    Combine { at: usize, text: Word },
    /// `meta KEY "VALUE"`.
    Meta { key: Word, value: StringLit },
}

/// The header: where it starts and its lines in file order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HeaderAst {
    pub offset: usize,
    pub lines: Vec<HeaderLine>,
}

/// One rule as drawn: `rule NAME -> ACTION` and its picture rows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RuleAst {
    /// Comment lines above the rule, without `//` and one leading space.
    pub comment: Vec<String>,
    /// Where the head line starts (its indentation included) and ends.
    pub head: (usize, usize),
    pub name: Word,
    /// The word after `->`, if any.
    pub action: Option<Word>,
    /// The picture rows, without their indentation.
    pub rows: Vec<Word>,
}

/// A whole `.lr` file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RulesFileAst {
    /// The file comment (above the header).
    pub comment: Vec<String>,
    pub header: HeaderAst,
    pub rules: Vec<RuleAst>,
}

/// Parses a `.lr` file into its AST. Only a text that is not made of the
/// language's lines is an error here.
pub fn parse(source: &Source) -> Result<RulesFileAst> {
    let mut pairs = RulesParser::parse(Rule::file, &source.text)
        .map_err(|e| Error::from(syntax_error(source, &e)))?;
    let file = pairs.next().expect("the file rule matched");
    let mut comment = Vec::new();
    let mut header = None;
    let mut rules = Vec::new();
    for pair in file.into_inner() {
        match pair.as_rule() {
            Rule::comment => comment.push(comment_text(pair)),
            Rule::header => header = Some(header_ast(pair)),
            Rule::rule => rules.push(rule_ast(pair)),
            _ => {}
        }
    }
    Ok(RulesFileAst {
        comment,
        header: header.expect("the grammar requires a header"),
        rules,
    })
}

fn word(p: Pair<'_, Rule>) -> Word {
    Word {
        text: p.as_str().to_string(),
        offset: p.as_span().start(),
    }
}

fn string_lit(p: Pair<'_, Rule>) -> StringLit {
    StringLit(word(p.into_inner().next().expect("a string has an inside")))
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

fn header_ast(pair: Pair<Rule>) -> HeaderAst {
    let offset = pair.as_span().start();
    let mut lines = Vec::new();
    for line in pair.into_inner() {
        let at = line.as_span().start();
        let kind = line.as_rule();
        let mut parts = line.into_inner();
        let mut next = || parts.next().expect("the grammar gives the line its parts");
        lines.push(match kind {
            Rule::magic => HeaderLine::Magic {
                version: word(next()),
            },
            Rule::name_line => HeaderLine::Name {
                at,
                name: string_lit(next()),
            },
            Rule::window_line => HeaderLine::Window {
                at,
                size: word(next()),
            },
            Rule::combine_line => {
                let mut text = word(next());
                text.text.truncate(text.text.trim_end().len());
                HeaderLine::Combine { at, text }
            }
            Rule::meta_line => HeaderLine::Meta {
                key: word(next()),
                value: string_lit(next()),
            },
            _ => continue,
        });
    }
    HeaderAst { offset, lines }
}

fn rule_ast(pair: Pair<Rule>) -> RuleAst {
    let mut comment = Vec::new();
    let mut head = None;
    let mut rows = Vec::new();
    for part in pair.into_inner() {
        match part.as_rule() {
            Rule::comment => comment.push(comment_text(part)),
            Rule::rule_head => head = Some(part),
            Rule::row => rows.push(word(part.into_inner().next().expect("a row has text"))),
            _ => {}
        }
    }
    let head = head.expect("a rule has a head");
    let span = (head.as_span().start(), head.as_span().end());
    let mut words = head.into_inner();
    let name = word(words.next().expect("a rule has a name"));
    let action = words.next().map(word);
    RuleAst {
        comment,
        head: span,
        name,
        action,
        rows,
    }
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
    let header_started =
        crate::diag::lines(before).any(|(_, l)| l.trim_start().starts_with("lrc-rules"));
    let mut offset = offset;
    if offset >= source.text.len() && header_started {
        // Failing at the end: point at the last line that says something.
        let trimmed = source.text.trim_end();
        offset = trimmed.rfind(['\n', '\r']).map_or(0, |i| i + 1);
        offset += trimmed[offset..].len() - trimmed[offset..].trim_start().len();
    }
    let line_text = crate::diag::lines(&source.text[offset..])
        .next()
        .map_or("", |(_, l)| l)
        .trim();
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ast_keeps_every_word_and_where_it_starts() {
        let text = "// file\nlrc-rules 1\nname \"a\\\"b\"\nwindow 9x9\ncombine anything  \nmeta k \"v\"\n\n// why\nrule 1bad -> UP\n  ? ? ?\n  nonsense\n";
        let ast = parse(&Source::new("t.lr", text)).unwrap();
        assert_eq!(ast.comment, ["file"]);
        let [HeaderLine::Magic { version }, HeaderLine::Name { name, .. }, HeaderLine::Window { size, .. }, HeaderLine::Combine { text: combine, .. }, HeaderLine::Meta { key, value }] =
            ast.header.lines.as_slice()
        else {
            panic!("five header lines: {:?}", ast.header.lines)
        };
        assert_eq!((version.text.as_str(), version.offset), ("1", 18));
        assert_eq!(name.decode().unwrap(), "a\"b");
        assert_eq!(size.text, "9x9");
        assert_eq!(combine.text, "anything");
        assert_eq!(
            (key.text.as_str(), value.decode().unwrap().as_str()),
            ("k", "v")
        );
        // Meaning is not this layer's business: a bad name, action and
        // picture all parse.
        let [rule] = ast.rules.as_slice() else {
            panic!("one rule")
        };
        assert_eq!(rule.comment, ["why"]);
        assert_eq!(rule.name.text, "1bad");
        assert_eq!(rule.action.as_ref().unwrap().text, "UP");
        let rows: Vec<_> = rule.rows.iter().map(|r| r.text.as_str()).collect();
        assert_eq!(rows, ["? ? ?", "nonsense"]);
        assert_eq!(rule.rows[0].offset, text.find("? ? ?").unwrap());
    }

    #[test]
    fn strings_decode_their_escapes_or_say_where_they_fail() {
        let lit = |s: &str| {
            StringLit(Word {
                text: s.into(),
                offset: 10,
            })
        };
        assert_eq!(lit(r"a\tb\\").decode().unwrap(), "a\tb\\");
        assert_eq!(
            lit(r"ab\q").decode(),
            Err(BadEscape {
                offset: 12,
                found: 'q'
            })
        );
    }
}
