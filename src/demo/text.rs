//! Demonstrations as canonical text: what `lrc demos fmt` prints and what
//! `lrc studio` saves.
//!
//! A key design decision is that there is one printer, [`print`], of one
//! value, [`DemoText`]: `lrc demos fmt` reads a checked file into
//! `DemoText`s and prints them, and the studio builds its `DemoText` from
//! the clicks and prints it the same way, so a demonstration made by
//! clicking is byte for byte the file `lrc demos fmt` makes of the same
//! moves typed by hand. Pictures are redrawn by [`super::draw`] (the
//! world's whole extent from x = 0, the floor line included), keywords and
//! moves indented by two spaces and picture rows by four, one blank line
//! between demonstrations. Comments are kept: a comment on a line of its
//! own stays above the item that follows it, a comment at the end of a
//! line moves above that line's item (a picture row's above the picture's
//! keyword), and the file's opening comments keep one blank line after
//! them when they had one.

use std::collections::BTreeMap;

use crate::diag::{Result, Source};
use crate::lattice::{Label, Pos, World};
use crate::syntax::demo::{self as ast, Step};

use super::picture;

/// How a demonstration's labels are read (the line before `start`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Kind {
    /// A plain demonstration: moves label their movers, and the neighbours
    /// of a vacated cell STAY.
    #[default]
    Plain,
    /// `decisions only`.
    DecisionsOnly,
    /// `corrections`.
    Corrections,
}

/// One line after the start picture.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TextStep {
    /// `A NE`.
    Move { module: char, dir: Label },
    /// `A decides NE` (or `A decides STAY`).
    Decide { module: char, label: Label },
    /// `check` and the world expected here, named modules by their letters.
    Check {
        world: World,
        names: BTreeMap<char, Pos>,
    },
}

/// A demonstration as text: everything [`print`] writes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DemoText {
    pub name: String,
    pub kind: Kind,
    pub start: World,
    /// The letters of the start picture and where they stand.
    pub names: BTreeMap<char, Pos>,
    pub steps: Vec<TextStep>,
    /// Ends in `cycle`.
    pub cycle: bool,
}

/// A whole file: its `taught by` header (as [`super::Author::header`]
/// writes it) or `asked by` header ([`super::AskedBy::header`]) and its
/// demonstrations.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FileText {
    pub header: Option<String>,
    pub demos: Vec<DemoText>,
}

/// One printed line and the source offset of the item it prints (for
/// placing comments); `None` for lines that belong to the item before.
struct Line {
    anchor: Option<usize>,
    indent: usize,
    text: String,
}

/// The canonical text of `file`.
pub fn print(file: &FileText) -> String {
    render(&lines(file, None), &[])
}

/// A `.demo` file in canonical form (`lrc demos fmt`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Formatted {
    /// The canonical text.
    pub text: String,
    /// Whether the source already was exactly that text.
    pub canonical: bool,
}

/// Checks `source` as `lrc demos check` does (a broken file is its
/// diagnostics) and prints it in canonical form, comments kept.
pub fn format(source: &Source) -> Result<Formatted> {
    super::check_file(source, 0)?;
    let parsed = ast::parse_demo_file(source)?;
    let mut file = FileText::default();
    let mut anchors = Vec::new();
    if let Some(t) = &parsed.taught_by {
        let round = t.round.as_ref().and_then(|w| w.text.parse::<u32>().ok());
        let command = t.command.as_ref().map(|c| c.text.as_str());
        file.header = Some(super::Author::header(&t.teacher.text, round, command));
        anchors.push(t.teacher.offset);
    }
    if let Some(a) = &parsed.asked_by {
        let round = a.round.as_ref().and_then(|w| w.text.parse::<u32>().ok());
        let command = a.command.as_ref().map(|c| c.text.as_str());
        file.header = Some(super::AskedBy::header(&a.teacher.text, round, command));
        anchors.push(a.teacher.offset);
    }
    for d in &parsed.demos {
        let (demo, offsets) = from_ast(source, d)?;
        file.demos.push(demo);
        anchors.extend(offsets);
    }
    let text = render(&lines(&file, Some(&anchors)), &comments(source));
    let canonical = text == source.text;
    Ok(Formatted { text, canonical })
}

