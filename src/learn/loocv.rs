//! Cross-validation (seed eq. 1, zero-one loss) over a grid of
//! parameters, and the choice of the best point: leave-one-out by default,
//! k-fold on request ([`Validation`]).
//!
//! A key design decision is that every shortcut is exact, not approximate:
//! - SVM: a fold removes copies of some merged points. Removing points that
//!   are not support vectors of a binary problem leaves its optimum
//!   unchanged, so only the problems where a removed point is a support
//!   vector are re-solved, on exactly the data a refit would see. Each is
//!   first answered by warm starts ([`WarmStart`]: the full solution as it
//!   is, the last C's fold solution as it is or on its active sets, the
//!   full solution's active sets), each accepted only when the fold's
//!   optimality conditions hold ([`BinaryDual::kkt_holds`]), and otherwise
//!   by the decomposition solver seeded with the full solution's α. A fold
//!   that leaves a class without samples drops that class's pairs, as a
//!   model trained on the rest would not have them. In leave-one-out,
//!   repeated (window, label) samples share one fold. The C values of a γ
//!   are solved in increasing order, each dual (full and per fold) warm
//!   started from its solution at the previous C.
//! - SVM, the vote bound: a leave-one-out fold re-solves only the pairs its
//!   point is a support vector of; before each, when every way the pairs
//!   still unsolved could vote gives the point the same predicted class
//!   ([`vote_regardless`]), the prediction is known and they are not solved.
//! - SVM, along C: once no α of any solution in play (the full problems'
//!   and the folds') is at its bound C·w, every one of them stays optimal at
//!   every larger C, so the remaining C values of that γ have the same
//!   counts and are not solved.
//! - RLS: the closed form of [`super::rls`], one eigen-decomposition per γ,
//!   up to [`super::rls::LOO_LIMIT`] samples.
//!
//! The slow references ([`svm_loocv_errors_by_refit`],
//! [`rls_loocv_errors_by_refit`]) refit for every sample; tests check both
//! give the same counts. One driver runs the γ columns of either model in
//! parallel with rayon, and results are collected in grid order, so
//! reports are deterministic.

use rayon::prelude::*;

use super::kernel::{merge, Point, RbfTable};
use super::rls::{fit_with_alpha, LooBasis, RlsParams};
use super::svm::{
    check_training_set, class_pairs, fit_svm, tally, vote, vote_regardless, BinaryDual, BinarySolution,
    DecompositionSettings, SvmParams, WarmStart,
};
use super::{fit_model, Model, ModelKind};
use crate::diag::{Error, Result};
use crate::progress::Progress;
use crate::runtime::{Controller, Label, WindowKey};

/// How a grid's values are spaced between its ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    /// Equal ratios (C, λ).
    Geometric,
    /// Equal steps (γ).
    Linear,
}

/// A one-dimensional grid `LO..HI:N`: N values from LO to HI inclusive.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    lo: f64,
    hi: f64,
    n: usize,
    spacing: Spacing,
}

impl Grid {
    /// A validated grid: 0 < LO ≤ HI, both finite, 1 ≤ N ≤ 1000; a grid of
    /// one value needs LO = HI.
    pub fn new(lo: f64, hi: f64, n: usize, spacing: Spacing) -> Result<Grid> {
        let ok = lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi;
        if !ok {
            return Err(Error::usage(format!(
                "a grid needs 0 < LO <= HI, not {lo}..{hi}"
            )));
        }
        if n == 0 || n > 1000 || (n == 1 && lo != hi) {
            return Err(Error::usage(format!(
                "a grid needs 1 to 1000 points (1 only when LO = HI), not {n}"
            )));
        }
        Ok(Grid { lo, hi, n, spacing })
    }

    /// The grid of the single value `v` (a fixed parameter).
    pub fn single(v: f64, spacing: Spacing) -> Result<Grid> {
        Grid::new(v, v, 1, spacing)
    }

