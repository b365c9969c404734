//! The bad-input corpus: every file in `tests/bad_input/` is rejected by
//! `lrc demos check` with exit code 2 and the message pinned in its
//! snapshot (`tests/snapshots/bad_input__<file>.snap`).

use crate::common;

use std::path::Path;

/// Runs `lrc` in the crate root (so paths show as `tests/bad_input/…`) and
/// returns exit code, stdout and stderr as one text.
fn lrc(args: &[&str]) -> String {
    let out = common::output(args);
    format!(
        "exit: {:?}\n--- stdout\n{}--- stderr\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

#[test]
fn every_bad_file_is_rejected_with_a_located_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_input");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".demo"))
        .collect();
    names.sort();
    assert!(names.len() >= 18, "the corpus is there: {names:?}");
    for name in names {
        let got = lrc(&["demos", "check", &format!("tests/bad_input/{name}")]);
        assert!(got.starts_with("exit: Some(2)\n"), "{name}: {got}");
        insta::assert_snapshot!(name.trim_end_matches(".demo").to_string(), got);
    }
}

#[test]
fn a_missing_path_is_bad_input() {
    let got = lrc(&["demos", "check", "tests/bad_input/no-such-file.demo"]);
    insta::assert_snapshot!(got, @r"
    exit: Some(2)
    --- stdout
    --- stderr
    tests/bad_input/no-such-file.demo: no such file or folder
    ");
}

#[test]
fn a_folder_without_demonstrations_is_bad_input() {
    let got = lrc(&["demos", "check", "src/bin"]);
    assert!(got.starts_with("exit: Some(2)\n"), "{got}");
    assert!(got.contains("no .demo files in src/bin"), "{got}");
    let got = lrc(&["samples", "tests/bad_input/empty.demo"]);
    assert!(got.starts_with("exit: Some(2)\n"), "{got}");
}

#[test]
fn usage_errors_exit_with_2() {
    let got = lrc(&["demos", "check"]);
    assert!(got.starts_with("exit: Some(2)\n"), "{got}");
    let got = lrc(&["samples", "demos", "--format", "csv"]);
    assert!(got.starts_with("exit: Some(2)\n"), "{got}");
}
