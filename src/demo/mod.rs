//! The demonstration checker: `.demo` files replayed under the lattice
//! model.
//!
//! Each demonstration's start picture becomes a [`World`] (checked: modules
//! above the floor, off obstacles, one 4-connected group, each letter drawn
//! once), then every move is replayed with [`check_move`] and every
//! checkpoint compared with the world at that point. A key design decision
//! is that the result keeps the world before and after each move, so the
//! training set (`crate::dataset`) and anything else downstream read
//! replayed facts and never re-run the model. The checker reports every
//! broken file and demonstration it finds (one diagnostic per
//! demonstration, at its first fault), not only the first.

mod picture;
pub mod text;

use std::collections::BTreeMap;
use std::path::PathBuf;

use sha2::{Digest, Sha256};

use crate::diag::{Diagnostic, Error, Location, Result, Source};
use crate::lattice::{check_move, render_around, Cell, Label, Pos, World};
use crate::sim::Start;
use crate::syntax::demo::{self as ast, DemoAst, Step, WorldBody};

pub use picture::draw;
pub use text::{DemoText, FileText, Kind, TextStep};

/// A demonstration file, for provenance.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DemoFile {
    /// The path as shown (as given, or as found in a given folder).
    pub path: String,
    /// The SHA-256 of the file's bytes, lowercase hex.
    pub sha256: String,
    /// Who wrote it: its `taught by` header, or people.
    pub author: Author,
    /// Its `asked by` header: people's answers to a tool's questions
    /// (`lrc teach --ask`). The author stays [`Author::People`].
    pub asked: Option<AskedBy>,
}

/// An `asked by` header: which tool asked the questions a person answered
/// in this file, in which round, and the command.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct AskedBy {
    /// Who asked, as written: `lrc teach --ask`.
    pub asker: String,
    pub round: Option<u32>,
    pub command: Option<String>,
}

impl AskedBy {
    /// The header lrc writes at the top of a file of answers.
    pub fn header(asker: &str, round: Option<u32>, command: Option<&str>) -> String {
        let taught = Author::header(asker, round, command);
        format!("asked by {}", taught.trim_start_matches("taught by "))
    }

    /// One line for reports: `asked by lrc teach --ask, round 3`.
    pub fn describe(&self) -> String {
        match self.round {
            Some(r) => format!("asked by {}, round {r}", self.asker),
            None => format!("asked by {}", self.asker),
        }
    }
}

/// Who wrote a demonstration file.
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Author {
    /// A file without a `taught by` header: people wrote it.
    #[default]
    People,
    /// lrc wrote it: the answers of a teacher.
    Taught(TaughtBy),
}

/// A `taught by` header.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TaughtBy {
    /// The teacher as written: a rule table, a model or `builtin:NAME`.
    pub teacher: String,
    /// The teaching round, when the header gives one.
    pub round: Option<u32>,
    /// The command that wrote the file, when the header gives one.
    pub command: Option<String>,
    /// Where the teacher is named (for a located error when it does not
    /// load).
    pub at: Location,
}

impl Author {
    /// The author's name in reports: `people`, or the teacher.
    pub fn name(&self) -> &str {
        match self {
            Author::People => "people",
            Author::Taught(t) => &t.teacher,
        }
    }

    /// The `taught by` header lrc writes at the top of a file it wrote
    /// (empty for people): the teacher, the round and the command.
    pub fn header(teacher: &str, round: Option<u32>, command: Option<&str>) -> String {
        let mut out = format!("taught by {teacher}\n");
        if let Some(r) = round {
            out.push_str(&format!("  round {r}\n"));
        }
        if let Some(c) = command {
            // One line: a command with a line break is cut there.
            let line: String = c
                .chars()
                .map(|ch| if ch.is_control() { ' ' } else { ch })
                .collect();
            out.push_str(&format!("  command {}\n", line.trim()));
        }
        out
    }
}

/// One replayed, legal move.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Move {
    /// The letter that names the mover.
    pub module: char,
    pub dir: Label,
    pub from: Pos,
    pub to: Pos,
    pub before: World,
    pub after: World,
    /// Where the move is written.
    pub location: Location,
}