    /// Parses `LO..HI:N`, e.g. `1000..60000:10`; `what` names the flag in
    /// errors.
    pub fn parse(text: &str, spacing: Spacing, what: &str) -> Result<Grid> {
        let malformed = |why: &str| {
            Error::usage(format!(
                "{what}: `{text}` is not a grid LO..HI:N ({why}), e.g. 1000..60000:10"
            ))
        };
        let (range, n) = text.split_once(':').ok_or_else(|| malformed("no `:N`"))?;
        let (lo, hi) = range.split_once("..").ok_or_else(|| malformed("no `..`"))?;
        let lo: f64 = lo
            .trim()
            .parse()
            .map_err(|_| malformed("LO is not a number"))?;
        let hi: f64 = hi
            .trim()
            .parse()
            .map_err(|_| malformed("HI is not a number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| malformed("N is not a count"))?;
        Grid::new(lo, hi, n, spacing).map_err(|e| Error::usage(format!("{what}: {e}")))
    }

    /// The values, ascending; the ends are exactly LO and HI.
    pub fn values(&self) -> Vec<f64> {
        if self.n == 1 {
            return vec![self.lo];
        }
        let last = (self.n - 1) as f64;
        (0..self.n)
            .map(|i| {
                if i == self.n - 1 {
                    return self.hi;
                }
                let t = i as f64 / last;
                match self.spacing {
                    Spacing::Linear => self.lo + (self.hi - self.lo) * t,
                    Spacing::Geometric => self.lo * (self.hi / self.lo).powf(t),
                }
            })
            .collect()
    }
}

/// What to search: the model kind and its grids. Build with
/// [`GridSettings::builder`].
#[derive(Clone, Debug, PartialEq)]
pub struct GridSettings {
    kind: ModelKind,
    c: Grid,
    gamma: Grid,
    lambda: Grid,
    validation: Validation,
}

/// How a grid point's error is counted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Validation {
    /// Every sample left out in turn (the seed's eq. 1; the default).
    LeaveOneOut,
    /// K folds of consecutive samples (the first `n mod K` one sample
    /// longer, as scikit-learn's `KFold` without shuffling), each left out
    /// in turn. SVM only.
    KFold(usize),
}

impl Validation {
    /// `leave-one-out` or `K-fold`, as the model file's provenance says it.
    pub fn name(self) -> String {
        match self {
            Validation::LeaveOneOut => "leave-one-out".to_string(),
            Validation::KFold(k) => format!("{k}-fold"),
        }
    }
}

/// Builder for [`GridSettings`]; grids are validated when made.
#[derive(Clone, Debug)]
pub struct GridSettingsBuilder {
    settings: GridSettings,
}

impl GridSettings {
    /// Defaults: C ∈ [1000, 60000] geometric and γ ∈ [0.01, 0.2] linear
    /// (the seed's ranges), λ ∈ [1e-5, 0.1] geometric; 10 points each.
    pub fn builder(kind: ModelKind) -> GridSettingsBuilder {
        GridSettingsBuilder {
            settings: GridSettings {
                kind,
                c: Grid::new(1000.0, 60000.0, 10, Spacing::Geometric).expect("valid"),
                gamma: Grid::new(0.01, 0.2, 10, Spacing::Linear).expect("valid"),
                lambda: Grid::new(1e-5, 0.1, 10, Spacing::Geometric).expect("valid"),
                validation: Validation::LeaveOneOut,
            },
        }
    }

    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    pub fn validation(&self) -> Validation {
        self.validation
    }
}

impl GridSettingsBuilder {
    /// The C grid (SVM); default 1000..60000:10 geometric.
    pub fn c(mut self, grid: Grid) -> Self {
        self.settings.c = grid;
        self
    }

    /// The γ grid; default 0.01..0.2:10 linear.
    pub fn gamma(mut self, grid: Grid) -> Self {
        self.settings.gamma = grid;
        self
    }

    /// The λ grid (RLS); default 1e-5..0.1:10 geometric.
    pub fn lambda(mut self, grid: Grid) -> Self {
        self.settings.lambda = grid;
        self
    }

    /// Leave-one-out (the default) or k-fold.
    pub fn validation(mut self, validation: Validation) -> Self {
        self.settings.validation = validation;
        self
    }

    /// The settings; the validation is checked against the data by
    /// [`loocv_grid`] (K ≥ 2, K ≤ the samples, SVM only).
    pub fn build(self) -> GridSettings {
        self.settings
    }
}

/// The parameters of one grid point: an SVM's or an RLS's, never half of
/// each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PointParams {
    Svm(SvmParams),
    Rls(RlsParams),
}

/// One grid point and its cross-validation error count.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridPoint {
    pub params: PointParams,
    /// Misclassified left-out samples (leave-one-out or k-fold, as the
    /// grid's [`Validation`] says).
    pub loocv_errors: usize,
    /// Number of samples (the LOOCV of eq. 1 is `loocv_errors / n`).
    pub n: usize,
}

impl GridPoint {
    pub fn gamma(&self) -> f64 {
        match self.params {
            PointParams::Svm(p) => p.gamma(),
            PointParams::Rls(p) => p.gamma(),
        }
    }

