//! lrc's learners against scikit-learn: the committed fixture
//! `tests/fixtures/learn/sklearn_reference.json` (written by
//! `scripts/sklearn_reference.py`; no Python here) must be matched on 100%
//! of the predictions, on the support vectors per class and on the LOOCV
//! error counts; and the LOOCV shortcuts must equal full refits on the demo
//! set.
//!
//! The training and probe windows the script read are fixtures too; this
//! test checks they still are the demos' (`LRC_UPDATE_FIXTURES=1` rewrites
//! them). Probe windows: every module's window after one more legal move
//! of any module, from every world the demonstrations pass through, less
//! the training windows.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use lrc::dataset::TrainingSet;
use lrc::learn::{
    fit_rls, fit_svm, rls_loocv_errors, svm_loocv_errors, svm_loocv_errors_by_refit, RlsParams,
    SvmParams,
};
use lrc::runtime::{Controller, Label, WindowKey};

const FIX: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/learn");

/// The flat-floor demonstrations, which the fixtures were made from
/// (`demos/` also holds the obstacle demonstration, tested in `courses.rs`).
fn demos() -> lrc::demo::DemoSet {
    // The three squares as the reference was computed on them (a frozen
    // copy: `demos/` grows, the reference does not).
    lrc::demo::load(&[PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/learn/demos"
    ))])
    .unwrap()
}

fn probe_windows(set: &lrc::demo::DemoSet, training: &BTreeSet<WindowKey>) -> Vec<WindowKey> {
    let mut worlds = Vec::new();
    for d in &set.demos {
        worlds.push(d.start.clone());
        worlds.extend(d.moves.iter().map(|m| m.after.clone()));
    }
    let mut out = BTreeSet::new();
    for w in &worlds {
        for &p in w.modules() {
            for dir in Label::DIRECTIONS {
                let mut next = w.clone();
                if next.make_move(p, dir).is_ok() {
                    out.extend(next.modules().iter().map(|&q| next.window(q)));
                }
            }
        }
    }
    out.retain(|k| !training.contains(k));
    out.into_iter().collect()
}

fn libsvm_line(label: Label, key: WindowKey) -> String {
    let mut s = label.index().to_string();
    for i in 0..50 {
        if key.bits() >> i & 1 == 1 {
            s.push_str(&format!(" {}:1", i + 1));
        }
    }
    s + "\n"
}