/// A decision, `A decides NE`: the demonstrator says what this module
/// decides in the world as it is at that point. It yields one sample, moves
/// nothing, and gives no STAY to anyone else (the teaching loop records a
/// teacher's answers this way). A decided move must be legal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Decision {
    pub module: char,
    pub at: Pos,
    /// The module's window at that point.
    pub key: crate::lattice::WindowKey,
    pub label: Label,
    /// How many moves come before it.
    pub after_moves: usize,
    pub location: Location,
}

/// One checked demonstration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Demonstration {
    pub name: String,
    /// Index into [`DemoSet::files`].
    pub file: usize,
    pub start: World,
    /// The letters drawn in the start picture and where.
    pub names: BTreeMap<char, Pos>,
    pub moves: Vec<Move>,
    /// The decisions (`A decides NE`), in order.
    pub decisions: Vec<Decision>,
    /// How many checkpoints matched.
    pub checkpoints: usize,
    /// When the demonstration declares itself one cycle of a periodic gait
    /// (`cycle`): the translation that takes its start to its end.
    pub cycle: Option<Shift>,
    /// `decisions only`: every label is written out, so the moves give no
    /// STAY to the neighbours of the cells they leave (a teacher's recorded
    /// episode, each module's turn its own decision).
    pub decisions_only: bool,
    /// `corrections`: `decisions only`, and each label supersedes every
    /// other label of its window in the set (a person's reviewed
    /// correction of another demonstration).
    pub corrections: bool,
}

/// The translation of a cyclic demonstration: its end world is its start
/// world moved by `(dx, dy)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shift {
    pub dx: i32,
    pub dy: i32,
}

impl Demonstration {
    /// The move that comes after move `i` in the gait: move `i + 1`, or,
    /// after the last move of a cycle, the next cycle's first move, made by
    /// the module standing where the first mover started, translated.
    /// Returns the mover's position at that time and the direction.
    pub fn next_move(&self, i: usize) -> Option<(Pos, Label)> {
        if let Some(m) = self.moves.get(i + 1) {
            return Some((m.from, m.dir));
        }
        let shift = self.cycle?;
        let first = self.moves.first()?;
        (i + 1 == self.moves.len()).then(|| (first.from.offset(shift.dx, shift.dy), first.dir))
    }
}

/// Every demonstration of the files given, replayed and legal.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DemoSet {
    /// The files read, in the order read (folders sorted by path).
    pub files: Vec<DemoFile>,
    /// The demonstrations, file by file, in file order.
    pub demos: Vec<Demonstration>,
}

impl DemoSet {
    /// The file a demonstration came from.
    pub fn file_of(&self, demo: &Demonstration) -> &DemoFile {
        &self.files[demo.file]
    }

    /// Whether people gave demonstration `demo`'s labels: a file without a
    /// `taught by` header, or `corrections` a person reviewed and kept.
    pub fn by_people(&self, demo: usize) -> bool {
        let d = &self.demos[demo];
        d.corrections || self.author_of(d) == &Author::People
    }

    /// Who wrote the file of `demo` (people, for a set built without its
    /// files, as unit tests build them).
    pub fn author_of(&self, demo: &Demonstration) -> &Author {
        const PEOPLE: &Author = &Author::People;
        self.files.get(demo.file).map_or(PEOPLE, |f| &f.author)
    }

    /// Who demonstration `demo`'s labels are counted under: `people`, the
    /// teacher (with its round), or the teacher's corrections that people
    /// reviewed.
    pub fn author_name(&self, demo: usize) -> String {
        let d = &self.demos[demo];
        match self.author_of(d) {
            Author::People => "people".to_string(),
            Author::Taught(t) if d.corrections => {
                format!("people (reviewed corrections from {})", t.teacher)
            }
            Author::Taught(t) => match t.round {
                Some(r) => format!("{} (round {r})", t.teacher),
                None => t.teacher.clone(),
            },
        }
    }
}