    /// C, for an SVM point.
    pub fn c(&self) -> Option<f64> {
        match self.params {
            PointParams::Svm(p) => Some(p.c()),
            PointParams::Rls(_) => None,
        }
    }

    /// λ, for an RLS point.
    pub fn lambda(&self) -> Option<f64> {
        match self.params {
            PointParams::Svm(_) => None,
            PointParams::Rls(p) => Some(p.lambda()),
        }
    }
}

/// `{"c": C or null, "gamma", "lambda": λ or null, "loocv_errors", "n"}`,
/// the report's JSON since the first version.
impl serde::Serialize for GridPoint {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("GridPoint", 5)?;
        st.serialize_field("c", &self.c())?;
        st.serialize_field("gamma", &self.gamma())?;
        st.serialize_field("lambda", &self.lambda())?;
        st.serialize_field("loocv_errors", &self.loocv_errors)?;
        st.serialize_field("n", &self.n)?;
        st.end()
    }
}

/// Every point of a grid search and the chosen one.
#[derive(Clone, Debug, PartialEq)]
pub struct GridReport {
    pub kind: ModelKind,
    /// The grid's values along each axis, ascending.
    pub c_values: Vec<f64>,
    pub gamma_values: Vec<f64>,
    pub lambda_values: Vec<f64>,
    /// Row-major: the outer axis is C (SVM) or λ (RLS), the inner γ.
    pub points: Vec<GridPoint>,
    /// Index of the chosen point: fewest errors, ties to smaller γ, then
    /// smaller C or larger λ.
    pub chosen: usize,
    /// How the errors were counted.
    pub validation: Validation,
}

impl GridReport {
    pub fn chosen(&self) -> &GridPoint {
        &self.points[self.chosen]
    }

    /// `{"model":…,"grid":[…],"chosen":{…}}`.
    pub fn to_json(&self) -> String {
        let v = serde_json::json!({
            "model": self.kind.name(),
            "grid": self.points,
            "chosen": self.chosen(),
        });
        serde_json::to_string_pretty(&v).expect("a report serialises") + "\n"
    }
}

impl GridReport {
    /// The LOOCV table as text: rows C (SVM) or λ (RLS), columns γ, each
    /// entry the error count, then the choice.
    pub fn table(&self) -> String {
        use std::fmt::Write;
        let (rows, name) = match self.kind {
            ModelKind::Svm => (&self.c_values, "C"),
            ModelKind::Rls => (&self.lambda_values, "lambda"),
        };
        let n = self.points.first().map_or(0, |p| p.n);
        let what = match self.validation {
            Validation::LeaveOneOut => "LOOCV".to_string(),
            Validation::KFold(k) => format!("{k}-fold CV"),
        };
        let mut out = format!(
            "{what} errors of {} samples, {}: rows {name}, columns gamma\n",
            n,
            self.kind.name()
        );
        let _ = write!(out, "{:>10}", "");
        for g in &self.gamma_values {
            let _ = write!(out, " {:>7}", format_value(*g));
        }
        out.push('\n');
        let cols = self.gamma_values.len();
        for (r, v) in rows.iter().enumerate() {
            let _ = write!(out, "{:>10}", format_value(*v));
            for p in &self.points[r * cols..(r + 1) * cols] {
                let _ = write!(out, " {:>7}", p.loocv_errors);
            }
            out.push('\n');
        }
        let c = self.chosen();
        let param = match c.params {
            PointParams::Svm(p) => format!("C = {}", format_value(p.c())),
            PointParams::Rls(p) => format!("lambda = {}", format_value(p.lambda())),
        };
        let _ = writeln!(
            out,
            "chosen: {param}, gamma = {}: {} errors ({what} {:.4})",
            format_value(c.gamma()),
            c.loocv_errors,
            c.loocv_errors as f64 / c.n.max(1) as f64
        );
        out
    }
}

/// A parameter value in at most 4 significant digits.
pub(crate) fn format_value(v: f64) -> String {
    if v >= 1.0 {
        format!("{}", (v * 1.0).round())
    } else if v >= 1e-3 {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').to_string()
    } else {
        format!("{v:.2e}")
    }
}

/// The index of the best point under the tie rule of [`GridReport::chosen`].
fn choose(points: &[GridPoint]) -> usize {
    let key = |p: &GridPoint| {
        (
            p.loocv_errors,
            p.gamma(),
            p.c().unwrap_or(0.0),
            -p.lambda().unwrap_or(0.0),
        )
    };
    let mut best = 0;
    for (i, p) in points.iter().enumerate() {
        if key(p).partial_cmp(&key(&points[best])) == Some(std::cmp::Ordering::Less) {
            best = i;
        }
    }
    best
}

