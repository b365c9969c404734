//! `lrc train` at fixed parameters without cross-validation: `--no-loo`
//! writes the model file the counted run writes, byte for byte; RLS at
//! fixed λ and γ trains beyond its leave-one-out limit; and the refusals.

use crate::common::lrc;

fn read(path: &std::path::Path) -> Vec<u8> {
    std::fs::read(path).expect("the model file is written")
}

/// `lrc train INPUT ARGS… -o DIR/NAME`: (exit code, stdout, stderr) and
/// the model file's path.
fn train(
    dir: &tempfile::TempDir,
    name: &str,
    args: &[&str],
) -> ((i32, String, String), std::path::PathBuf) {
    let out = dir.path().join(name);
    let mut all = vec!["train"];
    all.extend_from_slice(args);
    let shown = out.display().to_string();
    all.extend(["-o", shown.as_str()]);
    (lrc(&all), out)
}

#[test]
fn no_loo_writes_the_same_model_file_as_the_counted_run() {
    let dir = tempfile::tempdir().unwrap();
    for (kind, params) in [
        ("svm", ["--c", "1000", "--gamma", "0.05"]),
        ("rls", ["--lambda", "0.001", "--gamma", "0.05"]),
    ] {
        let base = ["demos/east-small.demo", "--model", kind];
        let args: Vec<&str> = base.iter().chain(&params).copied().collect();
        let ((code, counted, err), with) = train(&dir, &format!("{kind}-loo.json"), &args);
        assert_eq!(code, 0, "{err}");
        assert!(counted.starts_with("LOOCV errors of "), "{counted}");
        let mut no_loo = args.clone();
        no_loo.push("--no-loo");
        let ((code, text, err), without) = train(&dir, &format!("{kind}.json"), &no_loo);
        assert_eq!(code, 0, "{err}");
        assert!(
            text.starts_with(&format!("no cross-validation (--no-loo): {kind}, ")),
            "{text}"
        );
        assert!(!text.contains("LOOCV"), "{text}");
        assert_eq!(read(&with), read(&without), "{kind}");
        // The JSON report has no grid and no count.
        no_loo.push("--json");
        let ((code, json, err), _) = train(&dir, &format!("{kind}-json.json"), &no_loo);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(v["model"], kind);
        assert_eq!(v["grid"].as_array().map(Vec::len), Some(0));
        assert!(v["chosen"]["loocv_errors"].is_null(), "{json}");
        assert_eq!(v["chosen"]["gamma"], 0.05);
    }
}

#[test]
fn rls_at_fixed_parameters_trains_beyond_the_leave_one_out_limit() {
    let dir = tempfile::tempdir().unwrap();
    // The main job's samples three times over: beyond the limit.
    let (code, samples, err) = lrc(&["samples", "demos/", "--format", "libsvm"]);
    assert_eq!(code, 0, "{err}");
    let big = dir.path().join("big.libsvm");
    std::fs::write(&big, samples.repeat(3)).unwrap();
    let big = big.display().to_string();
    let fixed = [
        big.as_str(),
        "--model",
        "rls",
        "--lambda",
        "0.001",
        "--gamma",
        "0.05",
    ];
    let ((code, text, err), model) = train(&dir, "rls.json", &fixed);
    assert_eq!(code, 0, "{err}");
    let first = text.lines().next().unwrap_or_default();
    assert!(
        first.starts_with("no cross-validation (")
            && first.contains(" samples are beyond the RLS leave-one-out's 2000"),
        "{text}"
    );
    // The model decides: its own training windows, through lrc predict.
    let shown = model.display().to_string();
    let (code, out, err) = lrc(&["predict", &shown, "tests/fixtures/learn/probe.libsvm"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.is_empty());
    // The same set with a λ grid still needs the leave-one-out: refused.
    let grid = [
        big.as_str(),
        "--model",
        "rls",
        "--lambda-grid",
        "0.001..0.01:2",
        "--gamma",
        "0.05",
    ];
    let ((code, _, err), _) = train(&dir, "grid.json", &grid);
    assert_eq!(code, 2);
    assert!(err.contains("limited to 2000"), "{err}");
}

#[test]
fn no_loo_is_refused_where_parameters_are_searched() {
    let dir = tempfile::tempdir().unwrap();
    let input = "demos/east-small.demo";
    let ((code, _, err), out) = train(
        &dir,
        "a.json",
        &[input, "--model", "svm", "--c", "1000", "--no-loo"],
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("--no-loo needs every parameter fixed"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written");
    let folds = [
        input, "--model", "svm", "--c", "1000", "--gamma", "0.05", "--no-loo", "--folds", "3",
    ];
    let ((code, _, err), _) = train(&dir, "b.json", &folds);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--folds"), "{err}");
}
