//! `lrc sim` and `lrc eval` through the binary: outputs, exit codes, files
//! written, and bad input.

use crate::plain;

use crate::common::{lrc, lrc_in};

/// A bad command line: exit 2 and the message, pinned.
fn refused(name: &str, args: &[&str]) {
    let (code, stdout, stderr) = lrc(args);
    assert_eq!(code, 2, "{args:?}: {stderr}");
    assert!(stdout.is_empty());
    insta::assert_snapshot!(name, stderr);
}

#[test]
fn a_successful_episode_exits_0() {
    let (code, stdout, _) = lrc(&["sim", "builtin:roll", "--rect", "1x2"]);
    assert_eq!(code, 0);
    insta::assert_snapshot!(stdout);
    let (code, stdout, _) = lrc(&["sim", "builtin:roll", "--rect", "1x2", "--json"]);
    assert_eq!(code, 0);
    insta::assert_snapshot!(stdout);
}

#[test]
fn a_failed_episode_exits_1() {
    let (code, stdout, _) = lrc(&["sim", "builtin:east", "--rect", "3x3"]);
    assert_eq!(code, 1);
    assert!(stdout.contains("outcome: stuck\n"), "{stdout}");
    assert!(stdout.contains("blocked: 9\n"), "{stdout}");
    let (code, stdout, _) = lrc(&[
        "sim",
        "builtin:caterpillar",
        "--rect",
        "4x4",
        "--scheduler",
        "random",
        "--seed",
        "5",
        "--max-moves",
        "10",
    ]);
    assert_eq!(code, 1);
    insta::assert_snapshot!(stdout);
}

#[test]
fn the_trace_replays_under_the_plain_reference_and_the_gait_is_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let (code, stdout, stderr) = lrc_in(
        dir.path(),
        &[
            "sim",
            "builtin:caterpillar",
            "--rect",
            "5x6",
            "--trace",
            "gait.jsonl",
            "--svg",
            "gait.svg",
        ],
    );
    assert_eq!(code, 0, "{stdout}{stderr}");
    let trace = std::fs::read_to_string(dir.path().join("gait.jsonl")).unwrap();
    assert_eq!(plain::replay(&trace), Ok("success".to_string()));
    assert!(trace.lines().count() > 10);
    let svg = std::fs::read_to_string(dir.path().join("gait.svg")).unwrap();
    assert!(svg.starts_with("<svg"), "{svg}");
    assert_eq!(svg.matches(">move ").count(), 6, "six snapshots");
    // The same run again writes the same bytes.
    lrc_in(
        dir.path(),
        &[
            "sim",
            "builtin:caterpillar",
            "--rect",
            "5x6",
            "--trace",
            "again.jsonl",
        ],
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("again.jsonl")).unwrap(),
        trace
    );
}

#[test]
fn the_gait_picture_of_a_small_episode_is_pinned() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, _) = lrc_in(
        dir.path(),
        &["sim", "builtin:roll", "--rect", "1x2", "--svg", "g.svg"],
    );
    assert_eq!(code, 0);
    insta::assert_snapshot!(std::fs::read_to_string(dir.path().join("g.svg")).unwrap());
    let (code, _, _) = lrc_in(
        dir.path(),
        &[
            "sim",
            "builtin:roll",
            "--rect",
            "1x2",
            "--svg",
            "a.svg",
            "--animate",
        ],
    );
    assert_eq!(code, 0);
    let animation = std::fs::read_to_string(dir.path().join("a.svg")).unwrap();
    assert_eq!(
        animation.matches("<animate ").count(),
        4,
        "x and y of two modules"
    );
    insta::assert_snapshot!("animation", animation);
}

#[test]
fn eval_prints_the_matrix_and_totals() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "eval",
        "builtin:caterpillar",
        "--rect",
        "2..4x5..7",
        "--scheduler",
        "sequential,random",
        "--seeds",
        "2",
        "--svg",
        "matrix.svg",
    ];
    let (code, stdout, stderr) = lrc_in(dir.path(), &args);
    assert_eq!(code, 1, "some fail: {stderr}");
    insta::assert_snapshot!(stdout);
    let svg = std::fs::read_to_string(dir.path().join("matrix.svg")).unwrap();
    assert!(
        svg.contains(">sequential: 1/9 succeed") && svg.contains(">random: 0/18 succeed"),
        "{svg}"
    );
    let (_, json, _) = lrc_in(dir.path(), &[&args[..10], &["--json"]].concat());
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["total"], 9 * 3);
    let first = &v["results"][0];
    let keys: Vec<_> = first.as_object().unwrap().keys().cloned().collect();
    for k in [
        "rows",
        "cols",
        "world",
        "scheduler",
        "seed",
        "outcome",
        "moves",
        "rounds",
        "blocked",
        "com_dx",
    ] {
        assert!(keys.iter().any(|x| x == k), "{k} missing from {first}");
    }
    // All successes: exit 0.
    let (code, stdout, _) = lrc(&["eval", "builtin:roll", "--rect", "1x2"]);
    assert_eq!(code, 0, "{stdout}");
    assert!(stdout.ends_with("success: 1/1\n"), "{stdout}");
}