/// Runs cross-validation at every grid point, reporting each γ done to
/// `progress`.
pub fn loocv_grid(
    data: &[(WindowKey, Label)],
    settings: &GridSettings,
    progress: &dyn Progress,
) -> Result<GridReport> {
    let classes = check_training_set(data)?;
    let n = data.len();
    let gamma_values = settings.gamma.values();
    let (c_values, lambda_values) = match settings.kind {
        ModelKind::Svm => (settings.c.values(), Vec::new()),
        ModelKind::Rls => (Vec::new(), settings.lambda.values()),
    };
    let points = match settings.kind {
        ModelKind::Svm => {
            let folds = folds(data, settings.validation)?;
            let solver = DecompositionSettings::default();
            grid_points(&c_values, &gamma_values, n, "svm", progress, |gamma| {
                let errors = svm_cv_errors_over_c(data, &folds, &c_values, gamma, &solver)?;
                c_values
                    .iter()
                    .zip(errors)
                    .map(|(&c, e)| {
                        let p = SvmParams::builder().c(c).gamma(gamma).build()?;
                        Ok((PointParams::Svm(p), e))
                    })
                    .collect()
            })?
        }
        ModelKind::Rls => {
            if let Validation::KFold(_) = settings.validation {
                return Err(Error::usage(
                    "k-fold cross-validation is for the SVM; RLS uses its closed-form leave-one-out",
                ));
            }
            super::rls::check_loo_size(n)?;
            grid_points(&lambda_values, &gamma_values, n, "rls", progress, |gamma| {
                let basis = LooBasis::new(data, &classes, gamma)?;
                lambda_values
                    .iter()
                    .map(|&lambda| {
                        let p = RlsParams::builder().lambda(lambda).gamma(gamma).build()?;
                        let predicted = basis.predictions(lambda * n as f64);
                        Ok((PointParams::Rls(p), loo_errors(data, &classes, &predicted)))
                    })
                    .collect()
            })?
        }
    };
    let chosen = choose(&points);
    Ok(GridReport {
        kind: settings.kind,
        c_values,
        gamma_values,
        lambda_values,
        points,
        chosen,
        validation: settings.validation,
    })
}

/// The one driver of both models: `column(γ)` gives the points of one γ
/// along the outer axis (C or λ) with their error counts; the columns run
/// in parallel and come back as the report's row-major points.
fn grid_points(
    outer: &[f64],
    gamma_values: &[f64],
    n: usize,
    what: &str,
    progress: &dyn Progress,
    column: impl Fn(f64) -> Result<Vec<(PointParams, usize)>> + Sync,
) -> Result<Vec<GridPoint>> {
    let bar = progress.stage(&format!("LOOCV {what}"), gamma_values.len() as u64);
    let columns = gamma_values
        .par_iter()
        .map(|&gamma| {
            let col = column(gamma)?;
            bar.inc(1);
            Ok(col)
        })
        .collect::<Result<Vec<_>>>()?;
    drop(bar);
    let mut points = Vec::with_capacity(outer.len() * gamma_values.len());
    for oi in 0..outer.len() {
        for col in &columns {
            let (params, loocv_errors) = col[oi];
            points.push(GridPoint {
                params,
                loocv_errors,
                n,
            });
        }
    }
    Ok(points)
}

/// Runs the grid and fits the chosen point.
pub fn train(
    data: &[(WindowKey, Label)],
    settings: &GridSettings,
    progress: &dyn Progress,
) -> Result<(GridReport, Model)> {
    let report = loocv_grid(data, settings, progress)?;
    let model = fit_model(data, report.chosen())?;
    Ok((report, model))
}

fn loo_errors(data: &[(WindowKey, Label)], classes: &[Label], predicted: &[usize]) -> usize {
    data.iter()
        .zip(predicted)
        .filter(|((_, l), &p)| classes[p] != *l)
        .count()
}

/// The SVM's leave-one-out error count at `params`, with the exact
/// support-vector shortcut.
pub fn svm_loocv_errors(data: &[(WindowKey, Label)], params: &SvmParams) -> Result<usize> {
    let errors = svm_loocv_errors_over_c(data, &[params.c()], params.gamma())?;
    Ok(errors[0])
}

/// The SVM's leave-one-out error counts at every C of `c_values` (any
/// order; the counts come back in that order) for one γ.
pub fn svm_loocv_errors_over_c(
    data: &[(WindowKey, Label)],
    c_values: &[f64],
    gamma: f64,
) -> Result<Vec<usize>> {
    let folds = folds(data, Validation::LeaveOneOut)?;
    svm_cv_errors_over_c(
        data,
        &folds,
        c_values,
        gamma,
        &DecompositionSettings::default(),
    )
}

