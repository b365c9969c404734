//! `lrc teach DEMOS --ask`: the question loop in a terminal. The library
//! (`lrc::teach::questions`, `answers_text`) asks and writes the text; this
//! prints each question, reads the answer lines and writes each round's
//! file.

use std::io::BufRead;
use std::path::Path;
use std::process::ExitCode;

use lrc::lattice::Label;
use lrc::teach::{self, Question};

use super::{share, Args};

/// What a line of input says.
enum Reply {
    Answer(Label),
    Skip,
    Quit,
    Unknown(String),
}

fn reply(line: &str) -> Reply {
    let word = line.trim();
    match word.to_ascii_lowercase().as_str() {
        "skip" => Reply::Skip,
        "quit" => Reply::Quit,
        _ => match word.to_ascii_uppercase().parse::<Label>() {
            Ok(l) => Reply::Answer(l),
            Err(_) => Reply::Unknown(word.to_string()),
        },
    }
}

fn print_question(q: &Question, k: usize, n: usize, round: u32) {
    outln!("");
    outln!(
        "question {k} of {n} (round {round}): {} failing episodes; the first: {}",
        q.episodes,
        q.failure
    );
    outln!(
        "the table decides {} for module A here. The world:",
        q.table.name()
    );
    for line in q.picture().lines() {
        outln!("    {line}");
    }
    outln!("A's window:");
    for line in q.key.to_string().lines() {
        outln!("    {line}");
    }
    let legal: Vec<&str> = q
        .choices()
        .iter()
        .filter(|c| c.refusal.is_none())
        .map(|c| c.label.name())
        .collect();
    outln!("legal: {}", legal.join(" "));
}

pub fn run(args: &Args, exam: lrc::sim::RunMatrix) -> lrc::Result<ExitCode> {
    let folder = &args.demos[0];
    if !lrc::io::is_folder(folder) {
        return Err(lrc::Error::usage(format!(
            "--ask writes the answers under the demonstrations' folder: {} is not a folder",
            folder.display()
        )));
    }
    if args.per_round == 0 {
        return Err(lrc::Error::usage("--per-round must be at least 1"));
    }
    let person = match &args.answer_with {
        Some(t) => Some(lrc::controllers::load(t)?),
        None => None,
    };
    let cfg = teach::ask_config(
        exam,
        args.c.unwrap_or(teach::ASK_C),
        args.gamma.unwrap_or(teach::ASK_GAMMA),
        Some(crate::command_line()),
    )?;
    let mut demos = lrc::demo::load(&args.demos)?;
    lrc::controllers::check_teachers(&demos)?;
    let bars = crate::bars::Bars::from_env();
    let mut lines = std::io::stdin().lock().lines();
    let mut given = 0;
    let mut rounds = 0;
    loop {
        let asked = teach::questions(&demos, &cfg, &bars)?;
        outln!(
            "round {}: answers so far {given}, sequential {}, random {}, hazard windows {}, failing {}, questions {}",
            asked.round,
            share(asked.exam.sequential),
            share(asked.exam.random),
            asked.exam.hazards,
            asked.exam.failures.len(),
            asked.questions.len()
        );
        if asked.meets(args.target) || asked.questions.is_empty() || rounds >= args.rounds {
            if let Some(out) = &args.output {
                lrc::io::write_atomic(out, asked.compiled.text.as_bytes())?;
                outln!("wrote {} (the last round's table)", out.display());
            }
            return Ok(if asked.meets(args.target) {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            });
        }
        rounds += 1;
        let n = asked.questions.len().min(args.per_round);
        let mut answers: Vec<(Question, Label)> = Vec::new();
        let mut quit = false;
        for (k, q) in asked.questions.iter().take(n).enumerate() {
            if let Some(person) = &person {
                answers.push((q.clone(), teach::scripted_answer(&**person, q)));
                continue;
            }
            print_question(q, k + 1, n, asked.round);
            loop {
                out!("A? (a direction, STAY, skip, quit) ");
                let Some(line) = lines.next() else {
                    // End of input: the prompt's line ends here.
                    outln!("");
                    quit = true;
                    break;
                };
                let line = line.map_err(|e| lrc::Error::Io {
                    path: "stdin".to_string(),
                    message: e.to_string(),
                })?;
                match reply(&line) {
                    Reply::Quit => quit = true,
                    Reply::Skip => {}
                    Reply::Unknown(w) => {
                        outln!("`{w}` is not an answer: N, NE, E, SE, S, SW, W, NW, STAY, skip or quit");
                        continue;
                    }
                    Reply::Answer(label) => match q.check(label) {
                        Ok(()) => answers.push((q.clone(), label)),
                        Err(why) => {
                            outln!("refused: {why}");
                            continue;
                        }
                    },
                }
                break;
            }
            if quit {
                break;
            }
        }
        if !answers.is_empty() {
            write_answers(folder, &mut demos, &answers, asked.round, args.force)?;
            given += answers.len();
        }
        if quit {
            outln!("stopped: {given} answers given; the files written so far are kept");
            return Ok(ExitCode::from(1));
        }
        if answers.is_empty() && person.is_none() {
            outln!("every question skipped: stopping");
            return Ok(ExitCode::from(1));
        }
    }
}

/// Writes a round's answers (refusing a file that exists unless `force`)
/// and adds them to `demos` for the next compile.
fn write_answers(
    folder: &Path,
    demos: &mut lrc::demo::DemoSet,
    answers: &[(Question, Label)],
    round: u32,
    force: bool,
) -> lrc::Result<()> {
    let text = teach::answers_text(answers, round, Some(&crate::command_line()))?;
    let path = folder.join(teach::answers_path(round));
    if lrc::io::exists(&path) && !force {
        return Err(lrc::Error::usage(format!(
            "{}: the file exists (give --force to overwrite)",
            path.display()
        )));
    }
    if let Some(dir) = path.parent() {
        lrc::io::create_folder(dir)?;
    }
    lrc::io::write_atomic(&path, text.as_bytes())?;
    outln!("wrote {} ({} answers)", path.display(), answers.len());
    teach::add_source(demos, &lrc::Source::new(path.display().to_string(), text))
}
