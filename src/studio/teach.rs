//! Teaching on the page: the questions `lrc teach --ask` asks, answered by
//! clicking, written as the same people's demonstration files.
//!
//! The questions, their legal answers and refusals and the answers' text
//! are [`crate::teach::questions`], [`crate::teach::Question::choices`] and
//! [`crate::teach::answers_text`]: the page shows them and sends the
//! clicked answers back whole (the server keeps no state), and the next
//! request for questions compiles the folder again, the new file with it.

use serde::Deserialize;
use serde_json::{json, Value};

use super::world::WorldJson;
use super::{field, optional, Answer, Refusal, Studio};
use crate::lattice::{Label, Pos};
use crate::sim::{Rects, StartDefaults, StartSpec};
use crate::teach::{self, Question};

/// The most episodes one request for questions may examine.
pub const MAX_EPISODES: usize = 1000;

/// The most questions the page gets at once, and answers it may send.
pub const MAX_QUESTIONS: usize = 100;

/// The demonstrations' folder the page names, inside the studio's.
fn folder(studio: &Studio, body: &Value) -> Result<std::path::PathBuf, Refusal> {
    let relative: String = field(body, "folder")?;
    let path = studio.path(&relative)?;
    if !crate::io::is_folder(&path) {
        return Err(Refusal::bad(format!("`{relative}` is not a folder")));
    }
    Ok(path)
}

/// `/api/teach/questions {folder, rect, seeds, first_seed, per_round, c,
/// gamma}`: the folder's demonstrations compiled, the table examined on
/// the rectangles (default 2..4x2..4) under both schedulers (seeds default
/// 3), the examination's figures and the first `per_round` (default 10)
/// questions with their answers' verdicts.
pub fn questions(studio: &Studio, body: &Value) -> Answer {
    let dir = folder(studio, body)?;
    let rect: String = optional(body, "rect")?.unwrap_or_else(|| "2..4x2..4".to_string());
    let rects: Rects = rect
        .parse()
        .map_err(|e: String| Refusal::bad(format!("`rect`: {e}")))?;
    let seeds: u64 = optional(body, "seeds")?.unwrap_or(3);
    let first_seed: u64 = optional(body, "first_seed")?.unwrap_or(0);
    let per_round: usize = optional(body, "per_round")?.unwrap_or(10);
    if per_round == 0 || per_round > MAX_QUESTIONS {
        return Err(Refusal::bad(format!(
            "`per_round`: from 1 to {MAX_QUESTIONS} questions"
        )));
    }
    let exam = StartSpec {
        rects: vec![rects],
        seeds: Some(seeds),
        first_seed: Some(first_seed),
        ..StartSpec::default()
    }
    .run_matrix(&StartDefaults::TEACH)?;
    if exam.runs().len() > MAX_EPISODES {
        return Err(Refusal::bad(format!(
            "the examination would run {} episodes; the page runs at most {MAX_EPISODES}",
            exam.runs().len()
        )));
    }
    let c: f64 = optional(body, "c")?.unwrap_or(teach::ASK_C);
    let gamma: f64 = optional(body, "gamma")?.unwrap_or(teach::ASK_GAMMA);
    let cfg = teach::ask_config(exam, c, gamma, Some("lrc studio (teach view)".to_string()))?;
    let demos = crate::demo::load(&[dir])?;
    let asked = teach::questions(&demos, &cfg, &crate::progress::Silent)?;
    let given: usize = demos
        .files
        .iter()
        .enumerate()
        .filter(|(_, f)| f.asked.as_ref().is_some_and(|a| a.asker == teach::ASKER))
        .map(|(i, _)| demos.demos.iter().filter(|d| d.file == i).count())
        .sum();
    let share = |t: (usize, usize)| json!({ "success": t.0, "episodes": t.1 });
    let list: Vec<Value> = asked
        .questions
        .iter()
        .take(per_round)
        .map(question_json)
        .collect();
    Ok(json!({
        "round": asked.round,
        "answers_given": given,
        "sequential": share(asked.exam.sequential),
        "random": share(asked.exam.random),
        "hazards": asked.exam.hazards,
        "failing": asked.exam.failures.len(),
        "questions_in_all": asked.questions.len(),
        "questions": list,
        "answers_path": teach::answers_path(asked.round),
    }))
}