/// The SVM's k-fold error counts at every C of `c_values` for one γ.
pub fn svm_kfold_errors_over_c(
    data: &[(WindowKey, Label)],
    k: usize,
    c_values: &[f64],
    gamma: f64,
) -> Result<Vec<usize>> {
    let folds = folds(data, Validation::KFold(k))?;
    svm_cv_errors_over_c(
        data,
        &folds,
        c_values,
        gamma,
        &DecompositionSettings::default(),
    )
}

/// One fold: the copies it removes of each merged point, and how many
/// identical folds it stands for (the copies of a repeated sample in
/// leave-one-out).
#[derive(Clone, Debug)]
struct Fold {
    removed: Vec<(usize, u32)>,
    repeats: usize,
}

/// The folds of `validation` over the merged points of `data` (in
/// [`merge`]'s order). `Err` for more folds than samples.
fn folds(data: &[(WindowKey, Label)], validation: Validation) -> Result<Vec<Fold>> {
    let points = merge(data);
    match validation {
        Validation::LeaveOneOut => Ok(points
            .iter()
            .enumerate()
            .map(|(i, p)| Fold {
                removed: vec![(i, 1)],
                repeats: p.weight as usize,
            })
            .collect()),
        Validation::KFold(k) => {
            let n = data.len();
            if k < 2 {
                return Err(Error::usage(format!(
                    "k-fold cross-validation needs 2 folds at least, not {k}"
                )));
            }
            if k > n {
                return Err(Error::usage(format!(
                    "{k}-fold cross-validation needs at least {k} samples; the training set has {n}"
                )));
            }
            let index = |key: WindowKey, label: Label| {
                points
                    .binary_search_by(|p| (p.key, p.label).cmp(&(key, label)))
                    .expect("every sample is a merged point")
            };
            let mut start = 0;
            Ok((0..k)
                .map(|f| {
                    let len = n / k + usize::from(f < n % k);
                    let mut removed: Vec<(usize, u32)> = Vec::new();
                    let mut idx: Vec<usize> = data[start..start + len]
                        .iter()
                        .map(|&(key, label)| index(key, label))
                        .collect();
                    start += len;
                    idx.sort_unstable();
                    for i in idx {
                        match removed.last_mut() {
                            Some((j, c)) if *j == i => *c += 1,
                            _ => removed.push((i, 1)),
                        }
                    }
                    Fold {
                        removed,
                        repeats: 1,
                    }
                })
                .collect())
        }
    }
}

/// How often the two exact shortcuts of [`svm_cv_errors_over_c`] answered
/// without solving (for tests and measurements).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct CvShortcuts {
    /// C values whose counts were those of a smaller C (no α at a bound).
    pub c_values: usize,
    /// Fold problems left unsolved because the vote did not depend on them.
    pub fold_pairs: usize,
}

/// The error counts of `folds` at every C of `c_values` for one γ: see
/// the module text for the shortcuts.
fn svm_cv_errors_over_c(
    data: &[(WindowKey, Label)],
    folds: &[Fold],
    c_values: &[f64],
    gamma: f64,
    solver: &DecompositionSettings,
) -> Result<Vec<usize>> {
    Ok(svm_cv_errors_over_c_counted(data, folds, c_values, gamma, solver)?.0)
}

