//! The demonstration language (`grammar/demo.pest`) parsed into a plain AST.
//!
//! This layer checks only the shape of the text: keywords, picture rows,
//! moves as two words. Everything with a meaning (which letters name
//! modules, which words are directions, what a picture draws, whether a move
//! is legal) is the checker's job in `crate::demo`, so that its messages can
//! say exactly what is wrong and where. Every AST item keeps the byte offset
//! where it starts.

use pest::iterators::Pair;
use pest::Parser;

use crate::diag::{Result, Source};

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/demo.pest"]
struct DemoParser;

pub use super::Word;

/// A drawn picture: its rows, north first, with leading spaces removed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Picture {
    pub offset: usize,
    pub rows: Vec<Word>,
}

/// One move line: `A NE`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MoveLine {
    pub module: Word,
    pub direction: Word,
}

/// What follows the start picture, in order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Step {
    Move(MoveLine),
    /// `A decides NE`: a label without a move.
    Decide(MoveLine),
    /// A checkpoint: the world as the demonstrator expects it here; the
    /// offset is that of the `check` keyword.
    Check {
        offset: usize,
        picture: Picture,
    },
}

/// One `demo NAME … end` block.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DemoAst {
    pub name: Word,
    pub start: Picture,
    pub steps: Vec<Step>,
    /// The offset of `cycle`, when the demonstration declares itself one
    /// cycle of a periodic gait.
    pub cycle: Option<usize>,
    /// Whether the demonstration declares `decisions only` (its moves
    /// infer no STAY for their neighbours).
    pub decisions_only: bool,
    /// Whether it declares `corrections` (as `decisions only`, and each
    /// label supersedes the set's other labels of its window).
    pub corrections: bool,
}

/// A world file: an optional goal, then a lone picture or demonstrations.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WorldFileAst {
    /// The word after `goal`, unchecked (the checker says why it is not a
    /// positive integer).
    pub goal: Option<Word>,
    pub body: WorldBody,
}

/// What a world file draws.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum WorldBody {
    Picture(Picture),
    Demos(Vec<DemoAst>),
}

/// A file's `taught by` header: who wrote it, when lrc did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TaughtByAst {
    /// The teacher as written (a file path or `builtin:NAME`).
    pub teacher: Word,
    /// The word after `round`, digits only.
    pub round: Option<Word>,
    /// The rest of the `command` line, as written.
    pub command: Option<Word>,
}

/// A file's `asked by` header: people's answers to the questions of a
/// tool. The same shape as [`TaughtByAst`]: `teacher` holds the asker (the
/// rest of its line, trimmed).
pub type AskedByAst = TaughtByAst;

/// A `.demo` file: its author header, if any, and its demonstrations.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DemoFileAst {
    pub taught_by: Option<TaughtByAst>,
    /// An `asked by` header (a file has this one or `taught by`, not both).
    pub asked_by: Option<AskedByAst>,
    pub demos: Vec<DemoAst>,
}

/// Parses a `.demo` file.
pub fn parse_demo_file(source: &Source) -> Result<DemoFileAst> {
    let mut pairs = DemoParser::parse(Rule::demo_file, &source.text)
        .map_err(|e| super::pest_diagnostic(source, e, describe))?;
    let file = pairs.next().expect("the grammar yields one demo_file");
    let mut out = DemoFileAst {
        taught_by: None,
        asked_by: None,
        demos: Vec::new(),
    };
    for p in file.into_inner() {
        match p.as_rule() {
            Rule::taught_by => out.taught_by = Some(taught_by(p)),
            Rule::asked_by => out.asked_by = Some(taught_by(p)),
            Rule::demo => out.demos.push(demo(p)),
            _ => {}
        }
    }
    Ok(out)
}

