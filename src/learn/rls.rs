//! Kernel regularised least squares, one-versus-all, solved with faer.
//!
//! For the classes k of the training set, targets are Yᵢₖ = +1 when sample
//! i has label k and −1 otherwise; the coefficients are C = G⁻¹Y with
//! G = K + λnI (n the number of samples, so λ is the seed's per-sample
//! regulariser and scikit-learn's `KernelRidge(alpha = λn)` is the same
//! fit). A window's scores are Σᵢ Cᵢₖ K(xᵢ, x); the highest wins, ties to
//! the lower label.
//!
//! A key design decision is that the leave-one-out predictions come in
//! closed form: the refit without sample i predicts Yᵢₖ − Cᵢₖ / (G⁻¹)ᵢᵢ at
//! xᵢ (with the same regulariser λn). With one eigen-decomposition
//! K = UΛUᵀ per γ, every λ then costs O(n²·classes), not a new solve.
//! Samples are not merged for the solve (repeats are what the LOO formula
//! removes one at a time); the stored model sums the coefficients of
//! repeated windows.

use std::collections::BTreeMap;

use faer::{linalg::solvers::Solve, Mat, Side};

use super::kernel::RbfTable;
use super::svm::{check_training_set, positive};
use crate::diag::{Error, Result};
use crate::runtime::{Controller, Label, WindowKey};

/// The parameters of an RLS fit. Build with [`RlsParams::builder`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RlsParams {
    lambda: f64,
    gamma: f64,
}

/// Validating builder for [`RlsParams`].
#[derive(Clone, Copy, Debug)]
pub struct RlsParamsBuilder {
    lambda: f64,
    gamma: f64,
}

impl RlsParams {
    /// A builder with the defaults λ = 0.001, γ = 0.05.
    pub fn builder() -> RlsParamsBuilder {
        RlsParamsBuilder {
            lambda: 1e-3,
            gamma: 0.05,
        }
    }

    /// The regulariser λ (per sample).
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// The kernel width γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
}

impl RlsParamsBuilder {
    /// The regulariser λ; default 0.001.
    pub fn lambda(mut self, lambda: f64) -> Self {
        self.lambda = lambda;
        self
    }

    /// The kernel width γ; default 0.05.
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.gamma = gamma;
        self
    }

    /// Checks that λ and γ are positive and finite.
    pub fn build(self) -> Result<RlsParams> {
        positive("lambda", self.lambda)?;
        positive("gamma", self.gamma)?;
        Ok(RlsParams {
            lambda: self.lambda,
            gamma: self.gamma,
        })
    }
}

/// A fitted one-versus-all RLS classifier.
#[derive(Clone, Debug, PartialEq)]
pub struct RlsModel {
    pub(crate) params: RlsParams,
    pub(crate) table: RbfTable,
    pub(crate) classes: Vec<Label>,
    /// The distinct training windows, ascending.
    pub(crate) points: Vec<WindowKey>,
    /// Row-major: `coef[i * classes.len() + k]` for point i, class k.
    pub(crate) coef: Vec<f64>,
}

impl RlsModel {
    pub(crate) fn from_parts(
        params: RlsParams,
        classes: Vec<Label>,
        points: Vec<WindowKey>,
        coef: Vec<f64>,
    ) -> RlsModel {
        RlsModel {
            params,
            table: RbfTable::new(params.gamma),
            classes,
            points,
            coef,
        }
    }

    pub fn params(&self) -> RlsParams {
        self.params
    }

    /// The classes of the training set, ascending.
    pub fn classes(&self) -> &[Label] {
        &self.classes
    }

    /// The distinct training windows, ascending.
    pub fn points(&self) -> &[WindowKey] {
        &self.points
    }

    /// The coefficients of point i, one per class.
    pub fn coefficients(&self, i: usize) -> &[f64] {
        let m = self.classes.len();
        &self.coef[i * m..(i + 1) * m]
    }

    /// The score of every class for `key`, in class order.
    pub fn scores(&self, key: WindowKey) -> Vec<f64> {
        let mut s = [0.0; 9];
        self.scores_into(key, &mut s);
        s[..self.classes.len()].to_vec()
    }

    #[inline]
    fn scores_into(&self, key: WindowKey, s: &mut [f64; 9]) {
        let m = self.classes.len();
        for (i, &p) in self.points.iter().enumerate() {
            let k = self.table.eval(p, key);
            for (sj, c) in s.iter_mut().zip(&self.coef[i * m..(i + 1) * m]) {
                *sj += c * k;
            }
        }
    }
}

impl Controller for RlsModel {
    fn decide(&self, key: WindowKey) -> Label {
        let mut s = [0.0; 9];
        self.scores_into(key, &mut s);
        self.classes[argmax(&s[..self.classes.len()])]
    }
}