/// Reads and checks the `.demo` files named by `paths` (folders are walked
/// for `*.demo` in sorted order). Every diagnostic found is returned.
pub fn load(paths: &[PathBuf]) -> Result<DemoSet> {
    let found = crate::io::collect_files(paths, "demo")?;
    if found.is_empty() {
        let shown: Vec<_> = paths.iter().map(|p| p.display().to_string()).collect();
        return Err(Error::usage(format!(
            "no .demo files in {}",
            shown.join(", ")
        )));
    }
    let mut set = DemoSet::default();
    let mut diagnostics = Vec::new();
    for path in &found {
        let source = match crate::io::read_source(path) {
            Ok(s) => s,
            Err(Error::Input(ds)) => {
                diagnostics.extend(ds);
                continue;
            }
            Err(e) => return Err(e),
        };
        let file = set.files.len();
        match file_entry(&source, file) {
            Ok((entry, demos)) => {
                set.files.push(entry);
                set.demos.extend(demos);
            }
            Err(Error::Input(ds)) => diagnostics.extend(ds),
            Err(e) => return Err(e),
        }
    }
    if diagnostics.is_empty() {
        Ok(set)
    } else {
        Err(Error::Input(diagnostics))
    }
}

/// Whether lrc wrote `source`: it parses and opens with a `taught by`
/// header (people's files have none).
pub fn is_taught(source: &Source) -> bool {
    ast::parse_demo_file(source).is_ok_and(|f| f.taught_by.is_some())
}

/// Checks the demonstrations of one source; `file` is the index they record.
pub fn check_source(source: &Source, file: usize) -> Result<Vec<Demonstration>> {
    check_file(source, file).map(|(_, demos)| demos)
}

/// Checks one source as file number `file` of a set: its entry (path,
/// hash, author, `asked by`) and its demonstrations.
pub fn file_entry(source: &Source, file: usize) -> Result<(DemoFile, Vec<Demonstration>)> {
    let (author, asked, demos) = check_headers(source, file)?;
    let entry = DemoFile {
        path: source.path.clone(),
        sha256: sha256_hex(source.file_text().as_bytes()),
        author,
        asked,
    };
    Ok((entry, demos))
}

/// Checks one source: who wrote it (its `taught by` header) and its
/// demonstrations; `file` is the index they record.
pub fn check_file(source: &Source, file: usize) -> Result<(Author, Vec<Demonstration>)> {
    check_headers(source, file).map(|(author, _, demos)| (author, demos))
}

/// A header's `round N` as a number, located when it is too large.
fn round_of(source: &Source, round: &Option<ast::Word>) -> Result<Option<u32>> {
    match round {
        None => Ok(None),
        Some(w) => Ok(Some(w.text.parse::<u32>().map_err(|_| {
            Diagnostic::at(source, w.offset, format!("round `{}` is too large", w.text))
        })?)),
    }
}

/// [`check_file`] and the file's `asked by` header.
fn check_headers(
    source: &Source,
    file: usize,
) -> Result<(Author, Option<AskedBy>, Vec<Demonstration>)> {
    let parsed = ast::parse_demo_file(source)?;
    let asked = match &parsed.asked_by {
        None => None,
        Some(a) => Some(AskedBy {
            asker: a.teacher.text.clone(),
            round: round_of(source, &a.round)?,
            command: a.command.as_ref().map(|c| c.text.clone()),
        }),
    };
    let author = match &parsed.taught_by {
        None => Author::People,
        Some(t) => {
            let round = round_of(source, &t.round)?;
            let (line, col) = source.line_col(t.teacher.offset);
            Author::Taught(TaughtBy {
                teacher: t.teacher.text.clone(),
                round,
                command: t.command.as_ref().map(|c| c.text.clone()),
                at: Location {
                    path: source.path.clone(),
                    line,
                    col,
                },
            })
        }
    };
    let asts = parsed.demos;
    if asts.is_empty() {
        return Err(Diagnostic::at(
            source,
            0,
            "the file holds no demonstration: expected `demo NAME`, a `start` picture, moves and `end`",
        )
        .into());
    }
    let mut diagnostics = Vec::new();
    let mut demos = Vec::new();
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    for d in &asts {
        if let Some(&first) = seen.get(d.name.text.as_str()) {
            let (line, _) = source.line_col(first);
            diagnostics.push(
                Diagnostic::at(
                    source,
                    d.name.offset,
                    format!("duplicate demonstration name `{}`", d.name.text),
                )
                .with_note(format!("the first `{}` is at line {line}", d.name.text)),
            );
            continue;
        }
        seen.insert(&d.name.text, d.name.offset);
        match replay(source, d, file) {
            Ok(demo) => demos.push(demo),
            Err(diag) => diagnostics.push(*diag),
        }
    }
    if diagnostics.is_empty() {
        Ok((author, asked, demos))
    } else {
        Err(Error::Input(diagnostics))
    }
}