/// A checked demonstration's AST as a [`DemoText`], and the offsets of its
/// items in the order [`lines`] prints them.
fn from_ast(source: &Source, d: &ast::DemoAst) -> Result<(DemoText, Vec<usize>)> {
    let start = picture::read(source, &d.start).map_err(|e| *e)?;
    let mut offsets = vec![d.name.offset, d.start.offset];
    let mut steps = Vec::new();
    for step in &d.steps {
        match step {
            Step::Move(m) | Step::Decide(m) => {
                let module = m.module.text.chars().next().unwrap_or('A');
                let label: Label = m.direction.text.parse().unwrap_or(Label::Stay);
                offsets.push(m.module.offset);
                steps.push(match step {
                    Step::Move(_) => TextStep::Move { module, dir: label },
                    _ => TextStep::Decide { module, label },
                });
            }
            Step::Check { offset, picture: p } => {
                let drawn = picture::read(source, p).map_err(|e| *e)?;
                offsets.push(*offset);
                steps.push(TextStep::Check {
                    world: drawn.world,
                    names: drawn.names,
                });
            }
        }
    }
    if let Some(c) = d.cycle {
        offsets.push(c);
    }
    let kind = if d.corrections {
        Kind::Corrections
    } else if d.decisions_only {
        Kind::DecisionsOnly
    } else {
        Kind::Plain
    };
    let demo = DemoText {
        name: d.name.text.clone(),
        kind,
        start: start.world,
        names: start.names,
        steps,
        cycle: d.cycle.is_some(),
    };
    Ok((demo, offsets))
}

/// The printed lines; `anchors` (from [`format`]) gives each item's source
/// offset, in print order.
fn lines(file: &FileText, anchors: Option<&[usize]>) -> Vec<Line> {
    let mut out = Vec::new();
    let mut next = 0;
    let mut anchor = || {
        let a = anchors.and_then(|a| a.get(next).copied());
        next += 1;
        a
    };
    let push = |out: &mut Vec<Line>, anchor: Option<usize>, indent: usize, text: String| {
        out.push(Line {
            anchor,
            indent,
            text,
        })
    };
    if let Some(header) = &file.header {
        let a = anchor();
        for (i, l) in header.lines().enumerate() {
            push(&mut out, if i == 0 { a } else { None }, 0, l.to_string());
        }
        push(&mut out, None, 0, String::new());
    }
    for (i, d) in file.demos.iter().enumerate() {
        if i > 0 {
            push(&mut out, None, 0, String::new());
        }
        push(&mut out, anchor(), 0, format!("demo {}", d.name));
        match d.kind {
            Kind::Plain => {}
            Kind::DecisionsOnly => push(&mut out, None, 2, "decisions only".to_string()),
            Kind::Corrections => push(&mut out, None, 2, "corrections".to_string()),
        }
        push(&mut out, anchor(), 2, "start".to_string());
        for row in super::draw(&d.start, &d.names).lines() {
            push(&mut out, None, 4, row.to_string());
        }
        for step in &d.steps {
            let a = anchor();
            match step {
                TextStep::Move { module, dir } => push(&mut out, a, 2, format!("{module} {dir}")),
                TextStep::Decide { module, label } => {
                    push(&mut out, a, 2, format!("{module} decides {label}"))
                }
                TextStep::Check { world, names } => {
                    push(&mut out, a, 2, "check".to_string());
                    for row in super::draw(world, names).lines() {
                        push(&mut out, None, 4, row.to_string());
                    }
                }
            }
        }
        if d.cycle {
            push(&mut out, anchor(), 2, "cycle".to_string());
        }
        push(&mut out, None, 0, "end".to_string());
    }
    out
}

/// A comment of the source: where it starts, its text after `//`, whether
/// it has a line of its own, and whether a blank line follows it.
struct Comment {
    offset: usize,
    text: String,
    own_line: bool,
    blank_after: bool,
}