/// [`svm_cv_errors_over_c`], and how often its shortcuts answered.
fn svm_cv_errors_over_c_counted(
    data: &[(WindowKey, Label)],
    folds: &[Fold],
    c_values: &[f64],
    gamma: f64,
    solver: &DecompositionSettings,
) -> Result<(Vec<usize>, CvShortcuts)> {
    let mut shortcuts = CvShortcuts::default();
    let classes = check_training_set(data)?;
    let points = merge(data);
    let weights: Vec<u32> = points.iter().map(|p| p.weight).collect();
    let table = RbfTable::new(gamma);
    let pairs = class_pairs(&classes);
    let mut class_count = [0u32; 9];
    for p in &points {
        class_count[p.label.index() as usize] += p.weight;
    }
    let mut order: Vec<usize> = (0..c_values.len()).collect();
    order.sort_by(|&a, &b| c_values[a].total_cmp(&c_values[b]));
    let mut errors = vec![0usize; c_values.len()];
    let mut full: Vec<Option<BinarySolution>> = vec![None; pairs.len()];
    // cache[f][k]: the last solution of pair k in fold f, when re-solved.
    let mut cache: Vec<Vec<Option<BinarySolution>>> = vec![vec![None; pairs.len()]; folds.len()];
    for (step, &ci) in order.iter().enumerate() {
        let c = c_values[ci];
        SvmParams::builder().c(c).gamma(gamma).build()?;
        full = pairs
            .par_iter()
            .zip(full)
            .map(|(&pair, last)| {
                let dual = BinaryDual::new(&points, &weights, pair, c, &table);
                match &last {
                    Some(s) => dual.solve_from(
                        &[WarmStart::Unchanged(s), WarmStart::ActiveSets(s)],
                        Some(s),
                        solver,
                    ),
                    None => dual.solve(None, solver),
                }
                .map(Some)
            })
            .collect::<Result<Vec<_>>>()?;
        let full_now: Vec<&BinarySolution> = full.iter().flatten().collect();
        let fold_errors = folds
            .par_iter()
            .zip(cache.par_iter_mut())
            .map(|(fold, fold_cache)| {
                let mut fold_weights = weights.clone();
                let mut count = class_count;
                for &(i, k) in &fold.removed {
                    fold_weights[i] -= k;
                    count[points[i].label.index() as usize] -= k;
                }
                let present: Vec<Label> = classes
                    .iter()
                    .copied()
                    .filter(|l| count[l.index() as usize] > 0)
                    .collect();
                // Per pair: left out (a class absent), unchanged (no removed
                // point is a support vector) or to be re-solved.
                let status: Vec<Option<bool>> = full_now
                    .iter()
                    .map(|s| {
                        let both = present.contains(&s.positive) && present.contains(&s.negative);
                        both.then(|| fold.removed.iter().any(|&(i, _)| s.is_support(i)))
                    })
                    .collect();
                let mut open: Vec<usize> = (0..status.len())
                    .filter(|&k| status[k] == Some(true))
                    .collect();
                // The exact vote bound of a single removed point: when every
                // way the open pairs could vote gives the same winner, its
                // prediction is known without solving them.
                let single = match fold.removed.as_slice() {
                    [(i, copies)] if present.len() > 1 => Some((*i, *copies)),
                    _ => None,
                };
                let fixed: Vec<Option<&BinarySolution>> = full_now
                    .iter()
                    .zip(&status)
                    .map(|(s, st)| (*st == Some(false)).then_some(*s))
                    .collect();
                // The votes known so far at the removed point: the unchanged
                // pairs', then each re-solved pair's as it is solved.
                let mut votes = single.map(|(i, _)| tally(&fixed, &points, &table, points[i].key));
                let mut settled: Vec<usize> = Vec::new();
                let mut known = None;
                while let Some(&k) = open.first() {
                    if let Some(v) = &votes {
                        let undecided: Vec<(Label, Label)> = open
                            .iter()
                            .map(|&j| (full_now[j].positive, full_now[j].negative))
                            .collect();
                        known = vote_regardless(&present, v, &undecided);
                        if known.is_some() {
                            break;
                        }
                    }
                    open.remove(0);
                    let s = full_now[k];
                    let dual = BinaryDual::new(
                        &points,
                        &fold_weights,
                        (s.positive, s.negative),
                        c,
                        &table,
                    );
                    let last = fold_cache[k].take();
                    let mut starts = vec![WarmStart::Unchanged(s)];
                    if let Some(f) = &last {
                        starts.push(WarmStart::Unchanged(f));
                        starts.push(WarmStart::ActiveSets(f));
                    }
                    starts.push(WarmStart::ActiveSets(s));
                    fold_cache[k] = Some(dual.solve_from(&starts, Some(s), solver)?);
                    if let (Some(v), Some((i, _))) = (&mut votes, single) {
                        let solved = [fold_cache[k].as_ref()];
                        let add = tally(&solved, &points, &table, points[i].key);
                        for (a, b) in v.iter_mut().zip(add) {
                            *a += b;
                        }
                    }
                    settled.push(k);
                }
                if let (Some(label), Some((i, copies))) = (known, single) {
                    // The solutions this answer rests on are the unchanged
                    // full ones (in `all_free` below) and those solved
                    // before it was known.
                    let free = settled
                        .iter()
                        .flat_map(|&j| fold_cache[j].as_ref())
                        .all(|s| !s.has_bounded_alpha());
                    let wrong = usize::from(label != points[i].label) * copies as usize;
                    return Ok((wrong * fold.repeats, free, open.len()));
                }
                let refs: Vec<Option<&BinarySolution>> = full_now
                    .iter()
                    .enumerate()
                    .map(|(k, s)| {
                        match status[k] {
                            None => None,
                            Some(false) => Some(*s),
                            Some(true) => fold_cache[k].as_ref(),
                        }
                    })
                    .collect();
                // Whether every solution this fold votes with has all its
                // α strictly inside the box (then it stays optimal at any
                // larger C).
                let free = refs.iter().flatten().all(|s| !s.has_bounded_alpha());
                let mut wrong = 0usize;
                for &(i, copies) in &fold.removed {
                    let p: Point = points[i];
                    let predicted = match present.as_slice() {
                        [only] => *only,
                        _ => vote(&present, &refs, &points, &table, p.key),
                    };
                    if predicted != p.label {
                        wrong += copies as usize;
                    }
                }
                Ok((wrong * fold.repeats, free, 0))
            })
            .collect::<Result<Vec<(usize, bool, usize)>>>()?;
        errors[ci] = fold_errors.iter().map(|&(e, _, _)| e).sum();
        shortcuts.fold_pairs += fold_errors.iter().map(|&(_, _, n)| n).sum::<usize>();
        // An exact shortcut along C: when no α of any solution in play (the
        // full problems' and every fold's) is at its upper bound C·w, each
        // stays optimal for every larger C (its free α stay free, its zero
        // α keep their margins), so the support vectors, the folds that
        // touch them, their solutions and every vote are the same: so are
        // the error counts.
        let all_free = full_now.iter().all(|s| !s.has_bounded_alpha())
            && fold_errors.iter().all(|&(_, free, _)| free);
        if all_free {
            for &later in &order[step + 1..] {
                errors[later] = errors[ci];
            }
            shortcuts.c_values = order.len() - step - 1;
            break;
        }
    }
    Ok((errors, shortcuts))
}