/// A world file read and checked: the start world and, when the file sets
/// one with `goal N`, how far its centre of mass must advance for success.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WorldFile {
    pub world: World,
    /// The file's `goal`, if it has one (the simulator's default is 5).
    pub goal_dx: Option<u32>,
}

impl WorldFile {
    /// The start this file describes, named `name`: its world, with its
    /// goal when it sets one (else the simulator's default). `Err` for a
    /// world too large to simulate ([`Start::named`]).
    pub fn into_start(self, name: impl Into<String>) -> Result<Start> {
        let start = Start::named(name, self.world)?;
        Ok(match self.goal_dx {
            Some(goal) => start.with_goal_dx(goal),
            None => start,
        })
    }
}

/// The start of a world file ([`load_world`]), named by its path as the
/// user gave it: what `--world` and a folder of `.world` files read.
pub fn load_start(source: &Source) -> Result<Start> {
    load_world(source)?.into_start(source.path.clone())
}

/// The largest goal a world file may set, in cells (the simulator's bound,
/// which keeps the move budget of an episode in reach).
pub use crate::sim::MAX_GOAL_DX;

/// The start world of a world file: an optional `goal N` line (N a whole
/// number of cells, 1 to [`MAX_GOAL_DX`]), then one picture (comments
/// allowed) or a demonstration file, whose first demonstration's start
/// world is used (the whole file is checked first).
pub fn load_world(source: &Source) -> Result<WorldFile> {
    let file = ast::parse_world_file(source)?;
    let goal_dx = match &file.goal {
        None => None,
        Some(word) => Some(goal(source, word).map_err(|d| *d)?),
    };
    let world = match file.body {
        WorldBody::Picture(p) => start_world(source, &p).map_err(|d| *d)?.world,
        WorldBody::Demos(_) => {
            let demos = check_source(source, 0)?;
            demos
                .into_iter()
                .next()
                .expect("a checked demo file has a demonstration")
                .start
        }
    };
    Ok(WorldFile { world, goal_dx })
}

/// The goal word as a number of cells.
fn goal(source: &Source, word: &ast::Word) -> Result<u32, Box<Diagnostic>> {
    // Digits only: `+5` or ` 5` is not how a goal is written, though Rust
    // would parse it.
    let digits = !word.text.is_empty() && word.text.bytes().all(|b| b.is_ascii_digit());
    match word.text.parse::<u64>() {
        Ok(n) if digits && (1..=MAX_GOAL_DX as u64).contains(&n) => Ok(n as u32),
        _ => Err(Box::new(
            Diagnostic::at(
                source,
                word.offset,
                format!(
                    "the goal must be a whole number of cells from 1 to {MAX_GOAL_DX}, not `{}`",
                    word.text
                ),
            )
            .with_note("`goal N`: success once the centre of mass has advanced N cells east")
            .with_note(format!(
                "an episode may take 20 × goal × modules moves, so a goal is at most {MAX_GOAL_DX} cells"
            )),
        )),
    }
}

/// The SHA-256 of `bytes` in lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// A start picture read and checked as a start world.
fn start_world(source: &Source, p: &ast::Picture) -> Result<picture::Drawn, Box<Diagnostic>> {
    let drawn = picture::read(source, p)?;
    if drawn.world.modules().is_empty() {
        return Err(Box::new(Diagnostic::at(
            source,
            p.offset,
            "the start world has no modules",
        )));
    }
    if !drawn.world.is_connected() {
        return Err(Box::new(
            Diagnostic::at(
                source,
                p.offset,
                "the start world is disconnected: the modules must form one 4-connected group",
            )
            .with_note(format!(
                "the start world:\n{}",
                draw(&drawn.world, &drawn.names)
            )),
        ));
    }
    Ok(drawn)
}

