//! `lrc teach --ask` with answers piped on stdin: the questions of a round,
//! an illegal answer refused with the reason `lrc demos check` gives, a
//! legal one written as people's demonstration with its `asked by` header,
//! end of input as `quit` (the files written so far kept), and the
//! answers' file in canonical form with exactly the samples the answers
//! mean.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

/// A folder holding people's three flat files.
fn flat_folder() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary folder");
    for f in ["east-4x4.demo", "east-narrow.demo", "east-small.demo"] {
        std::fs::copy(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("demos").join(f),
            dir.path().join(f),
        )
        .unwrap();
    }
    dir
}

/// `lrc teach FOLDER --ask` on a small start set with `input` on stdin:
/// (exit code, stdout, stderr).
fn ask(dir: &Path, input: &str, extra: &[&str]) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_lrc"))
        .args(["teach", "."])
        .args(["--ask", "--rect", "2..4x2..4", "--seeds", "3"])
        .args(extra)
        .current_dir(dir)
        .env("LRC_NO_PROGRESS", "1")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("lrc runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The `legal: …` answers of the first question printed.
fn first_legal(out: &str) -> Vec<String> {
    out.lines()
        .find_map(|l| l.strip_prefix("legal: "))
        .expect("a question lists its legal answers")
        .split_whitespace()
        .map(str::to_string)
        .collect()
}

const DIRECTIONS: [&str; 8] = ["N", "NE", "E", "SE", "S", "SW", "W", "NW"];

#[test]
fn an_illegal_answer_is_refused_with_the_checkers_reason_and_a_legal_one_is_written() {
    let dir = flat_folder();
    // End of input at the first question: nothing written, exit 1.
    let (code, out, err) = ask(dir.path(), "", &["--per-round", "2"]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        out.starts_with("round 1: answers so far 0, sequential "),
        "{out}"
    );
    assert!(out.contains("question 1 of 2 (round 1): "), "{out}");
    assert!(out.contains("the table decides "), "{out}");
    assert!(out.contains("A's window:"), "{out}");
    assert!(out.contains("stopped: 0 answers given"), "{out}");
    assert!(
        !dir.path().join("answers").exists(),
        "nothing answered, nothing written"
    );
    let legal = first_legal(&out);
    assert!(legal.contains(&"STAY".to_string()), "{legal:?}");
    let illegal = DIRECTIONS
        .iter()
        .find(|d| !legal.iter().any(|l| l == *d))
        .expect("some direction is illegal");
    let answer = legal.last().unwrap().clone();
    // An unknown word, the illegal move, then the legal answer; quit at the
    // second question.
    let input = format!("sideways\n{}\n{answer}\nquit\n", illegal.to_lowercase());
    let (code, out, err) = ask(dir.path(), &input, &["--per-round", "2"]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("`sideways` is not an answer"), "{out}");
    let refusal = out
        .lines()
        .find_map(|l| l.split("refused: ").nth(1))
        .unwrap_or_else(|| panic!("no refusal in {out}"))
        .to_string();
    assert!(
        refusal.starts_with(&format!("move 1 `A {illegal}` is illegal: ")),
        "{refusal}"
    );
    assert!(
        out.contains("wrote ./answers/round-01.demo (1 answers)"),
        "{out}"
    );
    assert!(out.contains("stopped: 1 answers given"), "{out}");
    let path = dir.path().join("answers/round-01.demo");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("\nasked by lrc teach --ask\n  round 1\n  command lrc teach . --ask"),
        "{text}"
    );
    assert!(!text.contains("taught by"), "{text}");
    let decided: Vec<&str> = text
        .lines()
        .filter(|l| l.trim_start().starts_with("A decides "))
        .collect();
    assert_eq!(decided, vec![format!("  A decides {answer}")]);
    // Canonical, people's, one label, the header shown by `demos check`.
    let (code, fmt, err) =
        crate::common::lrc_in(dir.path(), &["demos", "fmt", "answers/round-01.demo"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(fmt, text);
    let (code, report, err) = crate::common::lrc_in(dir.path(), &["demos", "check", "."]);
    assert_eq!(code, 0, "{err}");
    assert!(
        report.contains(
            "answer-1-1 (./answers/round-01.demo, asked by lrc teach --ask, round 1): moves 0, checkpoints 0, labels 1, conflicts 0"
        ),
        "{report}"
    );
    let people = report
        .lines()
        .find_map(|l| l.strip_prefix("labels by author: "))
        .unwrap();
    assert!(
        people.starts_with("people ") && !people.contains(','),
        "every label is people's: {people}"
    );
    // The same move written by hand is refused by `lrc demos check` with the
    // same reason.
    let by_hand = text.replace(
        &format!("A decides {answer}"),
        &format!("A decides {illegal}"),
    );
    std::fs::write(dir.path().join("by-hand.demo"), by_hand).unwrap();
    let (code, _, err) = crate::common::lrc_in(dir.path(), &["demos", "check", "by-hand.demo"]);
    assert_eq!(code, 2);
    assert!(err.contains(&refusal), "{err}\nlacks {refusal}");
    std::fs::remove_file(dir.path().join("by-hand.demo")).unwrap();
    // The next run continues at round 2 and refuses nothing already there.
    let (_, out, err) = ask(dir.path(), "quit\n", &["--per-round", "2"]);
    assert!(out.starts_with("round 2: "), "{out}{err}");
}

#[test]
fn a_scripted_person_answers_rounds_of_questions_and_ask_refuses_a_file_as_folder() {
    let dir = flat_folder();
    let table = Path::new(env!("CARGO_MANIFEST_DIR")).join("rules/eastward.lr");
    let table = table.to_str().unwrap();
    let (_, out, err) = ask(
        dir.path(),
        "",
        &["--per-round", "3", "--rounds", "2", "--answer-with", table],
    );
    assert!(
        out.contains("wrote ./answers/round-01.demo (3 answers)"),
        "{out}{err}"
    );
    assert!(
        out.contains("wrote ./answers/round-02.demo (3 answers)"),
        "{out}{err}"
    );
    assert!(out.contains("round 3: answers so far 6, "), "{out}");
    let (code, _, err) = crate::common::lrc_in(dir.path(), &["demos", "check", "."]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = crate::common::lrc_in(
        dir.path(),
        &["teach", "east-small.demo", "--ask", "--rect", "2x2"],
    );
    assert_eq!(code, 2);
    assert!(err.contains("is not a folder"), "{err}");
}

#[test]
fn an_answers_file_parses_with_its_asked_by_header_and_its_labels_are_peoples() {
    let relative = "tests/fixtures/ask/round-01.demo";
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(relative);
    let text = std::fs::read_to_string(&path).unwrap();
    let source = lrc::Source::new(relative, text.clone());
    let ast = lrc::syntax::demo::parse_demo_file(&source).unwrap();
    assert_eq!(ast.taught_by, None);
    insta::assert_debug_snapshot!((&ast.asked_by, &ast.demos[1]));
    let set = lrc::demo::load(&[path]).unwrap();
    assert_eq!(set.files[0].author, lrc::demo::Author::People);
    assert_eq!(
        set.files[0].asked,
        Some(lrc::demo::AskedBy {
            asker: "lrc teach --ask".to_string(),
            round: Some(1),
            command: Some("lrc teach ask --ask".to_string()),
        })
    );
    // One sample per answer: the asked module's window, labelled by it.
    let ts = lrc::dataset::TrainingSet::from_demos(&set);
    let got: Vec<(lrc::runtime::WindowKey, lrc::lattice::Label)> =
        ts.samples.iter().map(|s| (s.key, s.label)).collect();
    let want: Vec<_> = set
        .demos
        .iter()
        .map(|d| (d.start.window(d.names[&'A']), d.decisions[0].label))
        .collect();
    assert_eq!(got, want);
    assert!((0..set.demos.len()).all(|d| set.by_people(d)));
    let formatted = lrc::demo::text::format(&source).unwrap();
    assert!(formatted.canonical, "{}", formatted.text);
}
