//! `builtin:planner` through the binary: `lrc eval`, `sim`, `demos record`
//! and `teach --teacher` run it; a goal it cannot reach exits 1 and a
//! start beyond its bound exits 2, nothing written; commands that need a
//! window controller refuse it.

use crate::common::lrc;

#[test]
fn eval_succeeds_on_every_small_start_under_both_schedulers() {
    let (code, stdout, stderr) = lrc(&[
        "eval",
        "builtin:planner",
        "--rect",
        "2x2..3",
        "--scheduler",
        "sequential,random",
        "--seeds",
        "3",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let report: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(report["success"], report["total"]);
    assert_eq!(report["total"], 8);
}

#[test]
fn sim_passes_the_tunnel_in_the_planned_moves() {
    let (code, stdout, stderr) = lrc(&[
        "sim",
        "builtin:planner",
        "--world",
        "tests/plan_worlds/tunnel-2x2.world",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let r: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(
        (r["outcome"].as_str(), r["moves"].as_u64()),
        (Some("success"), Some(24))
    );
}

#[test]
fn an_unreachable_goal_exits_1_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("t.jsonl");
    let demo = dir.path().join("d.demo");
    let world = "tests/plan_worlds/boxed-2x2.world";
    let (code, stdout, stderr) = lrc(&[
        "sim",
        "builtin:planner",
        "--world",
        world,
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stdout.is_empty(), "{stdout}");
    assert!(
        stderr.contains("boxed-2x2.world: the planner cannot reach the goal"),
        "{stderr}"
    );
    let (code, _, stderr) = lrc(&[
        "demos",
        "record",
        "builtin:planner",
        "--world",
        world,
        "-o",
        demo.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{stderr}");
    assert!(!trace.exists() && !demo.exists());
}

#[test]
fn a_start_beyond_the_bound_exits_2_naming_it() {
    let (code, stdout, stderr) = lrc(&["eval", "builtin:planner,states=50", "--rect", "3x3"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty(), "{stdout}");
    assert!(
        stderr.contains("3x3: the planner's search passed its bound of 50 configurations"),
        "{stderr}"
    );
    let (code, _, stderr) = lrc(&["eval", "builtin:planner,depth=2", "--rect", "2x2"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("not a planner option"), "{stderr}");
}

#[test]
fn a_recorded_planner_episode_checks() {
    let dir = tempfile::tempdir().unwrap();
    let demo = dir.path().join("p.demo");
    let (code, stdout, stderr) = lrc(&[
        "demos",
        "record",
        "builtin:planner",
        "--rect",
        "2x3",
        "--decisions",
        "-o",
        demo.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("outcome: success"), "{stdout}");
    let (code, _, stderr) = lrc(&["demos", "check", demo.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn teach_asks_the_planner() {
    let dir = tempfile::tempdir().unwrap();
    let taught = dir.path().join("taught");
    let (code, stdout, stderr) = lrc(&[
        "teach",
        "tests/fixtures/learn/demos",
        "--teacher",
        "builtin:planner",
        "--taught",
        taught.to_str().unwrap(),
        "--rounds",
        "1",
        "--rect",
        "2..3x2..3",
        "--seeds",
        "2",
        "--c",
        "1000",
        "--gamma",
        "0.05",
    ]);
    assert!(code == 0 || code == 1, "{stderr}");
    assert!(
        stdout.contains("\n    0  "),
        "round 0 is reported: {stdout}"
    );
    if taught.join("round-01.demo").exists() {
        let (code, _, stderr) = lrc(&["demos", "check", taught.to_str().unwrap()]);
        assert_eq!(code, 0, "{stderr}");
    }
}

/// `lrc teach --cover`: the planner's labels over every configuration of
/// the small starts, reported, and taught (with `--cover-all`, every one
/// the table decides otherwise) as a file that checks and names the
/// planner; without the planner as teacher, a usage error.
#[test]
fn teach_cover_labels_the_small_starts_consistently() {
    let dir = tempfile::tempdir().unwrap();
    let taught = dir.path().join("taught");
    let (code, stdout, stderr) = lrc(&[
        "teach",
        "tests/fixtures/learn/demos",
        "--teacher",
        "builtin:planner",
        "--cover",
        "2x2",
        "--cover",
        "2x3",
        "--cover-all",
        "--taught",
        taught.to_str().unwrap(),
        "--rounds",
        "1",
        "--rect",
        "2x2..3",
        "--seeds",
        "1",
        "--c",
        "1000",
        "--gamma",
        "0.05",
    ]);
    assert!(code == 0 || code == 1, "{stderr}");
    let cover = stdout
        .lines()
        .find(|l| l.starts_with("cover: 2 starts, "))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(cover.contains(" safe movers"), "{cover}");
    assert!(
        stdout.contains("the cover's labels: "),
        "each round says how many it missed: {stdout}"
    );
    let round = std::fs::read_to_string(taught.join("round-01.demo")).unwrap();
    assert!(round.contains("\ntaught by builtin:planner\n"), "{round}");
    assert!(round.contains("configuration "), "{round}");
    let (code, _, stderr) = lrc(&["demos", "check", taught.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    // The cover needs the planner.
    let (code, _, stderr) = lrc(&[
        "teach",
        "tests/fixtures/learn/demos",
        "--teacher",
        "rules/eastward.lr",
        "--cover",
        "2x2",
        "--taught",
        dir.path().join("other").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("builtin:planner"), "{stderr}");
}

#[test]
fn window_commands_refuse_the_planner() {
    for args in [
        &["verify", "builtin:planner", "--rect", "2x2"][..],
        &["diff", "builtin:planner", "builtin:east"][..],
    ] {
        let (code, _, stderr) = lrc(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(
            stderr.contains("sees the whole world"),
            "{args:?}: {stderr}"
        );
    }
}
