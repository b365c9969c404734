//! The points of a grid search, their error counts and the choice.

use super::super::rls::RlsParams;
use super::super::svm::SvmParams;
use super::super::ModelKind;
use super::grid::Validation;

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
    /// Index of the chosen point: the smoothest within one standard error
    /// of the fewest errors (see `choose`).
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

/// The report's JSON for a fit at fixed parameters that ran no
/// cross-validation: no grid, and the chosen point's `loocv_errors` null.
pub fn fixed_json(params: &PointParams, n: usize) -> String {
    let point = GridPoint {
        params: *params,
        loocv_errors: 0,
        n,
    };
    let mut chosen = serde_json::to_value(point).expect("a point serialises");
    chosen["loocv_errors"] = serde_json::Value::Null;
    let kind = match params {
        PointParams::Svm(_) => ModelKind::Svm,
        PointParams::Rls(_) => ModelKind::Rls,
    };
    let v = serde_json::json!({"model": kind.name(), "grid": [], "chosen": chosen});
    serde_json::to_string_pretty(&v).expect("a report serialises") + "\n"
}

/// The index of the chosen point, by the one-standard-error rule (Breiman
/// et al. 1984; Hastie, Tibshirani and Friedman, *The Elements of
/// Statistical Learning*, §7.10): among the points whose error count is
/// within one standard error of the fewest (`√(e(1−e)/n)` of the error
/// rate `e`), the smoothest: the smallest γ, then the smallest C or the
/// largest λ. Why: the counts of neighbouring points differ by a sample
/// or two, well inside the noise of `n` leave-one-out trials, and a table
/// is run on windows no demonstration shows, where a wider kernel carries
/// people's gait further than one that fits every label by itself.
pub(super) fn choose(points: &[GridPoint]) -> usize {
    let Some(fewest) = points.iter().map(|p| p.loocv_errors).min() else {
        return 0;
    };
    let n = points[0].n.max(1) as f64;
    let rate = fewest as f64 / n;
    let within = fewest as f64 + (rate * (1.0 - rate) / n).sqrt() * n;
    let key = |p: &GridPoint| {
        (
            p.gamma(),
            p.c().unwrap_or(0.0),
            -p.lambda().unwrap_or(0.0),
            p.loocv_errors,
        )
    };
    let mut best: Option<usize> = None;
    for (i, p) in points.iter().enumerate() {
        if p.loocv_errors as f64 > within {
            continue;
        }
        let better = match best {
            None => true,
            Some(b) => key(p).partial_cmp(&key(&points[b])) == Some(std::cmp::Ordering::Less),
        };
        if better {
            best = Some(i);
        }
    }
    best.unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn choice_takes_the_smoothest_model_within_one_standard_error() {
        let p = |gamma, e| GridPoint {
            params: PointParams::Svm(SvmParams::builder().c(1000.0).gamma(gamma).build().unwrap()),
            loocv_errors: e,
            n: 250,
        };
        // 25 of 250 wrong: one standard error is √(0.1 · 0.9 / 250) · 250
        // = 4.7 errors, so 29 is within it and 30 is not.
        let pts = [p(0.005, 30), p(0.01, 29), p(0.13, 25), p(0.2, 26)];
        assert_eq!(choose(&pts), 1);
        let pts = [p(0.005, 30), p(0.13, 25), p(0.2, 26)];
        assert_eq!(choose(&pts), 1);
        // No error at all: nothing else is within.
        let pts = [p(0.01, 1), p(0.13, 0)];
        assert_eq!(choose(&pts), 1);
    }
}
