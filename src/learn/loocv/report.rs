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

/// The index of the best point under the tie rule of [`GridReport::chosen`].
pub(super) fn choose(points: &[GridPoint]) -> usize {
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
}
