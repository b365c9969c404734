//! `lrc compile` through the binary: bad input exits 2 and writes nothing;
//! a small run writes a table that `lrc fmt --check` accepts and prints the
//! report.

use std::path::Path;

use crate::common::output as lrc;

/// Runs a bad compile, checks exit 2 and no output file; returns stderr.
fn refused(args: &[&str], out: &Path) -> String {
    let o = lrc(args);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!out.exists(), "nothing is written");
    String::from_utf8(o.stderr).unwrap()
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rules.lr");
    let o = out.to_str().unwrap();
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let err = refused(&["compile", empty.to_str().unwrap(), "-o", o], &out);
    assert!(err.contains("no .demo files"), "{err}");
    let err = refused(&["compile", "demos/", "-o", o, "--rect", "3by4"], &out);
    assert!(
        err.contains("for '--rect <ROWSxCOLS>': `3by4` is not a rectangle: expected ROWSxCOLS"),
        "{err}"
    );
    let err = refused(&["compile", "demos/", "-o", o, "--rect", "0..3x2"], &out);
    assert!(err.contains("each side needs 1 ≤ A ≤ B"), "{err}");
    let missing = dir.path().join("nope").join("rules.lr");
    let err = refused(
        &["compile", "demos/", "-o", missing.to_str().unwrap()],
        &missing,
    );
    assert!(err.contains("does not exist"), "{err}");
    let err = refused(
        &[
            "compile",
            "demos/",
            "-o",
            o,
            "--worlds",
            empty.to_str().unwrap(),
        ],
        &out,
    );
    assert!(err.contains("no .world files"), "{err}");
    let err = refused(
        &[
            "compile", "demos/", "-o", o, "--model", "svm", "--lambda", "0.1",
        ],
        &out,
    );
    assert!(err.contains("--lambda is for --model rls"), "{err}");
    let err = refused(&["compile", "demos/", "-o", o, "--gamma=-1"], &out);
    assert!(
        err.contains("--gamma must be a number from 1e-4 to 1e2, not -1"),
        "{err}"
    );
    // Values the solvers cannot work with are bad flags (exit 2), not a
    // solver failure (exit 3).
    for (flags, want) in [
        (
            &["--model", "rls", "--lambda", "1e308"][..],
            "--lambda must be a number from 1e-9 to 1e3, not 1e308",
        ),
        (
            &["--model", "rls", "--lambda", "1e-320"],
            "--lambda must be a number from 1e-9 to 1e3, not 1e-320",
        ),
        (
            &["--c", "1e308", "--gamma", "1e-308"],
            "--c must be a number from 1e-3 to 1e7, not 1e308",
        ),
        (
            &["--gamma", "1e-308"],
            "--gamma must be a number from 1e-4 to 1e2, not 1e-308",
        ),
    ] {
        let mut args = vec!["compile", "demos/", "-o", o];
        args.extend_from_slice(flags);
        let err = refused(&args, &out);
        assert!(err.contains(want), "{flags:?}: {err}");
    }
    // A state bound for --verify that no machine holds.
    let err = refused(
        &[
            "compile",
            "demos/",
            "-o",
            o,
            "--verify",
            "--verify-max-states",
            "1000000000000",
        ],
        &out,
    );
    assert!(
        err.contains("--verify-max-states 1000000000000: a search of that many states may need"),
        "{err}"
    );
    let rust = dir.path().join("no-such-folder/rules.rs");
    let r = rust.to_str().unwrap();
    let err = refused(&["compile", "demos/", "-o", o, "--rust", r], &out);
    assert!(err.contains("does not exist"), "{err}");
    assert!(!rust.parent().unwrap().exists());
    // --c-file beside a table that is not written, or not named NAME.c.
    let o2 = lrc(&["compile", "demos/", "--c-file"]);
    assert_eq!(o2.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o2.stderr).contains("needs -o"));
    let txt = dir.path().join("rules.txt");
    let err = refused(
        &[
            "compile",
            "demos/",
            "-o",
            o,
            "--c-file",
            txt.to_str().unwrap(),
        ],
        &out,
    );
    assert!(err.contains("must be named NAME.c"), "{err}");
    assert!(!txt.exists());
}

/// Demonstrations whose training set has one class, or none, are refused
/// with the files named, and the class.
#[test]
fn a_training_set_of_one_class_or_none_names_the_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rules.lr");
    let o = out.to_str().unwrap();
    let one = dir.path().join("one.demo");
    std::fs::write(
        &one,
        "demo only\ndecisions only\nstart\n  AB\n  ==\nA decides STAY\nB decides STAY\nend\n",
    )
    .unwrap();
    let none = dir.path().join("none.demo");
    std::fs::write(&none, "demo still\nstart\n  oo\n  ==\nend\n").unwrap();
    let (one_s, none_s) = (one.to_str().unwrap(), none.to_str().unwrap());
    let err = refused(&["compile", one_s, "-o", o], &out);
    assert!(
        err.contains(&format!(
            "the training set of {one_s} has a single class: all 2 samples are labelled STAY"
        )),
        "{err}"
    );
    let err = refused(&["compile", none_s, "-o", o], &out);
    assert!(
        err.contains(&format!("the training set of {none_s} has no sample")),
        "{err}"
    );
    let err = refused(&["compile", one_s, none_s, "-o", o], &out);
    assert!(
        err.contains(&format!(
            "the training set of the 2 files {one_s}, {none_s} has a single class"
        )),
        "{err}"
    );
}

