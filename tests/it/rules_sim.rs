//! The hand-written rules in the simulator: `lrc eval` on a CI-sized matrix
//! (the full 2..16 matrix is a README command) and `lrc diff`.

use crate::common::lrc;

#[test]
fn eastward_succeeds_on_every_small_rectangle_under_the_sequential_scheduler() {
    let (code, stdout, stderr) = lrc(&["eval", "rules/eastward.lr", "--rect", "2..6x2..6"]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    insta::assert_snapshot!("eval_eastward_sequential_2_6", stdout);
}

#[test]
fn eastward_under_the_random_scheduler_is_pinned() {
    // Not every random episode succeeds (README: rates and failing shapes);
    // the table pins which do, so a change of rate is seen in review.
    let (code, stdout, stderr) = lrc(&[
        "eval",
        "rules/eastward.lr",
        "--rect",
        "2..5x2..5",
        "--scheduler",
        "random",
        "--seeds",
        "3",
    ]);
    assert!(code == 0 || code == 1, "{stderr}");
    insta::assert_snapshot!("eval_eastward_random_2_5", format!("exit {code}\n{stdout}"));
}

#[test]
fn diff_of_a_file_with_itself_is_exit_0() {
    let (code, stdout, stderr) = lrc(&[
        "diff",
        "rules/eastward.lr",
        "rules/eastward.lr",
        "--rect",
        "2..4x2..4",
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(stdout.contains(" 0 decided differently"), "{stdout}");
    assert!(
        stdout.contains("the same rules in the same order"),
        "{stdout}"
    );
}

#[test]
fn diff_of_two_files_differing_in_one_rule_is_exit_1() {
    let (code, stdout, stderr) = lrc(&[
        "diff",
        "rules/eastward.lr",
        "tests/rules/eastward_one_rule_changed.lr",
        "--rect",
        "2..4x2..4",
    ]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    insta::assert_snapshot!("diff_one_rule_changed", stdout);
    let (code, json, _) = lrc(&[
        "diff",
        "rules/eastward.lr",
        "tests/rules/eastward_one_rule_changed.lr",
        "--rect",
        "2..3x2..3",
        "--json",
    ]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&json).expect("diff --json is JSON");
    assert_eq!(v["same"], false);
    assert_eq!(v["structural"]["other_action"][0][0], "travel_top");
}

#[test]
fn diff_of_bad_input_is_exit_2() {
    let (code, _, stderr) = lrc(&[
        "diff",
        "rules/eastward.lr",
        "tests/bad_rules/unknown_symbol.lr",
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("unknown pattern symbol"), "{stderr}");
    let (code, _, _) = lrc(&[
        "diff",
        "rules/eastward.lr",
        "rules/eastward.lr",
        "--rect",
        "2..1x2",
    ]);
    assert_eq!(code, 2);
}

#[test]
fn check_finds_no_hazard_in_the_hand_written_rules() {
    let (code, stdout, stderr) = lrc(&["check", "rules/eastward.lr", "--rect", "2..5x2..5"]);
    assert_eq!(code, 0, "{stderr}");
    insta::assert_snapshot!(stdout);
}

#[test]
fn check_draws_a_disconnection_hazard_and_exits_1() {
    let (code, stdout, stderr) = lrc(&["check", "tests/rules/hazard.lr", "--rect", "1x3..4"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stdout.contains("rule swing_between:"), "{stdout}");
    assert!(stdout.contains("1 can disconnect the robot"), "{stdout}");
    insta::assert_snapshot!(stdout);
    // The same table guarded: the guard stays where the move may cut, and
    // the check proves the rule guarded by the runtime.
    let dir = tempfile::tempdir().unwrap();
    let guarded = dir.path().join("guarded.lr");
    let text = std::fs::read_to_string("tests/rules/hazard.lr").unwrap();
    let text: String = text
        .lines()
        .filter(|l| !l.starts_with("meta unguarded"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&guarded, text).unwrap();
    let g = guarded.to_str().unwrap();
    let (code, stdout, stderr) = lrc(&["check", g, "--rect", "1x3..4"]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains("guard: every rule proved guarded; 0 of 1 move rules by their own pattern, 1 by the runtime's guard"),
        "{stdout}"
    );
    let (code, stdout, _) = lrc(&["eval", g, "--rect", "1x3..4"]);
    assert!(!stdout.contains("disconnected"), "{stdout}");
    assert_eq!(code, 1, "stuck, not cut: {stdout}");
}
