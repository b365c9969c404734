//! C-SVC with the RBF kernel, multi-class one-versus-one: the parameters,
//! the fit, and the parts it is made of.
//!
//! For every pair of classes (i < j, ascending labels) one binary dual is
//! solved ([`dual`]: the problem as a value, its optimality check and its
//! warm starts) by decomposition ([`smo`]: two-variable working sets chosen
//! by the optimality conditions, a kernel-row cache, shrinking), pairs in
//! parallel; the fitted [`model`] keeps the support vectors and votes. A
//! decision votes for the lower class when its pair's decision value is
//! positive, as LIBSVM does, and the most voted class wins, ties to the
//! lower label.
//!
//! A key design decision is that the model keeps support vectors alone
//! (α above [`SV_THRESHOLD`] · C) and that every answer a fit or the LOOCV
//! uses has passed the same optimality check
//! ([`dual::BinaryDual::kkt_holds`]): the fitted model, the LOOCV
//! shortcut and a full refit decide through the same sums, so they agree.

pub(crate) mod cv;
pub mod dual;
pub mod model;
pub mod smo;

use rayon::prelude::*;

use super::kernel::{classes, merge, Point, RbfTable};
use crate::diag::{Error, Result};
use crate::runtime::{Label, WindowKey};

pub use cv::{
    svm_kfold_errors_over_c, svm_loocv_errors, svm_loocv_errors_by_refit, svm_loocv_errors_over_c,
};
use dual::{BinaryDual, BinarySolution, WarmStart};
pub use dual::{ACTIVE_SET_LIMIT, BOX_MARGIN, KKT_TOLERANCE, SV_THRESHOLD};
use model::{assemble, tally, vote, vote_regardless};
pub use model::{SupportVector, SvmModel, SvmPair};
pub use smo::{DecompositionSettings, DecompositionSettingsBuilder};

/// The parameters of an SVM fit. Build with [`SvmParams::builder`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SvmParams {
    c: f64,
    gamma: f64,
}

/// Validating builder for [`SvmParams`].
#[derive(Clone, Copy, Debug)]
pub struct SvmParamsBuilder {
    c: f64,
    gamma: f64,
}

impl SvmParams {
    /// A builder with the defaults C = 10000, γ = 0.05 (inside the seed's
    /// ranges).
    pub fn builder() -> SvmParamsBuilder {
        SvmParamsBuilder {
            c: 10000.0,
            gamma: 0.05,
        }
    }

    /// The margin penalty C.
    pub fn c(&self) -> f64 {
        self.c
    }

    /// The kernel width γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
}

impl SvmParamsBuilder {
    /// The margin penalty C; default 10000.
    pub fn c(mut self, c: f64) -> Self {
        self.c = c;
        self
    }

    /// The kernel width γ; default 0.05.
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.gamma = gamma;
        self
    }

    /// Checks that C and γ are positive and finite.
    pub fn build(self) -> Result<SvmParams> {
        positive("C", self.c)?;
        positive("gamma", self.gamma)?;
        Ok(SvmParams {
            c: self.c,
            gamma: self.gamma,
        })
    }
}

/// `Err` (a usage error naming `name`) unless `v` is positive and finite.
pub fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::usage(format!(
            "{name} must be a positive number, not {v}"
        )))
    }
}

/// Every binary problem of the one-versus-one scheme for the given class
/// list, in LIBSVM's order.
pub(crate) fn class_pairs(classes: &[Label]) -> Vec<(Label, Label)> {
    let mut out = Vec::new();
    for (i, &a) in classes.iter().enumerate() {
        for &b in &classes[i + 1..] {
            out.push((a, b));
        }
    }
    out
}

/// Checks that a training set has samples of at least two classes.
pub(crate) fn check_training_set(data: &[(WindowKey, Label)]) -> Result<Vec<Label>> {
    if data.is_empty() {
        return Err(Error::usage("the training set has no samples"));
    }
    let cls = classes(data);
    if cls.len() < 2 {
        return Err(Error::usage(format!(
            "the training set has a single class ({}): a classifier needs two at least",
            cls[0]
        )));
    }
    Ok(cls)
}

/// Solves every pair of `classes` over the merged points with the given
/// weights, pairs in parallel, in LIBSVM's order (the LOOCV shares this
/// with [`fit_svm`]).
pub(crate) fn fit_points(
    points: &[Point],
    weights: &[u32],
    classes: &[Label],
    params: SvmParams,
    table: &RbfTable,
    settings: &DecompositionSettings,
) -> Result<Vec<BinarySolution>> {
    class_pairs(classes)
        .into_par_iter()
        .map(|pair| BinaryDual::new(points, weights, pair, params.c, table).solve(None, settings))
        .collect()
}

/// Fits a one-versus-one RBF SVM to `data`. `Err` for an empty or
/// single-class training set, or a dual the solver cannot solve.
pub fn fit_svm(data: &[(WindowKey, Label)], params: &SvmParams) -> Result<SvmModel> {
    fit_svm_with(data, params, &DecompositionSettings::default())
}