fn replay(source: &Source, d: &DemoAst, file: usize) -> Result<Demonstration, Box<Diagnostic>> {
    let drawn = start_world(source, &d.start)?;
    let mut world = drawn.world.clone();
    let mut names = drawn.names.clone();
    let mut moves = Vec::new();
    let mut checkpoints = 0;
    let mut last = None;
    let mut decisions = Vec::new();
    for step in &d.steps {
        match step {
            Step::Decide(m) => {
                let label = if m.direction.text == "STAY" {
                    Label::Stay
                } else {
                    one_move(source, m, &world, &names, moves.len() + 1)?.dir
                };
                let letter = letter_of(source, m, &names)?;
                let at = names[&letter];
                let (line, col) = source.line_col(m.module.offset);
                decisions.push(Decision {
                    module: letter,
                    at,
                    key: world.window(at),
                    label,
                    after_moves: moves.len(),
                    location: Location {
                        path: source.path.clone(),
                        line,
                        col,
                    },
                });
            }
            Step::Move(m) => {
                let mv = one_move(source, m, &world, &names, moves.len() + 1)?;
                last = Some(m.module.offset);
                world = mv.after.clone();
                names.insert(mv.module, mv.to);
                moves.push(mv);
            }
            Step::Check { offset, picture } => {
                checkpoint(source, *offset, picture, &world, &names, moves.len())?;
                checkpoints += 1;
            }
        }
    }
    let cycle = match d.cycle {
        Some(offset) => Some(cycle_shift(
            source,
            offset,
            last,
            (&drawn.world, &drawn.names),
            (&world, &names),
        )?),
        None => None,
    };
    Ok(Demonstration {
        name: d.name.text.clone(),
        file,
        start: drawn.world,
        names: drawn.names,
        moves,
        decisions,
        checkpoints,
        cycle,
        decisions_only: d.decisions_only || d.corrections,
        corrections: d.corrections,
    })
}

/// The translation that takes `start` to `end`, for a demonstration that
/// declares `cycle` at `offset`: the modules and the listed obstacles move
/// together by one vector, not zero, and a floor only sideways (a floor
/// moved up or down is not the floor).
fn cycle_shift(
    source: &Source,
    offset: usize,
    last_move: Option<usize>,
    start: (&World, &BTreeMap<char, Pos>),
    end: (&World, &BTreeMap<char, Pos>),
) -> Result<Shift, Box<Diagnostic>> {
    let ((start, start_names), (end, names)) = (start, end);
    let fail = |what: String| {
        Box::new(
            Diagnostic::at(source, offset, format!("`cycle`: {what}"))
                .with_note(format!("the start:\n{}", draw(start, start_names)))
                .with_note(format!("the end:\n{}", draw(end, names))),
        )
    };
    if last_move.is_none() {
        return Err(fail("a cycle needs at least one move".to_string()));
    }
    // Modules are sorted by (x, y), an order translations keep, so the
    // first of each world fixes the only candidate shift.
    let (Some(a), Some(b)) = (start.modules().first(), end.modules().first()) else {
        return Err(fail("the world has no modules".to_string()));
    };
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let moved: std::collections::BTreeSet<Pos> =
        start.modules().iter().map(|p| p.offset(dx, dy)).collect();
    let moved_obstacles: std::collections::BTreeSet<Pos> =
        start.obstacles().iter().map(|p| p.offset(dx, dy)).collect();
    if &moved != end.modules() {
        let wrong: Vec<String> = moved
            .symmetric_difference(end.modules())
            .take(4)
            .map(|p| {
                if end.modules().contains(p) {
                    format!("{p} (a module in the end)")
                } else {
                    format!("{p} (empty in the end)")
                }
            })
            .collect();
        return Err(fail(format!(
            "the end is not the start translated: the start shifted by ({dx}, {dy}) (its first module onto the end's) differs from the end at {}",
            wrong.join(", ")
        )));
    }
    if (dx, dy) == (0, 0) {
        return Err(fail(
            "the end is the start itself: one cycle of a gait must move the robot".to_string(),
        ));
    }
    if &moved_obstacles != end.obstacles() || (start.has_floor() && dy != 0) {
        return Err(fail(format!(
            "the modules moved by ({dx}, {dy}) but the obstacles and the floor did not move with them, so the next cycle would not see the same world"
        )));
    }
    Ok(Shift { dx, dy })
}