fn taught_by(p: Pair<'_, Rule>) -> TaughtByAst {
    let mut out = TaughtByAst {
        teacher: Word {
            text: String::new(),
            offset: 0,
        },
        round: None,
        command: None,
    };
    for q in p.into_inner() {
        match q.as_rule() {
            Rule::teacher => out.teacher = word(q),
            Rule::asker => {
                let mut w = word(q);
                w.text = w.text.trim_end().to_string();
                out.teacher = w;
            }
            Rule::round_line => out.round = Some(word(only(q, Rule::round))),
            Rule::command_line => {
                let mut w = word(only(q, Rule::command));
                w.text = w.text.trim_end().to_string();
                out.command = Some(w);
            }
            _ => {}
        }
    }
    out
}

/// Parses a world file: an optional `goal N` line, then one picture or a
/// demonstration file.
pub fn parse_world_file(source: &Source) -> Result<WorldFileAst> {
    let mut pairs = DemoParser::parse(Rule::world_file, &source.text)
        .map_err(|e| super::pest_diagnostic(source, e, describe))?;
    let file = pairs.next().expect("the grammar yields one world_file");
    let mut goal = None;
    let mut demos = Vec::new();
    for p in file.into_inner() {
        match p.as_rule() {
            Rule::goal_line => goal = Some(word(only(p, Rule::goal_value))),
            Rule::picture => {
                return Ok(WorldFileAst {
                    goal,
                    body: WorldBody::Picture(picture(p)),
                })
            }
            Rule::demo => demos.push(demo(p)),
            _ => {}
        }
    }
    Ok(WorldFileAst {
        goal,
        body: WorldBody::Demos(demos),
    })
}

fn describe(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        // A whole file that fails at its first byte is named by its rule.
        Rule::demo_file | Rule::demo => "`demo NAME`",
        Rule::world_file => "`goal N`, a picture or `demo NAME`",
        Rule::goal_line | Rule::goal_value => "`goal` and a number of cells",
        Rule::demo_name => "a demonstration name",
        Rule::end_kw => "`end`",
        Rule::start => "`start` and a picture",
        Rule::check => "`check` and a picture",
        Rule::cycle => "`cycle`",
        Rule::decisions_only => "`decisions only`",
        Rule::taught_by => "`taught by TEACHER`",
        Rule::asked_by => "`asked by ASKER`",
        Rule::asker => "who asked (`lrc teach --ask`)",
        Rule::teacher => "the teacher (a rule table, a model or builtin:NAME)",
        Rule::round_line | Rule::round => "`round N`",
        Rule::command_line | Rule::command => "`command` and the command line",
        Rule::corrections => "`corrections`",
        Rule::picture | Rule::row => "a picture row (`o`, `A`-`Z`, `#`, `.`, `=`)",
        Rule::move_line | Rule::module => "a move (`A NE`)",
        Rule::decide_line => "a decision (`A decides NE`)",
        Rule::direction => "a direction (N, NE, E, SE, S, SW, W, NW)",
        Rule::line_end => "the end of the line",
        Rule::EOI => "the end of the file",
        _ => return None,
    })
}

fn word(p: Pair<'_, Rule>) -> Word {
    Word {
        text: p.as_str().to_string(),
        offset: p.as_span().start(),
    }
}

fn picture(p: Pair<'_, Rule>) -> Picture {
    let offset = p.as_span().start();
    let rows = p
        .into_inner()
        .filter(|q| q.as_rule() == Rule::row)
        .map(word)
        .collect();
    let mut pic = Picture { offset, rows };
    // The span starts at the row's indentation; point at the first row.
    if let Some(first) = pic.rows.first() {
        pic.offset = first.offset;
    }
    pic
}

