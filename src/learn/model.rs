//! The model file: a trained classifier as versioned JSON.
//!
//! ```json
//! {"lrc_model": 1, "kind": "svm", "params": {"c": 1000.0, "gamma": 0.05},
//!  "classes": ["STAY", "E"], "support_vectors": [{"key": 16777216, "label": "STAY"}, …],
//!  "pairs": [{"positive": "STAY", "negative": "E", "bias": 0.1, "coef": [[0, 3.2], …]}],
//!  "provenance": {"lrc_version": "0.1.0", "inputs": [{"path": "demos/a.demo", "sha256": "…"}]}}
//! ```
//! An RLS model has `"kind": "rls"`, `params` {lambda, gamma} and `points`
//! [{key, coef: one per class}] instead of support vectors and pairs. Keys
//! are the 50-bit window keys as integers (exact in JSON doubles); floats
//! are written shortest-round-trip and read back exactly (serde_json's
//! `float_roundtrip`), so a loaded model decides bit for bit like the one
//! that was saved.
//!
//! A key design decision is to check the version before anything else and
//! then everything a decision relies on (valid keys, classes ascending,
//! pairs in LIBSVM order, indices in range, finite numbers): a damaged file
//! is a diagnostic, never a panic or a silently different controller.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::rls::{RlsModel, RlsParams};
use super::svm::{class_pairs, SupportVector, SvmModel, SvmPair, SvmParams};
use super::{Classifier, Model};
use crate::diag::{Diagnostic, Location, Result, Source};
use crate::runtime::{Label, WindowKey};

/// The model file format this lrc writes and reads.
pub const FORMAT_VERSION: u32 = 1;

/// Where a model came from: the lrc that trained it and the hashes of its
/// input files.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    pub lrc_version: String,
    pub inputs: Vec<InputHash>,
    /// How the parameters were validated when not by leave-one-out
    /// (`"10-fold"`); absent for leave-one-out, the default, so files of
    /// earlier lrc versions read and write unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<String>,
}

/// One input file and the SHA-256 of its text.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputHash {
    pub path: String,
    pub sha256: String,
}

impl Default for Provenance {
    fn default() -> Provenance {
        Provenance {
            lrc_version: env!("CARGO_PKG_VERSION").to_string(),
            inputs: Vec::new(),
            validation: None,
        }
    }
}

impl Provenance {
    /// This lrc and the given sources, in the order given.
    pub fn of_sources(sources: &[Source]) -> Provenance {
        Provenance {
            inputs: sources
                .iter()
                .map(|s| InputHash {
                    path: s.path.clone(),
                    sha256: sha256_hex(s.file_text().as_bytes()),
                })
                .collect(),
            ..Provenance::default()
        }
    }
}

