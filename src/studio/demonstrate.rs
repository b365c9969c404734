//! Demonstrating by clicking: the legal moves of a module, a demonstration
//! checked as `lrc demos check` checks it, saved in canonical form, and
//! `.demo` and `.world` files opened to step through.
//!
//! The page sends a demonstration as its start world and its steps by
//! position (`{"move": [x, y], "dir": "NE"}`, `{"decide": [x, y], "label":
//! "STAY"}`, `{"check": true}`); [`build`] letters the modules that act in
//! the order they first act (as `lrc demos record` does) and writes the
//! text the checker then reads.

use std::collections::BTreeMap;

use serde::Deserialize;
use serde_json::{json, Value};

use super::world::WorldJson;
use super::{field, optional, Answer, Refusal, Studio};
use crate::demo::text::{self, DemoText, FileText, Kind, TextStep};
use crate::diag::Source;
use crate::lattice::{check_move, Label, Pos};

/// One step as the page sends it.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub(crate) enum StepJson {
    Move { r#move: [i32; 2], dir: String },
    Decide { decide: [i32; 2], label: String },
    Check { check: bool },
}

/// A demonstration as the page sends it.
#[derive(Clone, Debug, Deserialize)]
pub(crate) struct DemoJson {
    pub name: String,
    #[serde(default)]
    pub kind: Option<String>,
    pub start: WorldJson,
    #[serde(default)]
    pub steps: Vec<StepJson>,
    #[serde(default)]
    pub cycle: bool,
}

/// The most steps a page's demonstration may hold.
const MAX_STEPS: usize = 5000;

fn label(text: &str) -> Result<Label, Refusal> {
    text.parse()
        .map_err(|_| Refusal::bad(format!("`{text}` is not a direction (N, NE, …, NW or STAY)")))
}

