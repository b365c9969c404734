//! Cross-validation (seed eq. 1, zero-one loss) over a grid of
//! parameters, and the choice of the best point: leave-one-out by default,
//! k-fold on request ([`Validation`]).
//!
//! The grids and the validation are [`grid`]'s, the points, their counts
//! and the choice [`report`]'s. The counts come from each model's own
//! cross-validation, beside the model because it is made of its parts.
//! A key design decision is that every shortcut there is exact, not
//! approximate:
//! - SVM (`svm::cv`): a fold re-solves only the binary problems where a
//!   removed point is a support vector, warm started and held to the
//!   optimality conditions; the vote bound leaves unsolved the pairs that
//!   cannot change a prediction; along C, once no α in play is at its
//!   bound, the larger C values of that γ have the same counts.
//! - RLS: the closed form of [`super::rls`], one eigen-decomposition per γ,
//!   up to [`super::rls::LOO_LIMIT`] samples.
//!
//! The slow references (`svm_loocv_errors_by_refit`,
//! `rls_loocv_errors_by_refit`) refit for every sample; tests check both
//! give the same counts. One driver runs the γ columns of either model in
//! parallel with rayon, and results are collected in grid order, so
//! reports are deterministic.

mod grid;
mod report;

use rayon::prelude::*;

use super::rls::{loo_errors, LooBasis, RlsParams};
use super::svm::cv::{k_folds, leave_one_out_folds, svm_cv_errors_over_c};
use super::svm::{check_training_set, DecompositionSettings, SvmParams};
use super::{fit_model, Model, ModelKind};
use crate::diag::{Error, Result};
use crate::progress::Progress;
use crate::runtime::{Label, WindowKey};

pub use grid::{Grid, GridSettings, GridSettingsBuilder, Spacing, Validation};
pub use report::{fixed_json, GridPoint, GridReport, PointParams};
use report::choose;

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
            let folds = match settings.validation() {
                Validation::LeaveOneOut => leave_one_out_folds(data),
                Validation::KFold(k) => k_folds(data, k)?,
            };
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

/// The parameters of the one point of `settings`'s grids when every
/// parameter of its model is fixed (C and γ for the SVM, λ and γ for RLS:
/// grids of one value), so that no cross-validation is needed to choose
/// it; `None` when one of them is a grid to search.
pub fn fixed_params(settings: &GridSettings) -> Result<Option<PointParams>> {
    let single = |g: &Grid| (g.values().len() == 1).then(|| g.values()[0]);
    let gamma = single(&settings.gamma);
    Ok(match settings.kind {
        ModelKind::Svm => match (single(&settings.c), gamma) {
            (Some(c), Some(gamma)) => Some(PointParams::Svm(
                SvmParams::builder().c(c).gamma(gamma).build()?,
            )),
            _ => None,
        },
        ModelKind::Rls => match (single(&settings.lambda), gamma) {
            (Some(lambda), Some(gamma)) => Some(PointParams::Rls(
                RlsParams::builder().lambda(lambda).gamma(gamma).build()?,
            )),
            _ => None,
        },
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


#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::svm::tests::synthetic;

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