/// The SHA-256 of `bytes` in lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    lrc_model: u32,
    kind: String,
    params: Params,
    classes: Vec<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    support_vectors: Option<Vec<FileSv>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pairs: Option<Vec<FilePair>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    points: Option<Vec<FilePoint>>,
    provenance: Provenance,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    c: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    lambda: Option<f64>,
    gamma: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSv {
    key: u64,
    label: String,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FilePair {
    positive: String,
    negative: String,
    bias: f64,
    coef: Vec<(u32, f64)>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FilePoint {
    key: u64,
    coef: Vec<f64>,
}

fn names(labels: &[Label]) -> Vec<String> {
    labels.iter().map(|l| l.name().to_string()).collect()
}

/// The model file text of `model`, pretty-printed, ending in a newline.
pub(crate) fn to_json(model: &Model) -> String {
    let file = match &model.classifier {
        Classifier::Svm(m) => File {
            lrc_model: FORMAT_VERSION,
            kind: "svm".into(),
            params: Params {
                c: Some(m.params.c()),
                lambda: None,
                gamma: m.params.gamma(),
            },
            classes: names(&m.classes),
            support_vectors: Some(
                m.support_vectors
                    .iter()
                    .map(|sv| FileSv {
                        key: sv.key.bits(),
                        label: sv.label.name().into(),
                    })
                    .collect(),
            ),
            pairs: Some(
                m.pairs
                    .iter()
                    .map(|p| FilePair {
                        positive: p.positive.name().into(),
                        negative: p.negative.name().into(),
                        bias: p.bias,
                        coef: p.coef.clone(),
                    })
                    .collect(),
            ),
            points: None,
            provenance: model.provenance.clone(),
        },
        Classifier::Rls(m) => File {
            lrc_model: FORMAT_VERSION,
            kind: "rls".into(),
            params: Params {
                c: None,
                lambda: Some(m.params.lambda()),
                gamma: m.params.gamma(),
            },
            classes: names(&m.classes),
            support_vectors: None,
            pairs: None,
            points: Some(
                m.points
                    .iter()
                    .enumerate()
                    .map(|(i, k)| FilePoint {
                        key: k.bits(),
                        coef: m.coefficients(i).to_vec(),
                    })
                    .collect(),
            ),
            provenance: model.provenance.clone(),
        },
    };
    serde_json::to_string_pretty(&file).expect("a model serialises") + "\n"
}

/// A diagnostic at serde_json's line and column.
fn json_error(source: &Source, e: &serde_json::Error) -> Diagnostic {
    let msg = e.to_string();
    // serde_json appends " at line L column C"; the location says it.
    let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
    let mut d = Diagnostic::file(&source.path, format!("not a valid lrc model file: {msg}"));
    if e.line() > 0 {
        d.location = Some(Location {
            path: source.path.clone(),
            line: e.line(),
            col: e.column().max(1),
        });
        d.source_line = source.text.lines().nth(e.line() - 1).map(str::to_string);
    }
    d
}

/// Reads a model file. A file that is not JSON, not a model, of another
/// format version or inconsistent is a diagnostic (exit 2).
pub fn load_model(source: &Source) -> Result<Model> {
    let value: serde_json::Value =
        serde_json::from_str(&source.text).map_err(|e| json_error(source, &e))?;
    let bad = |msg: String| Diagnostic::file(&source.path, msg);
    match value.get("lrc_model") {
        None => {
            return Err(
                bad("not an lrc model file (it has no \"lrc_model\" version field)".into()).into(),
            )
        }
        Some(v) if v.as_u64() == Some(FORMAT_VERSION as u64) => {}
        Some(v) => {
            return Err(bad(format!(
                "model file format version {v}, but this lrc reads version {FORMAT_VERSION}"
            ))
            .with_note("retrain the model with this lrc (`lrc train`)")
            .into())
        }
    }
    let file: File = serde_json::from_str(&source.text).map_err(|e| json_error(source, &e))?;
    let classifier = check(file.kind.as_str(), &file).map_err(bad)?;
    Ok(Model {
        classifier,
        provenance: file.provenance,
    })
}

fn label(name: &str) -> std::result::Result<Label, String> {
    name.parse::<Label>()
        .map_err(|_| format!("`{name}` is not a label (STAY, N, NE, E, SE, S, SW, W, NW)"))
}

fn key(bits: u64) -> std::result::Result<WindowKey, String> {
    WindowKey::from_bits(bits).map_err(|e| format!("{bits} is not a window key: {e}"))
}

fn finite(what: &str, v: f64) -> std::result::Result<f64, String> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{what} is not a finite number"))
    }
}

