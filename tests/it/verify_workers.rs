//! `lrc verify --workers N`, the search in worker processes over loopback:
//! the same report as the search in one process (`--json` byte for byte
//! but for the memory figures), complete or bounded, on every table and
//! start the verify tests use; its counterexamples replay under the plain
//! model; bad flags, a memory bound across the processes and a worker that
//! dies in the middle of a search.

use std::process::Command;

use crate::common;
use crate::plain;
use serde_json::Value;

/// The tables of the verify tests: the two gaits, the obstacle table and
/// the planted faults.
const TABLES: [&str; 6] = [
    "rules/eastward.lr",
    "rules/demos.lr",
    "rules/eastward-obstacles.lr",
    "tests/verify/disconnection.lr",
    "tests/verify/deadlock.lr",
    "tests/verify/livelock.lr",
];

/// `lrc verify ARGS --json`, its exit code and report with the memory
/// figures (which must differ between one process and several) removed.
fn report(args: &[&str]) -> (i32, Value) {
    let mut all = vec!["verify"];
    all.extend_from_slice(args);
    all.push("--json");
    let (code, stdout, stderr) = common::lrc(&all);
    assert!(code == 0 || code == 1, "{all:?}: exit {code}\n{stderr}");
    let mut v: Value = serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{e}\n{stdout}"));
    for s in v["starts"].as_array_mut().expect("starts") {
        let peak = s.as_object_mut().unwrap().remove("peak_bytes");
        assert!(peak.and_then(|p| p.as_u64()).is_some_and(|p| p > 0));
    }
    (code, v)
}

/// The report with `--workers n` equals the one without.
fn same_in_workers(args: &[&str], n: &str) -> Value {
    let (code, one) = report(args);
    let mut with = args.to_vec();
    with.extend(["--workers", n]);
    let (code_w, many) = report(&with);
    assert_eq!(code, code_w, "{with:?}");
    assert_eq!(one, many, "{with:?}");
    many
}

/// Every counterexample trace of a report replays under the plain model to
/// the outcome its kind says.
fn replays(v: &Value) -> usize {
    let mut n = 0;
    for s in v["starts"].as_array().unwrap() {
        for c in s["counterexamples"].as_array().unwrap() {
            let want = match c["kind"].as_str().unwrap() {
                "disconnection" => "disconnected",
                "deadlock" => "stuck",
                _ => "timeout",
            };
            let trace = c["trace"].as_str().unwrap();
            assert_eq!(plain::replay(trace).as_deref(), Ok(want), "{}", c["name"]);
            n += 1;
        }
    }
    n
}

#[test]
fn two_workers_give_the_reports_of_one_process_on_every_start() {
    let mut counterexamples = 0;
    for table in TABLES {
        let v = same_in_workers(
            &[table, "--rect", "2..3x2..4", "--worlds", "tests/verify"],
            "2",
        );
        assert_eq!(v["starts"].as_array().unwrap().len(), 7, "{table}");
        counterexamples += replays(&v);
    }
    // The planted faults and the gaits' livelocks are found.
    assert!(counterexamples >= 20, "{counterexamples}");
}

#[test]
fn a_bounded_search_in_workers_stops_where_one_process_stops() {
    for (table, rect, bound, n) in [
        ("rules/eastward.lr", "3x4", "5000", "2"),
        ("rules/eastward.lr", "3x3", "2000", "3"),
        ("rules/demos.lr", "4x4", "20000", "2"),
        ("tests/verify/deadlock.lr", "2x2", "2", "2"),
        ("tests/verify/deadlock.lr", "2x2", "1", "2"),
        // 20 modules: 256-bit keys.
        ("rules/demos.lr", "4x5", "3000", "2"),
    ] {
        let v = same_in_workers(&[table, "--rect", rect, "--max-states", bound], n);
        let s = &v["starts"][0];
        assert_eq!(s["complete"], false, "{table} {rect}");
        assert_eq!(s["state_bound_hit"], true, "{table} {rect}");
        if bound != "1" {
            assert!(s["proved_depth"].as_u64().is_some(), "{table} {rect}");
        }
    }
}

#[test]
fn one_worker_or_three_change_nothing() {
    for n in ["1", "3"] {
        same_in_workers(&["rules/demos.lr", "--rect", "2..3x2..4"], n);
    }
}

#[test]
fn the_memory_bound_holds_across_the_workers() {
    let (code, v) = report(&[
        "rules/eastward.lr",
        "--rect",
        "3x4",
        "--max-memory",
        "2M",
        "--workers",
        "2",
    ]);
    assert_eq!(code, 1);
    let s = &v["starts"][0];
    assert_eq!(s["memory_bound_hit"], true, "{s}");
    assert_eq!(s["complete"], false);
    assert_eq!(s["safety"], "unknown");
    assert!(s["states"].as_u64().unwrap() < 171_329);
    assert!(s["proved_depth"].as_u64().is_some());
}

#[test]
fn bad_worker_counts_exit_2_naming_the_flag() {
    for n in ["0", "65", "100000000000000000000", "two"] {
        let (code, _, stderr) = common::lrc(&[
            "verify",
            "rules/eastward.lr",
            "--rect",
            "2x2",
            "--workers",
            n,
        ]);
        assert_eq!(code, 2, "--workers {n}: {stderr}");
        assert!(stderr.contains("--workers"), "--workers {n}: {stderr}");
    }
    // The worker's own command refuses an address off this machine.
    let (code, _, stderr) = common::lrc(&[
        "verify-worker",
        "rules/eastward.lr",
        "--connect",
        "192.0.2.1:9",
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("127.0.0.1"), "{stderr}");
}

/// A worker that exits at its third block (as a crashed one would) ends
/// the search with exit 4 and a message naming the worker, and no child
/// is left behind (the command returns: its children were reaped).
#[test]
fn a_worker_that_dies_is_an_error_not_a_hang() {
    let out = Command::new(env!("CARGO_BIN_EXE_lrc"))
        .args([
            "verify",
            "rules/eastward.lr",
            "--rect",
            "3x3",
            "--workers",
            "2",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("LRC_NO_PROGRESS", "1")
        .env("LRC_VERIFY_WORKER_EXIT_AT_BLOCK", "3")
        .output()
        .expect("lrc runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(4), "{stderr}");
    assert!(stderr.contains("verify worker"), "{stderr}");
    assert!(stderr.contains("exit status: 70"), "{stderr}");
    assert!(out.stdout.is_empty());
}

#[test]
fn the_text_report_gives_each_process_its_share() {
    let (code, stdout, stderr) = common::lrc(&[
        "verify",
        "rules/eastward.lr",
        "--rect",
        "2x3",
        "--workers",
        "2",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let total = stdout.lines().find(|l| l.starts_with("total:")).unwrap();
    assert!(total.contains("; coordinator "), "{total}");
    assert_eq!(total.matches(" MiB (").count(), 4, "{total}");
}