/// [`fit_svm`] with the given solver settings.
pub fn fit_svm_with(
    data: &[(WindowKey, Label)],
    params: &SvmParams,
    settings: &DecompositionSettings,
) -> Result<SvmModel> {
    let classes = check_training_set(data)?;
    let points = merge(data);
    let weights: Vec<u32> = points.iter().map(|p| p.weight).collect();
    let table = RbfTable::new(params.gamma);
    let solutions = fit_points(&points, &weights, &classes, *params, &table, settings)?;
    Ok(assemble(&points, classes, &solutions, *params))
}

/// The reference fit: every pair's whole dual solved by clarabel
/// ([`BinaryDual::solve_reference`]); for small sets and tests.
pub fn fit_svm_reference(data: &[(WindowKey, Label)], params: &SvmParams) -> Result<SvmModel> {
    let classes = check_training_set(data)?;
    let points = merge(data);
    let weights: Vec<u32> = points.iter().map(|p| p.weight).collect();
    let table = RbfTable::new(params.gamma);
    let solutions = class_pairs(&classes)
        .into_iter()
        .map(|pair| BinaryDual::new(&points, &weights, pair, params.c, &table).solve_reference())
        .collect::<Result<Vec<_>>>()?;
    Ok(assemble(&points, classes, &solutions, *params))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::runtime::{Cell, Controller};

    /// A small synthetic training set: windows with a module east of the
    /// centre say STAY, with the east cell empty and a module below say E,
    /// with an obstacle north say S; noise cells make them distinct.
    pub(crate) fn synthetic() -> Vec<(WindowKey, Label)> {
        let mut out = Vec::new();
        let noise = [0usize, 4, 20, 24, 1, 23];
        for (m, &k) in noise.iter().enumerate() {
            for variant in 0..3u32 {
                let base = WindowKey::LONE.with_cell(
                    k,
                    [Cell::Empty, Cell::Module, Cell::Obstacle][variant as usize],
                );
                let east = WindowKey::offset_index(1, 0).unwrap();
                let south = WindowKey::offset_index(0, -1).unwrap();
                let north = WindowKey::offset_index(0, 1).unwrap();
                out.push((base.with_cell(east, Cell::Module), Label::Stay));
                out.push((base.with_cell(south, Cell::Module), Label::E));
                if m % 2 == 0 {
                    out.push((base.with_cell(north, Cell::Obstacle), Label::S));
                }
            }
        }
        // A repeat and a contradiction.
        out.push(out[0]);
        out.push((out[1].0, Label::Stay));
        out
    }

    #[test]
    fn fits_and_reproduces_most_training_labels() {
        let data = synthetic();
        let params = SvmParams::builder().c(1000.0).gamma(0.1).build().unwrap();
        let model = fit_svm(&data, &params).unwrap();
        assert_eq!(model.classes(), [Label::Stay, Label::E, Label::S]);
        assert_eq!(model.pairs().len(), 3);
        let right = data.iter().filter(|(k, l)| model.decide(*k) == *l).count();
        // Only the contradicting sample can be wrong.
        assert!(right >= data.len() - 1, "{right} of {}", data.len());
    }

    #[test]
    fn bias_is_the_equality_multiplier_with_the_right_sign() {
        // At a free support vector (0 < α < C), f(x) = y exactly.
        let data = synthetic();
        let params = SvmParams::builder().c(1000.0).gamma(0.1).build().unwrap();
        let points = merge(&data);
        let weights: Vec<u32> = points.iter().map(|p| p.weight).collect();
        let table = RbfTable::new(params.gamma);
        let dual = BinaryDual::new(&points, &weights, (Label::Stay, Label::E), params.c, &table);
        let s = dual.solve_reference().unwrap();
        let mut free = 0;
        for &(i, c) in &s.coef {
            let alpha = c.abs();
            if alpha < 0.999 * params.c * points[i].weight as f64 {
                free += 1;
                let y = if points[i].label == Label::Stay {
                    1.0
                } else {
                    -1.0
                };
                let f = s.value(&points, &table, points[i].key);
                assert!((f - y).abs() < 1e-5, "f = {f}, y = {y}");
            }
        }
        assert!(free > 0);
    }

    #[test]
    fn bad_parameters_and_training_sets_are_refused() {
        assert!(SvmParams::builder().c(0.0).build().is_err());
        assert!(SvmParams::builder().gamma(-1.0).build().is_err());
        assert!(SvmParams::builder().c(f64::NAN).build().is_err());
        let p = SvmParams::builder().build().unwrap();
        let err = fit_svm(&[], &p).unwrap_err().to_string();
        assert!(err.contains("no samples"), "{err}");
        let one = [(WindowKey::LONE, Label::E)];
        let err = fit_svm(&one, &p).unwrap_err().to_string();
        assert!(err.contains("single class (E)"), "{err}");
    }

    /// A deterministic set of `n` random windows, labelled by three of
    /// their cells with some label noise: overlapping classes, so many α
    /// reach their bounds.
    pub(crate) fn random_set(n: usize, seed: u64) -> Vec<(WindowKey, Label)> {
        use rand_core::RngCore;
        let mut rng = rand_pcg::Pcg64Mcg::new(seed as u128 | 1);
        let cells = [Cell::Empty, Cell::Module, Cell::Obstacle];
        (0..n)
            .map(|_| {
                let mut key = WindowKey::LONE;
                for k in 0..25 {
                    key = key.with_cell(k, cells[(rng.next_u32() % 3) as usize]);
                }
                let r = rng.next_u32() % 10;
                let label = if r == 0 {
                    Label::S
                } else if key.cell_at(13) == Cell::Module {
                    Label::Stay
                } else if key.cell_at(7) == Cell::Empty {
                    Label::E
                } else {
                    Label::N
                };
                (key, label)
            })
            .collect()
    }

    /// Decision values at the training windows and at other windows.
    fn values(model: &SvmModel, data: &[(WindowKey, Label)]) -> Vec<f64> {
        let others = random_set(100, 99);
        data.iter()
            .chain(&others)
            .flat_map(|&(k, _)| model.decision_values(k))
            .collect()
    }

    fn assert_close(a: &[f64], b: &[f64], what: &str) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() <= 1e-4 * (1.0 + y.abs()),
                "{what}: {x} against {y}"
            );
        }
    }

    #[test]
    fn decomposition_finds_the_reference_optimum() {
        for (data, c, gamma) in [
            (synthetic(), 1000.0, 0.1),
            (random_set(150, 1), 10.0, 0.05),
            (random_set(150, 2), 1000.0, 0.2),
        ] {
            let params = SvmParams::builder().c(c).gamma(gamma).build().unwrap();
            let reference = fit_svm_reference(&data, &params).unwrap();
            let want = values(&reference, &data);
            let settings = [
                DecompositionSettings::default(),
                DecompositionSettings::builder()
                    .shrinking(false)
                    .build()
                    .unwrap(),
                DecompositionSettings::builder()
                    .cache_bytes(0)
                    .tolerance(KKT_TOLERANCE / 10.0)
                    .build()
                    .unwrap(),
            ];
            for s in &settings {
                let model = fit_svm_with(&data, &params, s).unwrap();
                assert_close(&values(&model, &data), &want, &format!("C {c} {s:?}"));
                assert_eq!(model.support_vectors(), reference.support_vectors());
                let decided = |m: &SvmModel| -> Vec<Label> {
                    data.iter().map(|&(k, _)| m.decide(k)).collect()
                };
                assert_eq!(decided(&model), decided(&reference));
            }
        }
    }

    #[test]
    fn every_answer_passes_the_optimality_check_and_warm_starts_verify() {
        let data = random_set(120, 3);
        let points = merge(&data);
        let weights: Vec<u32> = points.iter().map(|p| p.weight).collect();
        let table = RbfTable::new(0.1);
        let s = DecompositionSettings::default();
        let pair = (Label::Stay, Label::E);
        let at = |c| BinaryDual::new(&points, &weights, pair, c, &table);
        let small = at(0.5).solve(None, &s).unwrap();
        assert!(at(0.5).kkt_holds(&small));
        let reference = at(0.5).solve_reference().unwrap();
        assert!(at(0.5).kkt_holds(&reference));
        // With α at the bound, the answer at C = 0.5 is no answer at 1000.
        assert!(small.alpha.iter().any(|a| a.at_bound));
        assert!(at(1000.0).try_warm(WarmStart::Unchanged(&small)).is_none());
        // Seeded or cold, the decomposition reaches the same optimum.
        let cold = at(1000.0).solve(None, &s).unwrap();
        let seeded = at(1000.0).solve(Some(&small), &s).unwrap();
        assert!(at(1000.0).kkt_holds(&cold) && at(1000.0).kkt_holds(&seeded));
        for (a, b) in cold.alpha.iter().zip(&seeded.alpha) {
            assert_eq!(a.index, b.index);
            assert!((a.value - b.value).abs() <= 1e-6 * (1.0 + a.value));
        }
        // Each answer is its own warm start.
        assert!(at(1000.0).try_warm(WarmStart::Unchanged(&cold)).is_some());
        assert!(at(1000.0).try_warm(WarmStart::ActiveSets(&cold)).is_some());
        // A fold without a support vector's only copy is another problem.
        let sv = cold
            .alpha
            .iter()
            .find(|a| points[a.index].weight == 1)
            .unwrap()
            .index;
        let mut fold = weights.clone();
        fold[sv] = 0;
        let dual = BinaryDual::new(&points, &fold, pair, 1000.0, &table);
        assert!(dual.try_warm(WarmStart::Unchanged(&cold)).is_none());
        let answer = dual
            .solve_from(&[WarmStart::Unchanged(&cold)], Some(&cold), &s)
            .unwrap();
        assert!(dual.kkt_holds(&answer) && !answer.is_support(sv));
    }
}