/// The one inner pair of `rule` (the grammar guarantees it).
fn only(p: Pair<'_, Rule>, rule: Rule) -> Pair<'_, Rule> {
    p.into_inner()
        .find(|q| q.as_rule() == rule)
        .expect("the grammar guarantees the inner pair")
}

fn demo(p: Pair<'_, Rule>) -> DemoAst {
    let mut inner = p.into_inner().filter(|q| q.as_rule() != Rule::line_end);
    let name = word(inner.next().expect("demo has a name"));
    let mut start_pair = inner.next().expect("demo has a start");
    let decisions_only = start_pair.as_rule() == Rule::decisions_only;
    let corrections = start_pair.as_rule() == Rule::corrections;
    if decisions_only || corrections {
        start_pair = inner.next().expect("demo has a start");
    }
    let start = picture(only(start_pair, Rule::picture));
    let mut steps = Vec::new();
    let mut cycle = None;
    for q in inner {
        match q.as_rule() {
            Rule::cycle => cycle = Some(q.as_span().start()),
            Rule::move_line | Rule::decide_line => {
                let decide = q.as_rule() == Rule::decide_line;
                let mut w = q.into_inner().filter(|q| q.as_rule() != Rule::line_end);
                let module = word(w.next().expect("move has a module"));
                let direction = word(w.next().expect("move has a direction"));
                let line = MoveLine { module, direction };
                steps.push(if decide {
                    Step::Decide(line)
                } else {
                    Step::Move(line)
                });
            }
            Rule::check => {
                let offset = q.as_span().start();
                let pic = picture(only(q, Rule::picture));
                steps.push(Step::Check {
                    offset,
                    picture: pic,
                });
            }
            _ => {}
        }
    }
    DemoAst {
        name,
        start,
        steps,
        cycle,
        decisions_only,
        corrections,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Vec<DemoAst>> {
        parse_demo_file(&Source::new("t.demo", text)).map(|f| f.demos)
    }

    #[test]
    fn a_demonstration_parses_into_pictures_and_moves() {
        let text = "// a comment\ndemo two\n  start\n    AB // trailing\n    ==\n  A NE\n  check\n    .A\n    .B\n    ==\nend\n";
        let demos = parse(text).unwrap();
        assert_eq!(demos.len(), 1);
        let d = &demos[0];
        assert_eq!(d.name.text, "two");
        let rows: Vec<_> = d.start.rows.iter().map(|r| r.text.as_str()).collect();
        assert_eq!(rows, ["AB", "=="]);
        assert_eq!(d.steps.len(), 2);
        let Step::Move(m) = &d.steps[0] else {
            panic!("a move first")
        };
        assert_eq!(
            (m.module.text.as_str(), m.direction.text.as_str()),
            ("A", "NE")
        );
        assert_eq!(m.module.offset, text.find("A NE").unwrap());
        let Step::Check { offset, picture } = &d.steps[1] else {
            panic!("then a check")
        };
        assert_eq!(*offset, text.find("check").unwrap());
        assert_eq!(picture.rows.len(), 3);
    }

    #[test]
    fn a_taught_file_names_its_teacher_round_and_command() {
        let text = "// lrc wrote this\ntaught by rules/eastward.lr\n  round 2\n  command lrc teach demos/ -o out/  \n\ndemo a\nstart\no\nend\n";
        let f = parse_demo_file(&Source::new("t.demo", text)).unwrap();
        let t = f.taught_by.unwrap();
        assert_eq!(t.teacher.text, "rules/eastward.lr");
        assert_eq!(t.teacher.offset, text.find("rules/").unwrap());
        assert_eq!(t.round.unwrap().text, "2");
        assert_eq!(t.command.unwrap().text, "lrc teach demos/ -o out/");
        assert_eq!(f.demos.len(), 1);
        // Round and command are optional; a file without the header is
        // people's.
        let f = parse_demo_file(&Source::new("t.demo", "taught by builtin:planner\n")).unwrap();
        assert_eq!(f.taught_by.unwrap().round, None);
        let f = parse_demo_file(&Source::new("t.demo", "demo a\nstart\no\nend\n")).unwrap();
        assert_eq!(f.taught_by, None);
        // The header comes first or not at all.
        let err = parse_demo_file(&Source::new(
            "t.demo",
            "demo a\nstart\no\nend\ntaught by x\n",
        ))
        .unwrap_err()
        .to_string();
        assert!(err.starts_with("t.demo:5:1: error: syntax error"), "{err}");
    }

    #[test]
    fn an_asked_file_names_its_asker_round_and_command() {
        let text = "asked by lrc teach --ask  // people answered\n  round 3\n  command lrc teach d/ --ask\n\ndemo a\nstart\no\nend\n";
        let f = parse_demo_file(&Source::new("t.demo", text)).unwrap();
        assert_eq!(f.taught_by, None);
        let a = f.asked_by.unwrap();
        assert_eq!(a.teacher.text, "lrc teach --ask");
        assert_eq!(a.round.unwrap().text, "3");
        assert_eq!(a.command.unwrap().text, "lrc teach d/ --ask");
        // One header at most.
        assert!(parse_demo_file(&Source::new(
            "t.demo",
            "asked by x\ntaught by y\ndemo a\nstart\no\nend\n"
        ))
        .is_err());
    }

    #[test]
    fn cycle_closes_the_moves() {
        let text = "demo a\nstart\n AB\n ==\nA NE\ncycle // again\nend\n";
        let demos = parse(text).unwrap();
        assert_eq!(demos[0].cycle, Some(text.find("cycle").unwrap()));
        assert_eq!(demos[0].steps.len(), 1);
        assert_eq!(parse("demo a\nstart\n o\nend\n").unwrap()[0].cycle, None);
        let err = parse("demo a\nstart\n AB\n ==\ncycle\nA NE\nend\n")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("t.demo:6:1: error: syntax error"), "{err}");
    }

    #[test]
    fn several_demonstrations_and_no_final_newline() {
        let demos = parse("demo a\nstart\no\nend\n\ndemo b\nstart\no\nend").unwrap();
        let names: Vec<_> = demos.iter().map(|d| d.name.text.as_str()).collect();
        assert_eq!(names, ["a", "b"]);
        assert_eq!(parse("  // nothing\n\n").unwrap(), vec![]);
    }

    #[test]
    fn syntax_errors_are_located() {
        let err = parse("demo a\nstart\no\nA B C\nend\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with(
                "t.demo:4:5: error: syntax error: expected the end of the line, found `C`"
            ),
            "{err}"
        );
        let err = parse("demo a\n  o\nend\n").unwrap_err().to_string();
        assert!(err.starts_with("t.demo:2:3: error: syntax error"), "{err}");
    }

    #[test]
    fn a_world_file_is_a_picture_or_demonstrations() {
        let w = parse_world_file(&Source::new("w", "// world\n.o\noo\n==\n")).unwrap();
        assert!(w.goal.is_none());
        assert!(matches!(w.body, WorldBody::Picture(p) if p.rows.len() == 3));
        let w = parse_world_file(&Source::new("w", "demo a\nstart\no\nend\n")).unwrap();
        assert!(matches!(w.body, WorldBody::Demos(d) if d.len() == 1));
    }

    #[test]
    fn a_world_file_may_open_with_a_goal() {
        let text = "// far\n  goal 12 // cells\n\n.o\noo\n==\n";
        let w = parse_world_file(&Source::new("w", text)).unwrap();
        let goal = w.goal.unwrap();
        assert_eq!(goal.text, "12");
        assert_eq!(goal.offset, text.find("12").unwrap());
        assert!(matches!(w.body, WorldBody::Picture(p) if p.rows.len() == 3));
        // The word is checked later; a goal alone draws nothing.
        let w = parse_world_file(&Source::new("w", "goal -3\no\n")).unwrap();
        assert_eq!(w.goal.unwrap().text, "-3");
        assert!(parse_world_file(&Source::new("w", "goal 4\n")).is_err());
        assert!(parse_world_file(&Source::new("w", "o\ngoal 4\n")).is_err());
    }
}