/// The slow reference: refits the SVM without each sample in turn. A refit
/// left with one class (impossible to train) counts as an error.
pub fn svm_loocv_errors_by_refit(data: &[(WindowKey, Label)], params: &SvmParams) -> Result<usize> {
    check_training_set(data)?;
    let mut errors = 0;
    for i in 0..data.len() {
        let mut rest = data.to_vec();
        let (key, label) = rest.remove(i);
        if super::kernel::classes(&rest).len() < 2 {
            errors += 1;
            continue;
        }
        let model = fit_svm(&rest, params)?;
        if model.decide(key) != label {
            errors += 1;
        }
    }
    Ok(errors)
}

/// The RLS leave-one-out error count at `params` (closed form).
pub fn rls_loocv_errors(data: &[(WindowKey, Label)], params: &RlsParams) -> Result<usize> {
    let classes = check_training_set(data)?;
    super::rls::check_loo_size(data.len())?;
    let basis = LooBasis::new(data, &classes, params.gamma())?;
    let alpha = params.lambda() * data.len() as f64;
    Ok(loo_errors(data, &classes, &basis.predictions(alpha)))
}

/// The slow reference: refits RLS without each sample (same class list,
/// same ridge λn of the full set).
pub fn rls_loocv_errors_by_refit(data: &[(WindowKey, Label)], params: &RlsParams) -> Result<usize> {
    let classes = check_training_set(data)?;
    let alpha = params.lambda() * data.len() as f64;
    let mut errors = 0;
    for i in 0..data.len() {
        let mut rest = data.to_vec();
        let (key, label) = rest.remove(i);
        let model = fit_with_alpha(&rest, &classes, *params, alpha)?;
        let s = model.scores(key);
        if classes[super::rls::argmax(&s)] != label {
            errors += 1;
        }
    }
    Ok(errors)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::svm::tests::synthetic;

    #[test]
    fn grids_parse_and_space() {
        let g = Grid::parse("1000..60000:3", Spacing::Geometric, "--c-grid").unwrap();
        let v = g.values();
        assert_eq!(v[0], 1000.0);
        assert_eq!(v[2], 60000.0);
        assert!((v[1] - (1000.0f64 * 60000.0).sqrt()).abs() < 1e-6);
        let g = Grid::parse("0.01..0.2:20", Spacing::Linear, "--gamma-grid").unwrap();
        assert_eq!(g.values().len(), 20);
        assert_eq!(g.values()[19], 0.2);
        for bad in [
            "1..2", "1:3", "a..2:3", "2..1:3", "0..1:3", "1..2:0", "1..2:1", "1..2:x",
        ] {
            let e = Grid::parse(bad, Spacing::Linear, "--gamma-grid")
                .unwrap_err()
                .to_string();
            assert!(e.starts_with("--gamma-grid: "), "{bad}: {e}");
        }
    }

    #[test]
    fn svm_shortcut_equals_full_refits() {
        let data = synthetic();
        for (c, gamma) in [(1000.0, 0.05), (60000.0, 0.2), (5.0, 0.5)] {
            let params = SvmParams::builder().c(c).gamma(gamma).build().unwrap();
            let fast = svm_loocv_errors(&data, &params).unwrap();
            let slow = svm_loocv_errors_by_refit(&data, &params).unwrap();
            assert_eq!(fast, slow, "C = {c}, gamma = {gamma}");
        }
    }

    #[test]
    fn svm_reuse_across_c_equals_full_refits() {
        let data = synthetic();
        let cs = [60000.0, 1000.0, 5.0, 7000.0];
        for gamma in [0.05, 0.2] {
            let chained = svm_loocv_errors_over_c(&data, &cs, gamma).unwrap();
            for (&c, &fast) in cs.iter().zip(&chained) {
                let params = SvmParams::builder().c(c).gamma(gamma).build().unwrap();
                let slow = svm_loocv_errors_by_refit(&data, &params).unwrap();
                assert_eq!(fast, slow, "C = {c}, gamma = {gamma}");
            }
        }
    }

    #[test]
    fn the_shortcuts_answer_and_agree_with_refits() {
        // A set where both exact shortcuts answer: the counts along C and
        // of the folds they leave unsolved equal refits.
        let data = crate::learn::svm::tests::random_set(60, 7);
        let folds = folds(&data, Validation::LeaveOneOut).unwrap();
        let cs = [1.0, 1000.0, 60000.0];
        let mut seen = CvShortcuts::default();
        for gamma in [0.05, 0.3] {
            let (errors, s) = svm_cv_errors_over_c_counted(
                &data,
                &folds,
                &cs,
                gamma,
                &DecompositionSettings::default(),
            )
            .unwrap();
            seen.c_values += s.c_values;
            seen.fold_pairs += s.fold_pairs;
            for (&c, &fast) in cs.iter().zip(&errors) {
                let params = SvmParams::builder().c(c).gamma(gamma).build().unwrap();
                let slow = svm_loocv_errors_by_refit(&data, &params).unwrap();
                assert_eq!(fast, slow, "C = {c}, gamma = {gamma}");
            }
        }
        assert!(seen.c_values > 0, "{seen:?}");
        assert!(seen.fold_pairs > 0, "{seen:?}");
    }

    #[test]
    fn rls_closed_form_equals_refits() {
        let data = synthetic();
        for (lambda, gamma) in [(1e-5, 0.01), (1e-2, 0.2), (0.5, 1.0)] {
            let params = RlsParams::builder()
                .lambda(lambda)
                .gamma(gamma)
                .build()
                .unwrap();
            assert_eq!(
                rls_loocv_errors(&data, &params).unwrap(),
                rls_loocv_errors_by_refit(&data, &params).unwrap()
            );
        }
    }

    #[test]
    fn choice_prefers_fewest_errors_then_the_smoother_model() {
        let p = |c, gamma, e| GridPoint {
            params: PointParams::Svm(SvmParams::builder().c(c).gamma(gamma).build().unwrap()),
            loocv_errors: e,
            n: 10,
        };
        let pts = [
            p(10.0, 0.2, 3),
            p(100.0, 0.1, 2),
            p(10.0, 0.1, 2),
            p(1.0, 0.2, 2),
        ];
        assert_eq!(choose(&pts), 2);
        let r = |lambda, gamma, e| GridPoint {
            params: PointParams::Rls(
                RlsParams::builder()
                    .lambda(lambda)
                    .gamma(gamma)
                    .build()
                    .unwrap(),
            ),
            loocv_errors: e,
            n: 10,
        };
        let pts = [r(0.1, 0.1, 1), r(1.0, 0.1, 1), r(1.0, 0.2, 1)];
        assert_eq!(choose(&pts), 1);
    }

    #[test]
    fn grid_report_covers_every_point() {
        let data = synthetic();
        let s = GridSettings::builder(ModelKind::Rls)
            .gamma(Grid::parse("0.05..0.2:4", Spacing::Linear, "g").unwrap())
            .lambda(Grid::parse("1e-4..1e-1:3", Spacing::Geometric, "l").unwrap())
            .build();
        let report = loocv_grid(&data, &s, &crate::progress::Silent).unwrap();
        assert_eq!(report.points.len(), 12);
        assert!(report.points.iter().all(|p| p.n == data.len()));
        let best = report.chosen().loocv_errors;
        assert!(report.points.iter().all(|p| p.loocv_errors >= best));
    }
}