#[test]
fn bad_input_is_refused_with_exit_2() {
    refused("rect_zero", &["sim", "builtin:roll", "--rect", "0x3"]);
    refused("rect_malformed", &["sim", "builtin:roll", "--rect", "8by8"]);
    refused("no_world", &["sim", "builtin:roll"]);
    refused(
        "missing_controller",
        &["sim", "missing.json", "--rect", "2x2"],
    );
    refused("unknown_extension", &["sim", "gait.txt", "--rect", "2x2"]);
    refused("unknown_builtin", &["sim", "builtin:fly", "--rect", "2x2"]);
    refused(
        "bad_scheduler",
        &[
            "sim",
            "builtin:roll",
            "--rect",
            "2x2",
            "--scheduler",
            "fifo",
        ],
    );
    refused(
        "zero_budget",
        &["sim", "builtin:roll", "--rect", "2x2", "--max-moves", "0"],
    );
    refused("bad_range", &["eval", "builtin:roll", "--rect", "8..2x2"]);
    refused(
        "one_frame",
        &["sim", "builtin:roll", "--rect", "2x2", "--frames", "1"],
    );
    refused("zero_seeds", &["eval", "builtin:roll", "--seeds", "0"]);
    refused(
        "too_many_rectangles",
        &["eval", "builtin:roll", "--rect", "1..1000x1..1000"],
    );
    refused(
        "missing_worlds",
        &["eval", "builtin:roll", "--worlds", "no/such/dir"],
    );
}