/// The demonstration as text, lettered, up to and including its first
/// illegal step (the checker then says why it is illegal).
pub(crate) fn build(d: &DemoJson, header: Option<String>) -> Result<FileText, Refusal> {
    let name_ok = !d.name.is_empty()
        && d.name.len() <= 100
        && d
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
    if !name_ok {
        return Err(Refusal::bad(format!(
            "`{}`: a demonstration name is letters, digits, `_`, `-` and `.`",
            d.name
        )));
    }
    if d.steps.len() > MAX_STEPS {
        return Err(Refusal::bad(format!("more than {MAX_STEPS} steps")));
    }
    let start = d.start.to_world()?;
    let kind = match d.kind.as_deref() {
        None | Some("plain") => Kind::Plain,
        Some("decisions only") => Kind::DecisionsOnly,
        Some("corrections") => Kind::Corrections,
        Some(k) => return Err(Refusal::bad(format!("`{k}` is not a kind of demonstration"))),
    };
    // Module identities: where each start module stands now.
    let mut at: BTreeMap<Pos, Pos> = start.modules().iter().map(|&p| (p, p)).collect();
    let mut letters: BTreeMap<Pos, char> = BTreeMap::new(); // start position → letter
    let mut world = start.clone();
    let mut steps = Vec::new();
    fn letter_of(
        p: Pos,
        at: &BTreeMap<Pos, Pos>,
        letters: &mut BTreeMap<Pos, char>,
    ) -> Result<char, Refusal> {
        let Some(&id) = at.get(&p) else {
            return Err(Refusal::bad(format!("there is no module at {p}")));
        };
        let next = letters.len();
        if let Some(&c) = letters.get(&id) {
            return Ok(c);
        }
        if next >= 26 {
            return Err(Refusal::bad(
                "more than 26 modules act: the demonstration language has 26 letters",
            ));
        }
        let c = (b'A' + next as u8) as char;
        letters.insert(id, c);
        Ok(c)
    }
    let names_now = |letters: &BTreeMap<Pos, char>, at: &BTreeMap<Pos, Pos>| {
        at.iter()
            .filter_map(|(&now, id)| letters.get(id).map(|&c| (c, now)))
            .collect::<BTreeMap<char, Pos>>()
    };
    let mut checks = Vec::new();
    for s in &d.steps {
        match s {
            StepJson::Move { r#move, dir } => {
                let from = Pos::new(r#move[0], r#move[1]);
                let dir = label(dir)?;
                let module = letter_of(from, &at, &mut letters)?;
                steps.push(TextStep::Move { module, dir });
                match world.make_move(from, dir) {
                    Ok(to) => {
                        let id = at.remove(&from).expect("a module stands there");
                        at.insert(to, id);
                    }
                    // The checker reports it; nothing after it is read.
                    Err(_) => break,
                }
            }
            StepJson::Decide { decide, label: l } => {
                let p = Pos::new(decide[0], decide[1]);
                let label = label(l)?;
                let module = letter_of(p, &at, &mut letters)?;
                steps.push(TextStep::Decide { module, label });
                if label != Label::Stay && check_move(&world, p, label).is_err() {
                    break;
                }
            }
            StepJson::Check { check: false } => {
                return Err(Refusal::bad("a step `{\"check\": false}` means nothing"))
            }
            // Named after the loop, with every letter of the whole
            // demonstration (as a person drawing the checkpoint would).
            StepJson::Check { check: true } => {
                checks.push((steps.len(), at.clone()));
                steps.push(TextStep::Check {
                    world: world.clone(),
                    names: BTreeMap::new(),
                });
            }
        }
    }
    for (i, at_then) in checks {
        if let TextStep::Check { names, .. } = &mut steps[i] {
            *names = names_now(&letters, &at_then);
        }
    }
    let names = letters.iter().map(|(&p, &c)| (c, p)).collect();
    Ok(FileText {
        header,
        demos: vec![DemoText {
            name: d.name.clone(),
            kind,
            start,
            names,
            steps,
            cycle: d.cycle,
        }],
    })
}

/// The demonstration's text and what the checker says of it: `ok` with
/// the end world and the labels report, or the checker's first message.
pub(crate) fn checked(file: &FileText, name: &str) -> Value {
    let text = text::print(file);
    let source = Source::new(format!("{name}.demo"), text.clone());
    match crate::demo::check_file(&source, 0) {
        Ok((author, demos)) => {
            let end = demos
                .first()
                .map(|d| d.moves.last().map_or(&d.start, |m| &m.after).clone());
            let set = crate::demo::DemoSet {
                files: vec![crate::demo::DemoFile {
                    path: source.path.clone(),
                    sha256: crate::demo::sha256_hex(text.as_bytes()),
                    author,
                    asked: None,
                }],
                demos,
            };
            let labelled = crate::dataset::LabelledSet::new(&set);
            let ts = labelled.training_set();
            json!({
                "ok": true,
                "text": text,
                "end": end.map(|w| WorldJson::from_world(&w, None)),
                "samples": ts.samples.len(),
                "report": crate::render::demos::check_report(&set, ts, labelled.relabels()),
            })
        }
        Err(crate::Error::Input(ds)) => json!({
            "ok": false,
            "text": text,
            "error": ds.first().map(|d| d.message.clone()).unwrap_or_default(),
            "rendered": crate::Error::Input(ds).to_string(),
        }),
        Err(e) => json!({ "ok": false, "text": text, "error": e.to_string() }),
    }
}

/// `/api/demo {demo}`: the demonstration checked.
pub fn check(body: &Value) -> Answer {
    let d: DemoJson = field(body, "demo")?;
    Ok(checked(&build(&d, None)?, &d.name))
}

/// `/api/save {path, demo, overwrite}`: the demonstration in canonical
/// form, written only when it checks.
pub fn save(studio: &Studio, body: &Value) -> Answer {
    let d: DemoJson = field(body, "demo")?;
    let result = checked(&build(&d, None)?, &d.name);
    if result["ok"] != json!(true) {
        return Err(Refusal::bad(format!(
            "the demonstration does not check: {}",
            result["error"].as_str().unwrap_or("")
        )));
    }
    let text = result["text"].as_str().unwrap_or("").to_string();
    super::save_text(studio, body, "demo", &text)
}

/// `/api/moves {world, at}`: each direction's target and whether the
/// module there may move to it (the reason when it may not).
pub fn moves(body: &Value) -> Answer {
    let w: WorldJson = field(body, "world")?;
    let world = w.to_world()?;
    let p: [i32; 2] = field(body, "at")?;
    let from = Pos::new(p[0], p[1]);
    let list: Vec<Value> = Label::DIRECTIONS
        .iter()
        .map(|&dir| {
            let to = from.step(dir);
            match check_move(&world, from, dir) {
                Ok(()) => json!({ "dir": dir.name(), "to": [to.x, to.y], "legal": true }),
                Err(why) => json!({
                    "dir": dir.name(), "to": [to.x, to.y], "legal": false, "reason": why.to_string()
                }),
            }
        })
        .collect();
    Ok(json!({ "moves": list }))
}

/// `/api/open {path}`: a world file's world, or a demonstration file's
/// demonstrations as start worlds and steps by position.
pub fn open(studio: &Studio, body: &Value) -> Answer {
    let relative: String = field(body, "path")?;
    let path = studio.path(&relative)?;
    let source = crate::io::read_source(&path)?;
    let _: Option<bool> = optional(body, "step")?;
    if relative.ends_with(".world") {
        let w = crate::demo::load_world(&source)?;
        return Ok(json!({
            "kind": "world",
            "world": WorldJson::from_world(&w.world, w.goal_dx),
        }));
    }
    if !relative.ends_with(".demo") {
        return Err(Refusal::bad(format!(
            "`{relative}`: the studio opens .demo and .world files"
        )));
    }
    let (author, demos) = crate::demo::check_file(&source, 0)?;
    let list: Vec<Value> = demos.iter().map(demo_json).collect();
    Ok(json!({
        "kind": "demo",
        "author": author.name(),
        "demos": list,
    }))
}

/// A checked demonstration as the page holds one.
fn demo_json(d: &crate::demo::Demonstration) -> Value {
    let mut steps = Vec::new();
    let mut decisions = d.decisions.iter().peekable();
    for (i, m) in d.moves.iter().enumerate() {
        while let Some(dec) = decisions.next_if(|dec| dec.after_moves <= i) {
            steps.push(json!({ "decide": [dec.at.x, dec.at.y], "label": dec.label.name() }));
        }
        steps.push(json!({ "move": [m.from.x, m.from.y], "dir": m.dir.name() }));
    }
    for dec in decisions {
        steps.push(json!({ "decide": [dec.at.x, dec.at.y], "label": dec.label.name() }));
    }
    let kind = if d.corrections {
        "corrections"
    } else if d.decisions_only {
        "decisions only"
    } else {
        "plain"
    };
    json!({
        "name": d.name,
        "kind": kind,
        "start": WorldJson::from_world(&d.start, None),
        "steps": steps,
        "cycle": d.cycle.is_some(),
    })
}
