//! `lrc train`, `lrc predict` and `lrc svs` run as a user runs them, and
//! their refusals of bad input (exit 2, a clear message).

use std::path::Path;
use std::process::Output;

use crate::common::output as lrc;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn path(dir: &tempfile::TempDir, name: &str) -> String {
    dir.path().join(name).display().to_string()
}

#[test]
fn rls_trains_predicts_and_draws_its_heatmap() {
    let dir = tempfile::tempdir().unwrap();
    let (model, heat) = (path(&dir, "rls.json"), path(&dir, "loocv.svg"));
    let o = lrc(&[
        "train",
        // The three squares, frozen: `demos/` grows.
        "tests/fixtures/learn/demos",
        "--model",
        "rls",
        "--gamma-grid",
        "0.01..0.2:4",
        "--lambda-grid",
        "1e-5..1e-1:5",
        "--heatmap",
        &heat,
        "-o",
        &model,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with("LOOCV errors of 166 samples, rls"), "{out}");
    let shown = out.replace(&model, "rls.json");
    insta::assert_snapshot!("train_rls_small_grid", shown);
    insta::assert_snapshot!(
        "heatmap_rls_small_grid",
        std::fs::read_to_string(&heat).unwrap()
    );
    // The same input gives the same bytes.
    let again = path(&dir, "again.json");
    let o2 = lrc(&[
        "train",
        // The three squares, frozen: `demos/` grows.
        "tests/fixtures/learn/demos",
        "--model",
        "rls",
        "--gamma-grid",
        "0.01..0.2:4",
        "--lambda-grid",
        "1e-5..1e-1:5",
        "-o",
        &again,
    ]);
    assert_eq!(o2.status.code(), Some(0));
    assert_eq!(
        std::fs::read(&model).unwrap(),
        std::fs::read(&again).unwrap()
    );
    assert!(out.contains("chosen: lambda = "), "{out}");
    let svg = std::fs::read_to_string(&heat).unwrap();
    assert!(svg.contains("stroke=\"red\"") && svg.contains(">lambda<"));
    let text = std::fs::read_to_string(&model).unwrap();
    assert!(text.contains("\"kind\": \"rls\"") && text.contains("east-small.demo"));
    let p = lrc(&["predict", &model, "tests/fixtures/learn/train.libsvm"]);
    assert_eq!(p.status.code(), Some(0), "{}", stderr(&p));
    let labels: Vec<String> = stdout(&p).lines().map(str::to_string).collect();
    assert_eq!(labels.len(), 166);
    // The LIBSVM file's own labels, by name: the model fits most of them.
    let truth: Vec<String> =
        std::fs::read_to_string(Path::new(ROOT).join("tests/fixtures/learn/train.libsvm"))
            .unwrap()
            .lines()
            .map(|l| {
                let n: u8 = l.split(' ').next().unwrap().parse().unwrap();
                lrc::runtime::Label::from_index(n)
                    .unwrap()
                    .name()
                    .to_string()
            })
            .collect();
    let right = labels.iter().zip(&truth).filter(|(a, b)| a == b).count();
    assert!(right > 150, "{right} of 166");
    // An RLS model has no support vectors to draw.
    let s = lrc(&["svs", &model]);
    assert_eq!(s.status.code(), Some(2));
    assert!(stderr(&s).contains("an rls model has no support vectors"));
}

#[test]
fn svm_trains_at_a_fixed_point_and_shows_its_support_vectors() {
    let dir = tempfile::tempdir().unwrap();
    let (model, sv) = (path(&dir, "svm.json"), path(&dir, "sv.svg"));
    let o = lrc(&[
        "train",
        "demos/east-small.demo",
        "--model",
        "svm",
        "--c",
        "1000",
        "--gamma",
        "0.05",
        "--json",
        "-o",
        &model,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(json["model"], "svm");
    assert_eq!(json["grid"].as_array().unwrap().len(), 1);
    assert_eq!(json["chosen"]["c"], 1000.0);
    assert!(json["chosen"]["lambda"].is_null());
    let s = lrc(&["svs", &model, "--svg", &sv]);
    assert_eq!(s.status.code(), Some(0), "{}", stderr(&s));
    assert!(stdout(&s).contains("STAY: "), "{}", stdout(&s));
    assert!(std::fs::read_to_string(&sv)
        .unwrap()
        .contains("Superposed support vectors"));
}

#[test]
fn k_fold_training_is_recorded_in_the_provenance() {
    let dir = tempfile::tempdir().unwrap();
    let model = path(&dir, "svm.json");
    let o = lrc(&[
        "train",
        "tests/fixtures/learn/train.libsvm",
        "--model",
        "svm",
        "--c-grid",
        "1000..60000:3",
        "--gamma-grid",
        "0.01..0.2:3",
        "--folds",
        "5",
        "-o",
        &model,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with("5-fold CV errors of 166 samples, svm"),
        "{}",
        stdout(&o)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    assert_eq!(json["provenance"]["validation"], "5-fold");
    // Leave-one-out, the default, writes no such field.
    let o = lrc(&[
        "train",
        "tests/fixtures/learn/train.libsvm",
        "--model",
        "svm",
        "--c",
        "1000",
        "--gamma",
        "0.05",
        "-o",
        &model,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!std::fs::read_to_string(&model)
        .unwrap()
        .contains("validation"));
}

#[test]
fn episode_windows_make_a_training_set_that_trains() {
    let dir = tempfile::tempdir().unwrap();
    let (set, model) = (path(&dir, "big.libsvm"), path(&dir, "m.json"));
    let o = lrc(&[
        "samples",
        "--episodes",
        "rules/eastward.lr",
        "--count",
        "400",
        "-o",
        &set,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&set).unwrap();
    assert_eq!(text.lines().count(), 400);
    let o = lrc(&[
        "train", &set, "--model", "svm", "--c", "1000", "--gamma", "0.05", "--folds", "4", "-o",
        &model,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    refused(
        &["samples", "--episodes", "builtin:stay", "--count", "400"],
        "distinct windows in its episodes",
    );
}

/// Runs lrc expecting exit 2 and a message containing `want`.
fn refused(args: &[&str], want: &str) {
    let o = lrc(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    assert!(
        stderr(&o).contains(want),
        "{args:?}: want {want:?} in\n{}",
        stderr(&o)
    );
}

#[test]
fn bad_parameters_and_grids_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = path(&dir, "m.json");
    let train = |extra: &[&str]| {
        let mut a = vec!["train", "tests/fixtures/learn/train.libsvm", "-o", &out];
        a.extend_from_slice(extra);
        a.into_iter().map(str::to_string).collect::<Vec<_>>()
    };
    let run = |extra: &[&str], want: &str| {
        let a = train(extra);
        refused(&a.iter().map(String::as_str).collect::<Vec<_>>(), want);
    };
    run(
        &["--model", "svm", "--c", "0"],
        "--c must be a number from 1e-3 to 1e7, not 0",
    );
    run(
        &["--model", "svm", "--gamma=-1"],
        "--gamma must be a number from 1e-4 to 1e2, not -1",
    );
    run(
        &["--model", "rls", "--lambda", "0"],
        "--lambda must be a number from 1e-9 to 1e3, not 0",
    );
    // Values the solvers cannot work with are bad flags (exit 2), not a
    // solver failure (exit 3).
    run(
        &["--model", "rls", "--lambda", "1e308"],
        "--lambda must be a number from 1e-9 to 1e3, not 1e308",
    );
    run(
        &["--model", "rls", "--lambda", "1e-320"],
        "--lambda must be a number from 1e-9 to 1e3, not 1e-320",
    );
    run(
        &["--model", "svm", "--c", "1e308", "--gamma", "1e-308"],
        "--c must be a number from 1e-3 to 1e7, not 1e308",
    );
    run(
        &["--model", "svm", "--gamma", "1e-308"],
        "--gamma must be a number from 1e-4 to 1e2, not 1e-308",
    );
    run(
        &["--model", "svm", "--gamma", "NaN"],
        "--gamma must be a number from 1e-4 to 1e2, not NaN",
    );
    run(
        &["--model", "svm", "--c-grid", "1..1e308:3"],
        "every value of --c-grid must be a number from 1e-3 to 1e7, not 1e308",
    );
    run(
        &["--model", "svm", "--c-grid", "1000..60000"],
        "--c-grid: `1000..60000` is not a grid LO..HI:N (no `:N`)",
    );
    run(
        &["--model", "svm", "--gamma-grid", "0.2..0.1:3"],
        "--gamma-grid: a grid needs 0 < LO <= HI",
    );
    run(
        &["--model", "rls", "--lambda-grid", "1e-5..1:0"],
        "--lambda-grid: a grid needs 1 to 1000 points",
    );
    run(
        &["--model", "svm", "--lambda", "1"],
        "--lambda and --lambda-grid are for --model rls",
    );
    run(
        &["--model", "svm", "--folds", "167"],
        "167-fold cross-validation needs at least 167 samples; the training set has 166",
    );
    run(
        &["--model", "svm", "--folds", "1"],
        "k-fold cross-validation needs 2 folds at least, not 1",
    );
    run(
        &["--model", "rls", "--folds", "5"],
        "k-fold cross-validation is for the SVM",
    );
    assert!(!Path::new(&out).exists());
}

#[test]
fn bad_training_sets_and_model_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = path(&dir, "m.json");
    let one = path(&dir, "one.libsvm");
    std::fs::write(&one, "3 25:1\n3 25:1 27:1\n").unwrap();
    refused(
        &["train", &one, "--model", "svm", "-o", &out],
        &format!("the training set of {one} has a single class: all 2 samples are labelled E"),
    );
    let empty = path(&dir, "empty.libsvm");
    std::fs::write(&empty, "# nothing\n").unwrap();
    refused(
        &["train", &empty, "--model", "rls", "-o", &out],
        &format!("the training set of {empty} has no sample"),
    );
    let samples = "tests/fixtures/learn/train.libsvm";
    let damaged = path(&dir, "damaged.json");
    std::fs::write(
        &damaged,
        "{\"lrc_model\": 1, \"kind\": \"svm\",\n  \"params\": [",
    )
    .unwrap();
    refused(&["predict", &damaged, samples], "damaged.json:2:");
    let other = path(&dir, "v2.json");
    std::fs::write(&other, "{\"lrc_model\": 2}").unwrap();
    refused(
        &["predict", &other, samples],
        "model file format version 2, but this lrc reads version 1",
    );
    let not_model = path(&dir, "x.json");
    std::fs::write(&not_model, "{\"modules\": []}").unwrap();
    refused(&["svs", &not_model], "not an lrc model file");
}