#[test]
fn world_files_are_start_worlds() {
    let (code, stdout, stderr) =
        lrc(&["sim", "builtin:roll", "--world", "tests/worlds/pair.world"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.starts_with("world: tests/worlds/pair.world\n"),
        "{stdout}"
    );
    assert!(stdout.contains("outcome: success\n"), "{stdout}");
    let (code, stdout, _) = lrc(&[
        "eval",
        "builtin:roll",
        "--rect",
        "1x2",
        "--worlds",
        "tests/worlds",
    ]);
    assert_eq!(code, 1, "the staircase does not roll");
    insta::assert_snapshot!(stdout);
    refused(
        "world_unknown_symbol",
        &[
            "sim",
            "builtin:roll",
            "--world",
            "tests/bad_worlds/unknown-symbol.world",
        ],
    );
    refused(
        "world_disconnected",
        &[
            "sim",
            "builtin:roll",
            "--world",
            "tests/bad_worlds/disconnected.world",
        ],
    );
    for bad in [
        "goal-zero",
        "goal-word",
        "goal-plus",
        "goal-huge",
        "module-in-floor",
        "module-under-floor",
        "split-by-obstacle",
    ] {
        refused(
            &format!("world_{}", bad.replace('-', "_")),
            &[
                "sim",
                "builtin:roll",
                "--world",
                &format!("tests/bad_worlds/{bad}.world"),
            ],
        );
    }
    refused(
        "world_missing",
        &["sim", "builtin:roll", "--world", "no-such.world"],
    );
    refused(
        "worlds_with_a_bad_one",
        &[
            "eval",
            "builtin:roll",
            "--rect",
            "1x2",
            "--worlds",
            "tests/bad_worlds",
        ],
    );
}

#[test]
fn an_unwritable_output_is_refused() {
    let (code, _, stderr) = lrc(&[
        "sim",
        "builtin:roll",
        "--rect",
        "1x2",
        "--trace",
        "no/such/dir/t.jsonl",
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("does not exist"), "{stderr}");
}

/// A reader that stops early (`lrc eval … | head`) closes the pipe: lrc
/// ends quietly with exit 0 instead of panicking on the write.
#[test]
fn a_closed_output_pipe_ends_lrc_quietly() {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_lrc"))
        .args(["eval", "rules/eastward.lr", "--rect", "2..8x2..8"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("LRC_NO_PROGRESS", "1")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("lrc runs");
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
}

#[test]
fn eval_runs_the_seeds_from_the_first_seed_on() {
    let (code, stdout, stderr) = lrc(&[
        "eval",
        "rules/eastward.lr",
        "--rect",
        "2x2",
        "--scheduler",
        "random",
        "--seeds",
        "3",
        "--first-seed",
        "40",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let seeds: Vec<u64> = v["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["seed"].as_u64().unwrap())
        .collect();
    assert_eq!(seeds, [40, 41, 42]);
}

/// A world file with a byte-order mark (as some editors write) reads as
/// the same file without it; and one with CR-only line ends is read as
/// lines, its errors counted on the lines the reader sees.
#[test]
fn a_byte_order_mark_is_skipped_and_cr_line_ends_are_counted() {
    let dir = tempfile::tempdir().unwrap();
    let plain = "goal 6\noo\noo\n==\n";
    std::fs::write(dir.path().join("plain.world"), plain).unwrap();
    std::fs::write(dir.path().join("bom.world"), format!("\u{feff}{plain}")).unwrap();
    let sim = |world: &str| {
        lrc_in(
            dir.path(),
            &["sim", "builtin:roll", "--world", world, "--json"],
        )
    };
    let (code, with_bom, stderr) = sim("bom.world");
    assert_eq!(code, sim("plain.world").0, "{stderr}");
    assert_eq!(
        with_bom.replace("bom.world", "plain.world"),
        sim("plain.world").1
    );
    // A BOM elsewhere is named, not shown as an invisible character.
    std::fs::write(dir.path().join("late.world"), "oo\n\u{feff}oo\n==\n").unwrap();
    let (code, _, stderr) = sim("late.world");
    assert_eq!(code, 2);
    assert!(
        stderr.contains("found a byte-order mark (U+FEFF)"),
        "{stderr}"
    );
    // The same mistake at 2:2, whatever the line ends.
    for (name, end) in [("lf", "\n"), ("crlf", "\r\n"), ("cr", "\r")] {
        let file = format!("{name}.world");
        let text = ["oo", "ox", "=="].join(end) + end;
        std::fs::write(dir.path().join(&file), text).unwrap();
        let (code, _, stderr) = sim(&file);
        assert_eq!(code, 2, "{name}");
        assert!(
            stderr.starts_with(&format!("{file}:2:2: error: syntax error")),
            "{name}: {stderr}"
        );
        assert!(stderr.contains("2 | ox\n"), "{name}: {stderr}");
    }
}

/// `--worlds DIR` reads regular files only (a FIFO named `*.world` would
/// block for ever: it is refused, named, exit 2) and walks each folder
/// once (a link back to a folder is not followed round and round).
#[cfg(unix)]
#[test]
fn a_world_folder_with_a_fifo_or_a_link_loop() {
    let dir = tempfile::tempdir().unwrap();
    let worlds = dir.path().join("worlds");
    std::fs::create_dir(&worlds).unwrap();
    std::fs::write(worlds.join("pair.world"), "oo\n==\n").unwrap();
    std::os::unix::fs::symlink(&worlds, worlds.join("again")).unwrap();
    std::os::unix::fs::symlink(".", worlds.join("here")).unwrap();
    let eval = || {
        lrc_in(
            dir.path(),
            &[
                "eval",
                "builtin:roll",
                "--rect",
                "1x2",
                "--worlds",
                "worlds",
                "--json",
            ],
        )
    };
    let (code, stdout, stderr) = eval();
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["total"], 2, "the rectangle and the world, once: {stdout}");
    let made = std::process::Command::new("mkfifo")
        .arg(worlds.join("pipe.world"))
        .status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("mkfifo is not available; FIFOs not checked");
        return;
    }
    let (code, stdout, stderr) = eval();
    assert_eq!((code, stdout.as_str()), (2, ""), "{stderr}");
    assert_eq!(
        stderr,
        "worlds/pipe.world: not a regular file (a FIFO); lrc reads regular files only\n"
    );
}

/// One start-set vocabulary: `--seeds` brings the random scheduler to a
/// command whose default is sequential, `--seed` is the first seed (as
/// `lrc sim --seed` is the one seed), and seeds with schedulers that leave
/// the random one out are refused, naming the flags, rather than ignored.
#[test]
fn the_start_set_flags_mean_the_same_on_every_command() {
    let (code, stdout, stderr) = lrc(&[
        "eval",
        "builtin:caterpillar",
        "--rect",
        "2x2",
        "--seeds",
        "2",
        "--seed",
        "5",
        "--json",
    ]);
    assert_eq!(code, 1, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let runs: Vec<(String, u64)> = v["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["scheduler"].as_str().unwrap().to_string(),
                r["seed"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        runs,
        [
            ("sequential".to_string(), 0),
            ("random".to_string(), 5),
            ("random".to_string(), 6)
        ]
    );
    for command in ["eval", "check", "diff"] {
        let mut args = vec![command];
        args.extend(match command {
            "check" => vec!["rules/eastward.lr"],
            "diff" => vec!["rules/eastward.lr", "rules/eastward.lr"],
            _ => vec!["builtin:caterpillar"],
        });
        args.extend(["--rect", "2x2", "--scheduler", "sequential", "--seeds", "3"]);
        let (code, _, stderr) = lrc(&args);
        assert_eq!(code, 2, "{command}: {stderr}");
        assert!(stderr.contains("--seeds and --seed"), "{command}: {stderr}");
    }
    // --worlds alone replaces the default rectangles: one course, one run.
    let (code, stdout, stderr) = lrc(&[
        "verify",
        "rules/eastward.lr",
        "--worlds",
        "tests/plan_worlds",
    ]);
    assert!(code <= 1, "{stderr}");
    assert!(!stdout.contains("\n2x2 "), "{stdout}");
}