/// Checks a parsed file and builds its classifier.
fn check(kind: &str, file: &File) -> std::result::Result<Classifier, String> {
    let classes = file
        .classes
        .iter()
        .map(|c| label(c))
        .collect::<std::result::Result<Vec<_>, _>>()?;
    if classes.len() < 2 || classes.windows(2).any(|w| w[0] >= w[1]) {
        return Err("`classes` must list two labels or more, ascending, each once".into());
    }
    let param_error = |e: crate::Error| e.to_string();
    match kind {
        "svm" => {
            let c = file.params.c.ok_or("an svm model needs params.c")?;
            let params = SvmParams::builder()
                .c(c)
                .gamma(file.params.gamma)
                .build()
                .map_err(param_error)?;
            let svs = file
                .support_vectors
                .as_ref()
                .ok_or("an svm model needs `support_vectors`")?;
            let support_vectors = svs
                .iter()
                .map(|sv| {
                    let l = label(&sv.label)?;
                    if !classes.contains(&l) {
                        return Err(format!("support vector label {l} is not in `classes`"));
                    }
                    Ok(SupportVector {
                        key: key(sv.key)?,
                        label: l,
                    })
                })
                .collect::<std::result::Result<Vec<_>, String>>()?;
            let file_pairs = file.pairs.as_ref().ok_or("an svm model needs `pairs`")?;
            let expected = class_pairs(&classes);
            if file_pairs.len() != expected.len() {
                return Err(format!(
                    "{} classes need {} pairs, the file has {}",
                    classes.len(),
                    expected.len(),
                    file_pairs.len()
                ));
            }
            let mut pairs = Vec::new();
            for (fp, &(a, b)) in file_pairs.iter().zip(&expected) {
                if label(&fp.positive)? != a || label(&fp.negative)? != b {
                    return Err(format!(
                        "pairs must be in LIBSVM order: expected {a} against {b}, found {} against {}",
                        fp.positive, fp.negative
                    ));
                }
                for &(i, v) in &fp.coef {
                    if i as usize >= support_vectors.len() {
                        return Err(format!(
                            "pair {a}/{b}: support vector index {i} is out of range"
                        ));
                    }
                    finite("a coefficient", v)?;
                }
                pairs.push(SvmPair {
                    positive: a,
                    negative: b,
                    bias: finite("a bias", fp.bias)?,
                    coef: fp.coef.clone(),
                });
            }
            Ok(Classifier::Svm(SvmModel::from_parts(
                params,
                classes,
                support_vectors,
                pairs,
            )))
        }
        "rls" => {
            let lambda = file
                .params
                .lambda
                .ok_or("an rls model needs params.lambda")?;
            let params = RlsParams::builder()
                .lambda(lambda)
                .gamma(file.params.gamma)
                .build()
                .map_err(param_error)?;
            let file_points = file.points.as_ref().ok_or("an rls model needs `points`")?;
            let mut points = Vec::new();
            let mut coef = Vec::new();
            for p in file_points {
                points.push(key(p.key)?);
                if p.coef.len() != classes.len() {
                    return Err(format!(
                        "point {}: {} coefficients for {} classes",
                        p.key,
                        p.coef.len(),
                        classes.len()
                    ));
                }
                for &v in &p.coef {
                    coef.push(finite("a coefficient", v)?);
                }
            }
            Ok(Classifier::Rls(RlsModel::from_parts(
                params, classes, points, coef,
            )))
        }
        other => Err(format!(
            "unknown model kind `{other}` (expected svm or rls)"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::svm::tests::synthetic;
    use crate::learn::{fit_rls, fit_svm};
    use crate::runtime::Controller;

    fn svm() -> Model {
        let p = SvmParams::builder().c(1000.0).gamma(0.1).build().unwrap();
        Model::new(Classifier::Svm(fit_svm(&synthetic(), &p).unwrap()))
    }

    #[test]
    fn models_round_trip_exactly() {
        let rls = RlsParams::builder()
            .lambda(1e-3)
            .gamma(0.1)
            .build()
            .unwrap();
        let rls = Model::new(Classifier::Rls(fit_rls(&synthetic(), &rls).unwrap()));
        for m in [svm(), rls] {
            let text = m.to_json();
            let back = load_model(&Source::new("m.json", text.clone())).unwrap();
            assert_eq!(back, m);
            assert_eq!(back.to_json(), text);
            for (k, _) in synthetic() {
                assert_eq!(back.decide(k), m.decide(k));
            }
        }
    }

    #[test]
    fn damaged_files_are_diagnosed() {
        let good = svm().to_json();
        let cases = [
            ("{", "m.json:1:1: error: not a valid lrc model file"),
            ("[1, 2]", "no \"lrc_model\" version field"),
            (
                &good.replacen("\"lrc_model\": 1", "\"lrc_model\": 7", 1),
                "format version 7, but this lrc reads version 1",
            ),
            (
                &good.replacen("\"kind\": \"svm\"", "\"kind\": \"tree\"", 1),
                "unknown model kind `tree`",
            ),
            (
                &good.replacen("\"STAY\"", "\"UP\"", 1),
                "`UP` is not a label",
            ),
            (
                &good.replacen("\"gamma\": 0.1", "\"gamma\": -0.1", 1),
                "gamma must be a positive number",
            ),
            (
                &good.replacen("\"key\": ", "\"key\": 1", 1),
                "is not a window key",
            ),
        ];
        for (text, want) in cases {
            let err = load_model(&Source::new("m.json", text))
                .unwrap_err()
                .to_string();
            assert!(err.contains(want), "want {want:?} in:\n{err}");
        }
    }
}