#[test]
fn a_small_compile_writes_a_canonical_table_and_reports() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rules.lr");
    let problems = dir.path().join("problems.json");
    let rust = dir.path().join("rules.rs");
    let args = [
        "compile",
        "demos/",
        "-o",
        out.to_str().unwrap(),
        "--c",
        "1000",
        "--gamma",
        "0.01",
        "--rect",
        "2..3x2..4",
        "--seeds",
        "2",
        "--state-bound",
        "200",
        "--problems",
        problems.to_str().unwrap(),
        "--rust",
        rust.to_str().unwrap(),
        "--c-file",
    ];
    let o = lrc(&args);
    let report = String::from_utf8(o.stdout).unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{report}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for line in ["model ", "windows ", "rules ", "stages ", "table "] {
        assert!(report.contains(line), "no `{line}` line in\n{report}");
    }
    assert!(
        report.contains("the same moves as the model in every episode"),
        "{report}"
    );
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("meta model \"svm\""));
    // --rust writes what `lrc emit --rust` makes of the written table.
    let table = lrc::rules::parse(&lrc::Source::new("t.lr", text.clone())).unwrap();
    let generated = lrc::emit::rust::generate(
        &table,
        out.to_str().unwrap(),
        &lrc::emit::rust::RustSettings::default(),
    )
    .unwrap();
    assert_eq!(std::fs::read_to_string(&rust).unwrap(), generated);
    // --c-file without a FILE writes `lrc emit --c`'s pair beside the table.
    let c = lrc::emit::c::generate(&table, out.to_str().unwrap(), "rules.h");
    let read = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
    assert_eq!(read("rules.c"), c.source);
    assert_eq!(read("rules.h"), c.header);
    let fmt = lrc(&["fmt", "--check", out.to_str().unwrap()]);
    assert_eq!(
        fmt.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&fmt.stderr)
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&problems).unwrap()).unwrap();
    assert!(!doc["problems"].as_array().unwrap().is_empty());
    // The same again is byte-identical; --json gives the report as data.
    let again = dir.path().join("again.lr");
    let mut args2 = args.to_vec();
    args2[3] = again.to_str().unwrap();
    args2.push("--json");
    let o = lrc(&args2);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&again).unwrap(), text);
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(json["evaluation"]["differing"].as_array().unwrap().len(), 0);
    assert!(json["rules"].as_u64().unwrap() > 0);
}

/// `--verify` adds the verifier's verdicts on the small starts to the
/// report and the JSON, and a verdict that fails makes the exit code 1 with
/// the table still written; the held-out line names its episodes. (A
/// frozen copy of the flat demonstrations, so the verdicts stay put while
/// `demos/` grows.)
#[test]
fn verify_and_held_out_go_into_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rules.lr");
    let args = [
        "compile",
        "tests/fixtures/compile/baseline/",
        "-o",
        out.to_str().unwrap(),
        "--c",
        "1000",
        "--gamma",
        "0.01",
        "--rect",
        "2..3x2..3",
        "--seeds",
        "2",
        "--state-bound",
        "200",
        "--verify",
    ];
    let o = lrc(&args);
    let report = String::from_utf8(o.stdout).unwrap();
    assert!(out.exists());
    assert!(
        report.contains("held out   23 episodes the enumeration never ran (random seeds 2..4"),
        "{report}"
    );
    assert!(
        report.contains("verify     every turn order from 4 small starts"),
        "{report}"
    );
    for start in ["2x2", "2x3", "3x2", "3x3"] {
        assert!(
            report.contains(&format!("\n           {start} ")),
            "no verdict for {start} in\n{report}"
        );
    }
    // The guarded table never disconnects the robot, under any turn order,
    // but it gets stuck (the small model is poor), so the compile reports
    // a failure.
    for start in ["2x2", "2x3", "3x2", "3x3"] {
        let line = report
            .lines()
            .find(|l| l.starts_with(&format!("           {start} ")))
            .unwrap();
        assert!(line.contains("safety holds"), "{line}");
    }
    assert!(report.contains("progress fails"), "{report}");
    assert_eq!(o.status.code(), Some(1), "{report}");
    let mut json_args = args.to_vec();
    json_args.push("--json");
    let o = lrc(&json_args);
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(doc["verify"]["clean"], false);
    assert_eq!(doc["verify"]["starts"].as_array().unwrap().len(), 4);
    assert_eq!(doc["evaluation"]["held_out"]["episodes"], 23);
    // Without --verify the same compile has no verdicts and exits 0.
    let o = lrc(&args[..args.len() - 1]);
    assert_eq!(o.status.code(), Some(0));
    assert!(!String::from_utf8(o.stdout).unwrap().contains("verify "));
}