/// Checks (or, with LRC_UPDATE_FIXTURES, writes) a fixture file.
fn fixture(name: &str, text: &str) {
    let path = Path::new(FIX).join(name);
    if std::env::var_os("LRC_UPDATE_FIXTURES").is_some() {
        std::fs::write(&path, text).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap();
    assert!(
        committed == text,
        "{name} is stale: rerun with LRC_UPDATE_FIXTURES=1, then the script"
    );
}

struct Data {
    train: Vec<(WindowKey, Label)>,
    probe: Vec<WindowKey>,
}

fn data() -> Data {
    let set = demos();
    let ts = TrainingSet::from_demos(&set);
    let train: Vec<(WindowKey, Label)> = ts.samples.iter().map(|s| (s.key, s.label)).collect();
    let keys: BTreeSet<WindowKey> = train.iter().map(|d| d.0).collect();
    let probe = probe_windows(&set, &keys);
    fixture("train.libsvm", &lrc::dataset::write_libsvm(&ts));
    fixture(
        "probe.libsvm",
        &probe
            .iter()
            .map(|&k| libsvm_line(Label::Stay, k))
            .collect::<String>(),
    );
    Data { train, probe }
}

fn reference() -> serde_json::Value {
    let text = std::fs::read_to_string(Path::new(FIX).join("sklearn_reference.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn labels(v: &serde_json::Value) -> Vec<u8> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap() as u8)
        .collect()
}

fn predictions(m: &impl Controller, keys: impl Iterator<Item = WindowKey>) -> Vec<u8> {
    keys.map(|k| m.decide(k).index()).collect()
}

/// Where two label lists differ, for the failure message.
fn differences(a: &[u8], b: &[u8]) -> Vec<usize> {
    (0..a.len()).filter(|&i| a[i] != b[i]).collect()
}

#[test]
fn svm_agrees_with_libsvm() {
    let d = data();
    let r = reference();
    assert_eq!(r["n_train"].as_u64().unwrap() as usize, d.train.len());
    assert_eq!(r["n_probe"].as_u64().unwrap() as usize, d.probe.len());
    for e in r["svm"].as_array().unwrap() {
        let (c, gamma) = (e["c"].as_f64().unwrap(), e["gamma"].as_f64().unwrap());
        let params = SvmParams::builder().c(c).gamma(gamma).build().unwrap();
        let model = fit_svm(&d.train, &params).unwrap();
        let want = labels(&e["train_predictions"]);
        let got = predictions(&model, d.train.iter().map(|t| t.0));
        assert_eq!(
            got,
            want,
            "C {c} gamma {gamma}: training windows {:?}",
            differences(&got, &want)
        );
        let want = labels(&e["probe_predictions"]);
        let got = predictions(&model, d.probe.iter().copied());
        assert_eq!(
            got,
            want,
            "C {c} gamma {gamma}: probe windows {:?}",
            differences(&got, &want)
        );
        let mut ours: BTreeMap<String, Vec<u64>> = BTreeMap::new();
        for sv in model.support_vectors() {
            ours.entry(sv.label.index().to_string())
                .or_default()
                .push(sv.key.bits());
        }
        let theirs: BTreeMap<String, Vec<u64>> =
            serde_json::from_value(e["support_vectors"].clone()).unwrap();
        assert_eq!(ours, theirs, "C {c} gamma {gamma}: support vectors");
        let errors = svm_loocv_errors(&d.train, &params).unwrap();
        assert_eq!(
            errors as u64,
            e["loocv_errors"].as_u64().unwrap(),
            "C {c} gamma {gamma}: LOOCV"
        );
    }
}

#[test]
fn rls_agrees_with_kernel_ridge() {
    let d = data();
    let r = reference();
    for e in r["rls"].as_array().unwrap() {
        let (lambda, gamma) = (e["lambda"].as_f64().unwrap(), e["gamma"].as_f64().unwrap());
        let params = RlsParams::builder()
            .lambda(lambda)
            .gamma(gamma)
            .build()
            .unwrap();
        let model = fit_rls(&d.train, &params).unwrap();
        let want = labels(&e["train_predictions"]);
        let got = predictions(&model, d.train.iter().map(|t| t.0));
        assert_eq!(
            got,
            want,
            "lambda {lambda} gamma {gamma}: training {:?}",
            differences(&got, &want)
        );
        let want = labels(&e["probe_predictions"]);
        let got = predictions(&model, d.probe.iter().copied());
        assert_eq!(
            got,
            want,
            "lambda {lambda} gamma {gamma}: probe {:?}",
            differences(&got, &want)
        );
        let errors = rls_loocv_errors(&d.train, &params).unwrap();
        assert_eq!(
            errors as u64,
            e["loocv_errors"].as_u64().unwrap(),
            "lambda {lambda} gamma {gamma}: LOOCV"
        );
    }
}

#[test]
fn svm_loocv_shortcut_equals_full_refits_on_the_demos() {
    let d = data();
    let params = SvmParams::builder().c(1000.0).gamma(0.2).build().unwrap();
    assert_eq!(
        svm_loocv_errors(&d.train, &params).unwrap(),
        svm_loocv_errors_by_refit(&d.train, &params).unwrap()
    );
}

#[test]
fn rls_loocv_closed_form_equals_full_refits_on_the_demos() {
    let d = data();
    for (lambda, gamma) in [(1e-5, 0.01), (1e-3, 0.1), (0.1, 0.2)] {
        let params = RlsParams::builder()
            .lambda(lambda)
            .gamma(gamma)
            .build()
            .unwrap();
        assert_eq!(
            rls_loocv_errors(&d.train, &params).unwrap(),
            lrc::learn::rls_loocv_errors_by_refit(&d.train, &params).unwrap(),
            "lambda {lambda} gamma {gamma}"
        );
    }
}

/// The default SVM grid (what `lrc compile` and `lrc train` run) reuses
/// each γ's solutions across its C column; every one of its 100 counts must
/// equal the same point's leave-one-out counted alone, and the grid's four
/// corners must equal full refits (the shortcut itself is exact).
#[test]
fn the_default_svm_grid_equals_point_by_point_loocv_and_refits_at_its_corners() {
    use lrc::learn::{loocv_grid, GridSettings, ModelKind, PointParams};
    let d = data();
    let grid = loocv_grid(
        &d.train,
        &GridSettings::builder(ModelKind::Svm).build(),
        &lrc::progress::Silent,
    )
    .unwrap();
    assert_eq!(grid.points.len(), 100);
    let (c_first, c_last) = (grid.c_values[0], *grid.c_values.last().unwrap());
    let (g_first, g_last) = (grid.gamma_values[0], *grid.gamma_values.last().unwrap());
    let mut refits = 0;
    for point in &grid.points {
        let PointParams::Svm(params) = point.params else {
            panic!("an SVM grid holds SVM points")
        };
        let alone = svm_loocv_errors(&d.train, &params).unwrap();
        assert_eq!(point.loocv_errors, alone, "{params:?}: grid vs alone");
        let corner =
            [c_first, c_last].contains(&params.c()) && [g_first, g_last].contains(&params.gamma());
        if corner {
            let refit = svm_loocv_errors_by_refit(&d.train, &params).unwrap();
            assert_eq!(alone, refit, "{params:?}: shortcut vs refit");
            refits += 1;
        }
    }
    assert_eq!(refits, 4);
}