/// The index of the largest value, ties to the lowest index.
pub(crate) fn argmax(v: &[f64]) -> usize {
    let mut best = 0;
    for (i, &x) in v.iter().enumerate() {
        if x > v[best] {
            best = i;
        }
    }
    best
}

/// The ±1 one-versus-all targets, row-major n × classes.
fn targets(data: &[(WindowKey, Label)], classes: &[Label]) -> Vec<f64> {
    data.iter()
        .flat_map(|&(_, l)| {
            classes
                .iter()
                .map(move |&c| if c == l { 1.0 } else { -1.0 })
        })
        .collect()
}

fn gram(keys: &[WindowKey], table: &RbfTable) -> Mat<f64> {
    Mat::from_fn(keys.len(), keys.len(), |i, j| table.eval(keys[i], keys[j]))
}

/// Fits with an explicit ridge `alpha` (= λn of the full training set; the
/// LOOCV reference refits keep it).
pub(crate) fn fit_with_alpha(
    data: &[(WindowKey, Label)],
    classes: &[Label],
    params: RlsParams,
    alpha: f64,
) -> Result<RlsModel> {
    let table = RbfTable::new(params.gamma);
    let keys: Vec<WindowKey> = data.iter().map(|d| d.0).collect();
    let n = keys.len();
    let m = classes.len();
    let mut g = gram(&keys, &table);
    for i in 0..n {
        g[(i, i)] += alpha;
    }
    let y = targets(data, classes);
    let rhs = Mat::from_fn(n, m, |i, k| y[i * m + k]);
    let llt = g.llt(Side::Lower).map_err(|_| {
        Error::solver(format!(
            "the RLS system is not positive definite at lambda = {}, gamma = {}",
            params.lambda, params.gamma
        ))
    })?;
    let c = llt.solve(&rhs);
    // Sum the coefficients of repeated windows.
    let mut merged: BTreeMap<WindowKey, Vec<f64>> = BTreeMap::new();
    for (i, &key) in keys.iter().enumerate() {
        let row = merged.entry(key).or_insert_with(|| vec![0.0; m]);
        for (k, r) in row.iter_mut().enumerate() {
            *r += c[(i, k)];
        }
    }
    let points = merged.keys().copied().collect();
    let coef = merged.into_values().flatten().collect();
    Ok(RlsModel::from_parts(params, classes.to_vec(), points, coef))
}

/// The most samples the closed-form leave-one-out takes: one dense
/// eigen-decomposition of the n × n Gram matrix per γ (O(n³) time, a few
/// n² doubles of memory). Measured on the shared 2-core machine of the
/// README: the default 10 × 10 grid at 2000 samples took 127 s and 625 MB
/// (loaded); twice the size costs eight times the time.
pub const LOO_LIMIT: usize = 2000;

/// The most samples an RLS fit takes: one dense Cholesky solve of the
/// n × n system (O(n³) time, n² doubles: 0.5 GB at this size).
pub const FIT_LIMIT: usize = 8000;

/// `Err` (bad input, exit 2) naming the size and the alternative when `n`
/// samples are beyond [`LOO_LIMIT`].
pub(crate) fn check_loo_size(n: usize) -> Result<()> {
    if n > LOO_LIMIT {
        return Err(Error::usage(format!(
            "the training set has {n} samples: the RLS leave-one-out (one dense eigen-decomposition of the {n} x {n} kernel matrix per gamma) is limited to {LOO_LIMIT}; use the SVM instead, with k-fold cross-validation on large sets"
        )));
    }
    Ok(())
}

/// Fits one-versus-all kernel RLS to `data`. `Err` for an empty or
/// single-class training set, or one beyond [`FIT_LIMIT`] samples.
pub fn fit_rls(data: &[(WindowKey, Label)], params: &RlsParams) -> Result<RlsModel> {
    let classes = check_training_set(data)?;
    if data.len() > FIT_LIMIT {
        return Err(Error::usage(format!(
            "the training set has {} samples: an RLS fit (a dense {n} x {n} solve) is limited to {FIT_LIMIT}; use the SVM instead",
            data.len(),
            n = data.len()
        )));
    }
    fit_with_alpha(data, &classes, *params, params.lambda * data.len() as f64)
}

/// The eigen-decomposition of one γ's Gram matrix, from which every λ's
/// leave-one-out predictions follow cheaply.
pub(crate) struct LooBasis {
    n: usize,
    m: usize,
    /// U row-major.
    u: Vec<f64>,
    eigenvalues: Vec<f64>,
    /// UᵀY row-major, n × m.
    uty: Vec<f64>,
    y: Vec<f64>,
}