fn question_json(q: &Question) -> Value {
    let choices: Vec<Value> = q
        .choices()
        .iter()
        .map(|c| {
            json!({
                "label": c.label.name(),
                "to": c.to.map(|p| [p.x, p.y]),
                "legal": c.refusal.is_none(),
                "reason": c.refusal,
            })
        })
        .collect();
    json!({
        "world": WorldJson::from_world(&q.world, None),
        "at": [q.at.x, q.at.y],
        "window": q.key.to_string().lines().collect::<Vec<_>>(),
        "table": q.table.name(),
        "episodes": q.episodes,
        "failure": q.failure,
        "choices": choices,
    })
}

/// One answer as the page sends it back.
#[derive(Clone, Debug, Deserialize)]
struct AnswerJson {
    world: WorldJson,
    at: [i32; 2],
    label: String,
    #[serde(default)]
    failure: String,
    #[serde(default)]
    table: Option<String>,
    #[serde(default)]
    episodes: usize,
}

/// `/api/teach/answer {folder, round, answers, overwrite}`: the answers
/// checked (the checker's message on a refusal) and written as
/// `FOLDER/answers/round-NN.demo`, which must not exist unless
/// `"overwrite": true`.
pub fn answer(studio: &Studio, body: &Value) -> Answer {
    let dir = folder(studio, body)?;
    let relative: String = field(body, "folder")?;
    let round: u32 = field(body, "round")?;
    if !(1..=9999).contains(&round) {
        return Err(Refusal::bad("`round`: from 1 to 9999"));
    }
    let given: Vec<AnswerJson> = field(body, "answers")?;
    if given.is_empty() || given.len() > MAX_QUESTIONS {
        return Err(Refusal::bad(format!(
            "`answers`: from 1 to {MAX_QUESTIONS} answers"
        )));
    }
    let mut answers = Vec::new();
    for (i, a) in given.iter().enumerate() {
        let world = a.world.to_world()?;
        let at = Pos::new(a.at[0], a.at[1]);
        if !world.modules().contains(&at) {
            return Err(Refusal::bad(format!("answer {}: there is no module at {at}", i + 1)));
        }
        let label: Label = a.label.parse().map_err(|_| {
            Refusal::bad(format!(
                "answer {}: `{}` is not a direction (N, NE, …, NW or STAY)",
                i + 1,
                a.label
            ))
        })?;
        let mut q = Question::about(world, at, a.failure.chars().take(300).collect::<String>());
        q.episodes = a.episodes;
        if let Some(t) = a.table.as_deref().and_then(|t| t.parse().ok()) {
            q.table = t;
        }
        q.check(label)
            .map_err(|why| Refusal::bad(format!("answer {}: {why}", i + 1)))?;
        answers.push((q, label));
    }
    let text = teach::answers_text(&answers, round, Some("lrc studio (teach view)"))?;
    let name = teach::answers_path(round);
    let path = dir.join(&name);
    let overwrite: bool = optional(body, "overwrite")?.unwrap_or(false);
    if crate::io::exists(&path) && !overwrite {
        return Err(Refusal {
            status: 409,
            message: format!("`{relative}/{name}` exists; confirm to overwrite it"),
        });
    }
    if let Some(parent) = path.parent() {
        crate::io::create_folder(parent)?;
    }
    crate::io::write_atomic(&path, text.as_bytes())?;
    Ok(json!({
        "saved": format!("{}/{name}", relative.trim_end_matches('/')),
        "answers": answers.len(),
        "text": text,
    }))
}