/// Every comment of a demonstration file, in order. `//` starts a comment
/// anywhere but on a `command` line of the header, which runs to its end.
fn comments(source: &Source) -> Vec<Comment> {
    let text = &source.text;
    let mut out: Vec<Comment> = Vec::new();
    let mut offset = 0;
    let all: Vec<&str> = text.split_inclusive('\n').collect();
    for (i, raw) in all.iter().enumerate() {
        let line = raw.trim_end_matches(['\n', '\r']);
        let trimmed = line.trim_start();
        let is_command = trimmed.starts_with("command ") || trimmed.starts_with("command\t");
        if let (false, Some(at)) = (is_command, line.find("//")) {
            let next_blank = all
                .get(i + 1)
                .is_some_and(|n| n.trim_end_matches(['\n', '\r']).trim().is_empty());
            out.push(Comment {
                offset: offset + at,
                text: line[at + 2..].trim_end().to_string(),
                own_line: line[..at].trim().is_empty(),
                blank_after: next_blank,
            });
        }
        offset += raw.len();
    }
    out
}

/// Joins the lines, each comment above the item it belongs to.
fn render(lines: &[Line], comments: &[Comment]) -> String {
    let anchored: Vec<(usize, usize)> = lines
        .iter()
        .enumerate()
        .filter_map(|(i, l)| l.anchor.map(|a| (a, i)))
        .collect();
    // For each comment, the line it goes above (`lines.len()`: the end).
    let mut above: BTreeMap<usize, Vec<&Comment>> = BTreeMap::new();
    for c in comments {
        let line = if c.own_line {
            anchored.iter().find(|(a, _)| *a > c.offset).map(|&(_, i)| i)
        } else {
            anchored
                .iter()
                .rev()
                .find(|(a, _)| *a <= c.offset)
                .map(|&(_, i)| i)
        };
        above
            .entry(line.unwrap_or(lines.len()))
            .or_default()
            .push(c);
    }
    let mut out = String::new();
    let write_comments = |out: &mut String, at: usize, indent: usize| {
        for (k, c) in above.get(&at).into_iter().flatten().enumerate() {
            out.push_str(&" ".repeat(indent));
            out.push_str("//");
            out.push_str(&c.text);
            out.push('\n');
            // The file's opening comments keep their blank line.
            let last = k + 1 == above[&at].len();
            if at == 0 && last && c.blank_after {
                out.push('\n');
            }
        }
    };
    for (i, l) in lines.iter().enumerate() {
        write_comments(&mut out, i, l.indent);
        if !l.text.is_empty() {
            out.push_str(&" ".repeat(l.indent));
            out.push_str(&l.text);
        }
        out.push('\n');
    }
    write_comments(&mut out, lines.len(), 0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmt(text: &str) -> Formatted {
        format(&Source::new("t.demo", text)).unwrap()
    }

    #[test]
    fn a_canonical_file_is_left_as_it_is_and_formatting_is_idempotent() {
        let canonical = "// A square rolls.\n\ndemo sq\n  start\n    AC\n    BD\n    ==\n  // over C\n  A NE\n  A SE\n  A S\n  check\n    .C.\n    BDA\n    ===\nend\n";
        let f = fmt(canonical);
        assert_eq!(f.text, canonical);
        assert!(f.canonical);
        let messy = "// A square rolls.\n\n  demo sq\nstart\n      AC\n  BD\n  ==\n  A NE   // over C\n\n   A SE\n  A S\n check\n  .C.\n  BDA\n  ===\n end\n";
        let f = fmt(messy);
        assert!(!f.canonical);
        assert_eq!(f.text, canonical);
        assert_eq!(fmt(&f.text).text, f.text);
    }

    #[test]
    fn an_asked_by_header_is_printed_in_canonical_form() {
        let messy = "asked by   lrc teach --ask   // who asked\n round 2\n\n\ndemo a\nstart\nAo\n==\nA decides STAY\nend\n";
        let canonical = "// who asked\nasked by lrc teach --ask\n  round 2\n\ndemo a\n  start\n    Ao\n    ==\n  A decides STAY\nend\n";
        let f = fmt(messy);
        assert_eq!(f.text, canonical);
        assert!(fmt(canonical).canonical);
    }

    #[test]
    fn headers_kinds_decisions_and_cycles_are_printed() {
        let text = "taught by rules/eastward.lr\n  round 2\n  command lrc teach // not a comment\n\ndemo a\n  decisions only\n  start\n    AC\n    BD\n    ==\n  A decides STAY\n  A NE\nend\n\ndemo b\n  start\n    AC\n    BD\n    ==\n  A NE\n  A SE\n  A S\n  B N\n  B NE\n  B SE\n  cycle\nend\n";
        let f = fmt(text);
        assert_eq!(f.text, text);
        assert!(f.canonical);
    }
}