/// The letter a move line names, which the start picture must have drawn.
fn letter_of(
    source: &Source,
    m: &ast::MoveLine,
    names: &BTreeMap<char, Pos>,
) -> Result<char, Box<Diagnostic>> {
    Ok(match m.module.text.chars().collect::<Vec<_>>().as_slice() {
        [c] if names.contains_key(c) => *c,
        _ => {
            let known: Vec<String> = names.keys().map(char::to_string).collect();
            let note = if known.is_empty() {
                "the start picture names no module: draw a letter `A`-`Z` instead of `o`"
                    .to_string()
            } else {
                format!("the start picture names {}", known.join(", "))
            };
            return Err(Box::new(
                Diagnostic::at(
                    source,
                    m.module.offset,
                    format!("unknown module `{}`", m.module.text),
                )
                .with_note(note),
            ));
        }
    })
}

fn one_move(
    source: &Source,
    m: &ast::MoveLine,
    world: &World,
    names: &BTreeMap<char, Pos>,
    number: usize,
) -> Result<Move, Box<Diagnostic>> {
    let letter = letter_of(source, m, names)?;
    let Some(dir) = Label::DIRECTIONS
        .into_iter()
        .find(|l| l.name() == m.direction.text)
    else {
        return Err(Box::new(
            Diagnostic::at(
                source,
                m.direction.offset,
                format!("unknown direction `{}`", m.direction.text),
            )
            .with_note("expected one of N, NE, E, SE, S, SW, W, NW (and STAY after `decides`)"),
        ));
    };
    let from = names[&letter];
    let (line, col) = source.line_col(m.module.offset);
    if let Err(why) = check_move(world, from, dir) {
        let marks = [(from, letter)];
        return Err(Box::new(
            Diagnostic::at(
                source,
                m.module.offset,
                format!("move {number} `{letter} {dir}` is illegal: {why}"),
            )
            .with_note(format!(
                "the world around {letter} before the move:\n{}",
                render_around(world, from, 3, &marks)
            )),
        ));
    }
    let mut after = world.clone();
    let to = after
        .make_move(from, dir)
        .expect("check_move passed, so the move is made");
    Ok(Move {
        module: letter,
        dir,
        from,
        to,
        before: world.clone(),
        after,
        location: Location {
            path: source.path.clone(),
            line,
            col,
        },
    })
}

