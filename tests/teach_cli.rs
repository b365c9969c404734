//! The teaching commands through the binary: `lrc demos record` writes a
//! demonstration that checks, `lrc teach` finds failures, writes stubs and
//! taught demonstrations (refusing a non-empty folder and a teacher that
//! does not load, exit 2, nothing written), and `lrc compile --safe` gives a
//! table `lrc check` finds no hazard in.

mod common;

use common::lrc;

/// The small, fast settings every teach run here uses.
const SMALL: [&str; 8] = [
    "--rect",
    "2..3x2..3",
    "--seeds",
    "2",
    "--c",
    "1000",
    "--gamma",
    "0.05",
];

#[test]
fn a_recorded_episode_is_a_demonstration_that_checks() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("roll.demo");
    let o = out.to_str().unwrap();
    let (code, stdout, stderr) = lrc(&[
        "demos",
        "record",
        "rules/eastward.lr",
        "--rect",
        "3x3",
        "-o",
        o,
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("outcome: success"), "{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with(
            "// Recorded by `lrc demos record`: an episode of rules/eastward.lr on 3x3"
        ),
        "{text}"
    );
    assert!(
        text.contains("demo 3x3-sequential\n  start\n    ADG\n    BEH\n    CFI\n    ===\n  A NE\n"),
        "{text}"
    );
    let (code, stdout, _) = lrc(&["demos", "check", o]);
    assert_eq!(code, 0);
    // 123 moves of the hand-written gait on a 3×3 (README).
    assert!(stdout.contains("moves 123"), "{stdout}");
    // A controller that does not load: exit 2, nothing written.
    let bad = dir.path().join("bad.demo");
    let (code, _, stderr) = lrc(&[
        "demos",
        "record",
        "nope.txt",
        "--rect",
        "3x3",
        "-o",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(!bad.exists());
}

#[test]
fn stubs_are_written_once_and_never_over_a_full_folder() {
    let dir = tempfile::tempdir().unwrap();
    let stubs = dir.path().join("stubs");
    let s = stubs.to_str().unwrap();
    // The squares alone (no two-column demonstration but the 2×2): the
    // table fails on some of these starts.
    let mut args = vec!["teach", "tests/fixtures/learn/demos", "--stubs", s];
    args.extend(SMALL);
    let (code, stdout, stderr) = lrc(&args);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(stdout.contains("wrote "), "{stdout}");
    let mut names: Vec<_> = std::fs::read_dir(&stubs)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert!(!names.is_empty());
    let first = std::fs::read_to_string(stubs.join(&names[0])).unwrap();
    assert!(first.contains("// The failure: "), "{first}");
    assert!(first.contains("  // your moves here\nend\n"), "{first}");
    // Every stub is an ordinary demonstration.
    let (code, _, stderr) = lrc(&["demos", "check", s]);
    assert_eq!(code, 0, "{stderr}");
    // Again into the same folder: refused.
    let (code, _, stderr) = lrc(&args);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("the folder is not empty (give --force to overwrite)"),
        "{stderr}"
    );
}

#[test]
fn a_teacher_is_asked_round_after_round() {
    let dir = tempfile::tempdir().unwrap();
    let taught = dir.path().join("taught");
    let t = taught.to_str().unwrap();
    let curve = dir.path().join("curve.svg");
    let mut args = vec![
        "teach",
        "tests/fixtures/learn/demos",
        "--teacher",
        "rules/eastward.lr",
        "--taught",
        t,
        "--rounds",
        "1",
        "--svg",
        curve.to_str().unwrap(),
    ];
    args.extend(SMALL);
    let (code, stdout, stderr) = lrc(&args);
    assert!(code == 0 || code == 1, "{stderr}");
    assert!(
        stdout.contains("teacher rules/eastward.lr: contradicts "),
        "{stdout}"
    );
    assert!(
        stdout.contains("\n    0  "),
        "round 0 is reported: {stdout}"
    );
    let svg = std::fs::read_to_string(&curve).unwrap();
    assert!(svg.starts_with("<svg"), "{svg}");
    if taught.join("round-01.demo").exists() {
        let (code, stdout, stderr) = lrc(&["demos", "check", t]);
        assert_eq!(code, 0, "{stderr}");
        assert!(stdout.contains("taught-1-1"), "{stdout}");
    }
    // A teacher that does not load: exit 2, nothing written.
    let other = dir.path().join("other");
    let mut bad = vec![
        "teach",
        "tests/fixtures/learn/demos",
        "--teacher",
        "builtin:nope",
        "--taught",
        other.to_str().unwrap(),
    ];
    bad.extend(SMALL);
    let (code, _, stderr) = lrc(&bad);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("unknown built-in controller `nope`"),
        "{stderr}"
    );
    assert!(!other.exists());
}

#[test]
fn a_safe_table_has_no_hazard_window() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("safe.lr");
    let o = out.to_str().unwrap();
    let (code, stdout, stderr) = lrc(&[
        "compile",
        "demos/",
        "--safe",
        "--rect",
        "2..4x2..4",
        "--seeds",
        "2",
        "--c",
        "1000",
        "--gamma",
        "0.05",
        "-o",
        o,
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("\nsafe       "), "{stdout}");
    let table = std::fs::read_to_string(&out).unwrap();
    assert!(table.contains("meta safe "), "{table}");
    let (code, stdout, _) = lrc(&["check", o, "--rect", "2..4x2..4", "--seeds", "2"]);
    assert!(stdout.contains("hazard windows: 0 (0 certain"), "{stdout}");
    assert_eq!(code, 0, "{stdout}");
}