impl LooBasis {
    pub fn new(data: &[(WindowKey, Label)], classes: &[Label], gamma: f64) -> Result<LooBasis> {
        let table = RbfTable::new(gamma);
        let keys: Vec<WindowKey> = data.iter().map(|d| d.0).collect();
        let n = keys.len();
        let m = classes.len();
        let k = gram(&keys, &table);
        let evd = k.self_adjoint_eigen(Side::Lower).map_err(|_| {
            Error::solver(format!("the eigen-decomposition failed at gamma = {gamma}"))
        })?;
        let um = evd.U();
        let s = evd.S().column_vector();
        let u: Vec<f64> = (0..n)
            .flat_map(|i| (0..n).map(move |j| um[(i, j)]))
            .collect();
        let eigenvalues: Vec<f64> = (0..n).map(|j| s[j]).collect();
        let y = targets(data, classes);
        let mut uty = vec![0.0; n * m];
        for i in 0..n {
            for j in 0..n {
                let uij = u[i * n + j];
                for c in 0..m {
                    uty[j * m + c] += uij * y[i * m + c];
                }
            }
        }
        Ok(LooBasis {
            n,
            m,
            u,
            eigenvalues,
            uty,
            y,
        })
    }

    /// The class index each leave-one-out refit predicts for its left-out
    /// sample, at ridge `alpha` (= λn).
    pub fn predictions(&self, alpha: f64) -> Vec<usize> {
        let (n, m) = (self.n, self.m);
        let d: Vec<f64> = self
            .eigenvalues
            .iter()
            .map(|&e| 1.0 / (e + alpha))
            .collect();
        // W = diag(d) UᵀY.
        let w: Vec<f64> = (0..n * m).map(|x| d[x / m] * self.uty[x]).collect();
        let mut out = Vec::with_capacity(n);
        let mut loo = vec![0.0; m];
        for i in 0..n {
            let row = &self.u[i * n..(i + 1) * n];
            let ginv_ii: f64 = row.iter().zip(&d).map(|(uij, dj)| uij * uij * dj).sum();
            loo.iter_mut().for_each(|v| *v = 0.0);
            for (j, &uij) in row.iter().enumerate() {
                for (c, v) in loo.iter_mut().enumerate() {
                    *v += uij * w[j * m + c];
                }
            }
            for (c, v) in loo.iter_mut().enumerate() {
                *v = self.y[i * m + c] - *v / ginv_ii;
            }
            out.push(argmax(&loo));
        }
        out
    }
}

/// How many of `data` the leave-one-out `predicted` class indices get
/// wrong.
pub(crate) fn loo_errors(data: &[(WindowKey, Label)], classes: &[Label], predicted: &[usize]) -> usize {
    data.iter()
        .zip(predicted)
        .filter(|((_, l), &p)| classes[p] != *l)
        .count()
}

/// The RLS leave-one-out error count at `params` (closed form).
pub fn rls_loocv_errors(data: &[(WindowKey, Label)], params: &RlsParams) -> Result<usize> {
    let classes = check_training_set(data)?;
    check_loo_size(data.len())?;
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
        if classes[argmax(&s)] != label {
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
    fn fits_the_training_labels() {
        let data = synthetic();
        let params = RlsParams::builder()
            .lambda(1e-4)
            .gamma(0.1)
            .build()
            .unwrap();
        let model = fit_rls(&data, &params).unwrap();
        let right = data.iter().filter(|(k, l)| model.decide(*k) == *l).count();
        assert!(right >= data.len() - 2, "{right} of {}", data.len());
        // Repeats are merged in the stored model.
        assert!(model.points().len() < data.len());
    }

    #[test]
    fn closed_form_loo_equals_refits() {
        let data = synthetic();
        let classes = check_training_set(&data).unwrap();
        let params = RlsParams::builder()
            .lambda(1e-2)
            .gamma(0.1)
            .build()
            .unwrap();
        let alpha = params.lambda * data.len() as f64;
        let basis = LooBasis::new(&data, &classes, params.gamma).unwrap();
        let fast = basis.predictions(alpha);
        for (i, &predicted) in fast.iter().enumerate() {
            let mut rest = data.clone();
            let (key, _) = rest.remove(i);
            let refit = fit_with_alpha(&rest, &classes, params, alpha).unwrap();
            let scores = refit.scores(key);
            assert_eq!(predicted, argmax(&scores), "sample {i}: {scores:?}");
        }
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(RlsParams::builder().lambda(0.0).build().is_err());
        assert!(RlsParams::builder().gamma(0.0).build().is_err());
        assert!(RlsParams::builder().lambda(f64::INFINITY).build().is_err());
    }

    #[test]
    fn sets_beyond_the_closed_form_are_refused_with_the_alternative() {
        assert!(check_loo_size(LOO_LIMIT).is_ok());
        let e = check_loo_size(LOO_LIMIT + 1).unwrap_err().to_string();
        assert!(e.contains(&format!("{} samples", LOO_LIMIT + 1)), "{e}");
        assert!(e.contains("use the SVM") && e.contains("k-fold"), "{e}");
        assert!(!e.contains("--"), "library errors name no flags: {e}");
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
}