fn checkpoint(
    source: &Source,
    offset: usize,
    pic: &ast::Picture,
    world: &World,
    names: &BTreeMap<char, Pos>,
    after_moves: usize,
) -> Result<(), Box<Diagnostic>> {
    let drawn = picture::read(source, pic)?;
    let mut wrong_name = None;
    for (&c, &p) in &drawn.names {
        match names.get(&c) {
            None => {
                return Err(Box::new(Diagnostic::at(
                    source,
                    drawn.name_offsets[&c],
                    format!(
                    "unknown module `{c}` in the checkpoint: the start picture does not name it"
                ),
                )))
            }
            Some(&q) if q != p => {
                wrong_name.get_or_insert((c, p, q));
            }
            Some(_) => {}
        }
    }
    let what = if drawn.world.has_floor() != world.has_floor() {
        Some("the floor differs".to_string())
    } else if drawn.world.modules() != world.modules()
        || drawn.world.obstacles() != world.obstacles()
    {
        // Every cell where the two differ, in position order.
        let mut cells: Vec<Pos> = drawn
            .world
            .modules()
            .symmetric_difference(world.modules())
            .chain(
                drawn
                    .world
                    .obstacles()
                    .symmetric_difference(world.obstacles()),
            )
            .copied()
            .collect();
        cells.sort();
        cells.dedup();
        let name = |c: Cell| match c {
            Cell::Empty => "empty",
            Cell::Module => "a module",
            Cell::Obstacle => "an obstacle",
        };
        let listed: Vec<String> = cells
            .iter()
            .take(4)
            .map(|&p| {
                format!(
                    "{p} is drawn {} but is {}",
                    name(drawn.world.cell(p)),
                    name(world.cell(p))
                )
            })
            .collect();
        let more = if cells.len() > 4 { ", …" } else { "" };
        Some(format!("{}{more}", listed.join("; ")))
    } else {
        wrong_name.map(|(c, p, q)| format!("`{c}` is drawn at {p} but is at {q}"))
    };
    match what {
        None => Ok(()),
        Some(what) => Err(Box::new(
            Diagnostic::at(
                source,
                offset,
                format!("checkpoint mismatch after move {after_moves}: {what}"),
            )
            .with_note(format!("drawn:\n{}", draw(&drawn.world, &drawn.names)))
            .with_note(format!("the world is:\n{}", draw(world, names))),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str) -> Result<Vec<Demonstration>> {
        check_source(&Source::new("t.demo", text), 0)
    }

    const SQUARE: &str = "demo sq\nstart\n  AC\n  BD\n  ==\nA NE\nA SE\nA S\ncheck\n  .C.\n  BDA\n  ===\nB N\nB NE\nB SE\ncheck\n  .CB\n  .DA\n  ===\nend\n";

    #[test]
    fn the_seed_square_replays() {
        let demos = check(SQUARE).unwrap();
        let d = &demos[0];
        assert_eq!(d.moves.len(), 6);
        assert_eq!(d.checkpoints, 2);
        let last = d.moves.last().unwrap();
        assert_eq!(
            (last.module, last.from, last.to),
            ('B', Pos::new(1, 2), Pos::new(2, 1))
        );
        assert_eq!(last.after, World::rectangle(2, 2).clone_shifted());
        assert_eq!(d.moves[0].location.line, 6);
    }

    impl World {
        fn clone_shifted(&self) -> World {
            World::new(true, self.modules().iter().map(|p| p.offset(1, 0)), []).unwrap()
        }
    }

    #[test]
    fn illegal_moves_name_the_reason_and_draw_the_world() {
        let err = check("demo a\nstart\n AB\n ==\nA E\nend\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("t.demo:5:1: error: move 1 `A E` is illegal: target occupied"),
            "{err}"
        );
        assert!(
            err.ends_with("= .......\n  = ...Ao..\n  = ======="),
            "{err}"
        );
        let err = check("demo a\nstart\n AB\n ==\nA NNE\nend\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("t.demo:5:3: error: unknown direction `NNE`"),
            "{err}"
        );
        let err = check("demo a\nstart\n AB\n ==\nC N\nend\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("t.demo:5:1: error: unknown module `C`"),
            "{err}"
        );
    }

    #[test]
    fn checkpoints_must_match() {
        let err = check("demo a\nstart\n AB\n ==\ncheck\n BA\n ==\nend\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("t.demo:5:1: error: checkpoint mismatch after move 0: `A` is drawn at (1, 0) but is at (0, 0)"),
            "{err}"
        );
        let err = check("demo a\nstart\n AB\n ==\ncheck\n oo.o\n ====\nend\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("after move 0: (3, 0) is drawn a module but is empty"),
            "{err}"
        );
    }

    #[test]
    fn start_worlds_are_checked() {
        let err = check("demo a\nstart\n o.o\n ===\nend\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("t.demo:3:2: error: the start world is disconnected"),
            "{err}"
        );
        let err = check("\n// nothing\n").unwrap_err().to_string();
        assert!(
            err.starts_with("t.demo:1:1: error: the file holds no demonstration"),
            "{err}"
        );
        let err = check("demo a\nstart\n o\nend\ndemo a\nstart\n o\nend\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("t.demo:5:6: error: duplicate demonstration name `a`"),
            "{err}"
        );
    }

    #[test]
    fn a_world_file_is_a_picture_or_the_first_start_world() {
        let w = load_world(&Source::new("w.world", "// two\n.o\noo\n==\n")).unwrap();
        assert_eq!(w.world.modules().len(), 3);
        assert_eq!(w.goal_dx, None);
        let w = load_world(&Source::new("w.demo", SQUARE)).unwrap();
        assert_eq!(w.world, World::rectangle(2, 2));
        assert!(load_world(&Source::new("w.world", "o.o\n")).is_err());
        let w = load_world(&Source::new("w.world", "goal 12\noo#\n===\n")).unwrap();
        assert_eq!(w.goal_dx, Some(12));
    }

    #[test]
    fn a_goal_is_a_positive_whole_number() {
        for bad in [
            "0",
            "-3",
            "+5",
            "05x",
            "twelve",
            "2.5",
            "1001",
            "1000000",
            "99999999999999999999",
        ] {
            let text = format!("goal {bad}\noo\n==\n");
            let err = load_world(&Source::new("w.world", &text))
                .unwrap_err()
                .to_string();
            assert!(
                err.starts_with(&format!(
                    "w.world:1:6: error: the goal must be a whole number of cells from 1 to 1000, not `{bad}`"
                )),
                "{err}"
            );
        }
    }

    #[test]
    fn sha256_is_lowercase_hex() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
