//! Leave-one-out cross-validation (seed eq. 1, zero-one loss) over a grid
//! of parameters, and the choice of the best point.
//!
//! A key design decision is that every shortcut is exact, not approximate:
//! - SVM: removing a sample that is not a support vector of any binary
//!   problem of its class leaves every dual's optimum unchanged, so only
//!   the problems where it is a support vector are re-solved, on exactly
//!   the data a full refit would see, by a working set that starts from the
//!   full problem's support vectors and grows until every point of the pair
//!   meets its optimality condition. A sample whose class has one sample
//!   only is an error without a solve: the refit cannot know its class.
//!   Repeated (window, label) samples share one computation. Across the C
//!   grid, each dual is first answered from a guess verified by its KKT
//!   conditions (the last C's solution when no α is at its bound, else
//!   the last C's or the full problem's active sets, see
//!   [`super::svm::solve_on_active_sets`]); clarabel only solves when a
//!   guess fails.
//! - RLS: the closed form of [`super::rls`], one eigen-decomposition per γ.
//!
//! The slow references ([`svm_loocv_errors_by_refit`],
//! [`rls_loocv_errors_by_refit`]) refit for every sample; tests check both
//! give the same counts. Grid points run in parallel with rayon, and
//! results are collected in grid order, so reports are deterministic.

use rayon::prelude::*;

use super::kernel::{merge, RbfTable};
use super::rls::{fit_with_alpha, LooBasis, RlsParams};
use super::svm::{
    check_training_set, class_pairs, fit_pair, fit_svm, reuse_at_larger_c, solve_on_active_sets,
    solve_pair_from, vote, BinarySolution, SvmParams,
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
            },
        }
    }

    pub fn kind(&self) -> ModelKind {
        self.kind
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

    pub fn build(self) -> GridSettings {
        self.settings
    }
}

/// One grid point and its leave-one-out error count.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GridPoint {
    /// C, for an SVM point.
    pub c: Option<f64>,
    pub gamma: f64,
    /// λ, for an RLS point.
    pub lambda: Option<f64>,
    /// Misclassified left-out samples.
    pub loocv_errors: usize,
    /// Number of samples (the LOOCV of eq. 1 is `loocv_errors / n`).
    pub n: usize,
}

impl GridPoint {
    /// The parameters of this point as a fit would take them.
    pub fn svm_params(&self) -> Option<SvmParams> {
        SvmParams::builder()
            .c(self.c?)
            .gamma(self.gamma)
            .build()
            .ok()
    }

    pub fn rls_params(&self) -> Option<RlsParams> {
        RlsParams::builder()
            .lambda(self.lambda?)
            .gamma(self.gamma)
            .build()
            .ok()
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
        let mut out = format!(
            "LOOCV errors of {} samples, {}: rows {name}, columns gamma\n",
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
        let param = match (c.c, c.lambda) {
            (Some(cv), _) => format!("C = {}", format_value(cv)),
            (_, Some(l)) => format!("lambda = {}", format_value(l)),
            _ => String::new(),
        };
        let _ = writeln!(
            out,
            "chosen: {param}, gamma = {}: {} errors (LOOCV {:.4})",
            format_value(c.gamma),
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
            p.gamma,
            p.c.unwrap_or(0.0),
            -p.lambda.unwrap_or(0.0),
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

/// Runs LOOCV at every grid point, reporting each γ done to `progress`.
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
            // One job per γ: its C column is solved in increasing C so the
            // duals can be reused (see [`svm_loocv_errors_over_c`]).
            let bar = progress.stage("LOOCV svm", gamma_values.len() as u64);
            let per_gamma = gamma_values
                .par_iter()
                .map(|&gamma| {
                    let errors = svm_loocv_errors_over_c(data, &c_values, gamma)?;
                    bar.inc(1);
                    Ok(errors)
                })
                .collect::<Result<Vec<_>>>()?;
            drop(bar);
            let mut pts = Vec::new();
            for (ci, &c) in c_values.iter().enumerate() {
                for (gi, &gamma) in gamma_values.iter().enumerate() {
                    pts.push(GridPoint {
                        c: Some(c),
                        gamma,
                        lambda: None,
                        loocv_errors: per_gamma[gi][ci],
                        n,
                    });
                }
            }
            pts
        }
        ModelKind::Rls => {
            let bar = progress.stage("LOOCV rls", gamma_values.len() as u64);
            let per_gamma = gamma_values
                .par_iter()
                .map(|&gamma| {
                    let basis = LooBasis::new(data, &classes, gamma)?;
                    let errors: Vec<usize> = lambda_values
                        .iter()
                        .map(|&lambda| {
                            loo_errors(data, &classes, &basis.predictions(lambda * n as f64))
                        })
                        .collect();
                    bar.inc(1);
                    Ok(errors)
                })
                .collect::<Result<Vec<_>>>()?;
            drop(bar);
            let mut pts = Vec::new();
            for (li, &lambda) in lambda_values.iter().enumerate() {
                for (gi, &gamma) in gamma_values.iter().enumerate() {
                    pts.push(GridPoint {
                        c: None,
                        gamma,
                        lambda: Some(lambda),
                        loocv_errors: per_gamma[gi][li],
                        n,
                    });
                }
            }
            pts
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
    })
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

/// A solved dual and a C at which it is known optimal (for reuse at a
/// larger C, see [`reuse_at_larger_c`]).
type Solved = (f64, BinarySolution);

/// The SVM's leave-one-out error counts at every C of `c_values` (any
/// order; the counts come back in that order) for one γ.
///
/// The C values are solved in increasing order and every dual (the full
/// problem's and each fold's) remembers its last solution: at the next C
/// it is reused when [`reuse_at_larger_c`] proves it still optimal (no α
/// at its upper bound, KKT re-checked), and solved afresh otherwise. On
/// separable data most duals have no bounded α, so most of a C column
/// costs no solve; every count equals a full refit's.
pub fn svm_loocv_errors_over_c(
    data: &[(WindowKey, Label)],
    c_values: &[f64],
    gamma: f64,
) -> Result<Vec<usize>> {
    let classes = check_training_set(data)?;
    let points = merge(data);
    let weights: Vec<u32> = points.iter().map(|p| p.weight).collect();
    let table = RbfTable::new(gamma);
    let pairs = class_pairs(&classes);
    let mut class_count = [0usize; 9];
    for &(_, l) in data {
        class_count[l.index() as usize] += 1;
    }
    let mut order: Vec<usize> = (0..c_values.len()).collect();
    order.sort_by(|&a, &b| c_values[a].total_cmp(&c_values[b]));
    let mut errors = vec![0usize; c_values.len()];
    let mut full: Vec<Option<Solved>> = vec![None; pairs.len()];
    // folds[pi][k]: the last solution of pair k without one copy of point pi.
    let mut folds: Vec<Vec<Option<Solved>>> = vec![vec![None; pairs.len()]; points.len()];
    for &ci in &order {
        let c = c_values[ci];
        let params = SvmParams::builder().c(c).gamma(gamma).build()?;
        for (k, &(a, b)) in pairs.iter().enumerate() {
            let reused = full[k].as_ref().and_then(|(c1, s)| {
                reuse_at_larger_c(s, &points, &weights, *c1, c, &table).or_else(|| {
                    solve_on_active_sets(s, &weights, *c1, &points, &weights, c, &table)
                })
            });
            let sol = match reused {
                Some(s) => s,
                None => fit_pair(&points, &weights, a, b, params, &table)?,
            };
            full[k] = Some((c, sol));
        }
        let full_now: Vec<&BinarySolution> = full.iter().flatten().map(|(_, s)| s).collect();
        let per_point = folds
            .par_iter_mut()
            .enumerate()
            .map(|(pi, cache)| {
                let p = points[pi];
                if class_count[p.label.index() as usize] == 1 {
                    return Ok(p.weight as usize);
                }
                let mut fold_weights = weights.clone();
                fold_weights[pi] -= 1;
                for (k, s) in full_now.iter().enumerate() {
                    let involved = s.positive == p.label || s.negative == p.label;
                    if !(involved && s.is_support(pi)) {
                        continue;
                    }
                    // The full solution itself when the removed copy's
                    // box is inactive (αᵢ < C·(wᵢ − 1)): the fold's dual
                    // differs from the full one only in that bound, so the
                    // argument of [`reuse_at_larger_c`] (with C₂ = C₁)
                    // makes it the fold's optimum too.
                    // Failing that, the last C's fold solution, as it is
                    // or on its active sets, then the full solution's
                    // active sets without this copy.
                    let from_cache = |(c1, f): &Solved| {
                        reuse_at_larger_c(f, &points, &fold_weights, *c1, c, &table).or_else(|| {
                            solve_on_active_sets(
                                f,
                                &fold_weights,
                                *c1,
                                &points,
                                &fold_weights,
                                c,
                                &table,
                            )
                        })
                    };
                    let reused = reuse_at_larger_c(s, &points, &fold_weights, c, c, &table)
                        .or_else(|| cache[k].as_ref().and_then(from_cache))
                        .or_else(|| {
                            solve_on_active_sets(s, &weights, c, &points, &fold_weights, c, &table)
                        });
                    let sol = match reused {
                        Some(f) => f,
                        None => {
                            let initial: Vec<usize> = s.coef.iter().map(|&(i, _)| i).collect();
                            solve_pair_from(
                                &points,
                                &fold_weights,
                                s.positive,
                                s.negative,
                                params,
                                &table,
                                &initial,
                            )?
                        }
                    };
                    cache[k] = Some((c, sol));
                }
                let refs: Vec<&BinarySolution> = full_now
                    .iter()
                    .enumerate()
                    .map(|(k, s)| {
                        let involved = s.positive == p.label || s.negative == p.label;
                        if involved && s.is_support(pi) {
                            cache[k].as_ref().map_or(*s, |(_, f)| f)
                        } else {
                            *s
                        }
                    })
                    .collect();
                let predicted = vote(&classes, &refs, &points, &table, p.key);
                Ok(if predicted == p.label {
                    0
                } else {
                    p.weight as usize
                })
            })
            .collect::<Result<Vec<usize>>>()?;
        errors[ci] = per_point.iter().sum();
    }
    Ok(errors)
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
    use crate::progress::Silent;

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
            c: Some(c),
            gamma,
            lambda: None,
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
            c: None,
            gamma,
            lambda: Some(lambda),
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
        let report = loocv_grid(&data, &s, &Silent).unwrap();
        assert_eq!(report.points.len(), 12);
        assert!(report.points.iter().all(|p| p.n == data.len()));
        let best = report.chosen().loocv_errors;
        assert!(report.points.iter().all(|p| p.loocv_errors >= best));
    }
}
