//! Learning a controller from labelled windows: an RBF SVM (one-versus-one,
//! duals solved by clarabel) or kernel RLS (one-versus-all, faer), with
//! parameters chosen by leave-one-out cross-validation over a grid.
//!
//! Learning functions take the training set as `&[(WindowKey, Label)]`;
//! the features are the 50 key bits, so the kernel is exact and cheap
//! ([`kernel`]). A key design decision is that a trained [`Model`] is itself
//! a [`Controller`]: the simulator, the distiller and `lrc predict` use it
//! directly, and deciding allocates nothing. The model file ([`model`]) is a
//! versioned serde JSON format, the one stable interface of this module.
//!
//! **Architecture Invariant:** nothing here touches files; callers pass
//! text in and take text out.

pub mod heatmap;
pub mod kernel;
pub mod loocv;
pub mod model;
pub mod rls;
pub mod svm;
pub mod svs;

pub use heatmap::heatmap_svg;
pub use loocv::{
    fixed_json, fixed_params, loocv_grid, train, Grid, GridPoint, GridReport, GridSettings, GridSettingsBuilder,
    PointParams, Spacing, Validation,
};
pub use model::{load_model, InputHash, Provenance, FORMAT_VERSION};
pub use rls::{
    fit_rls, rls_loocv_errors, rls_loocv_errors_by_refit, RlsModel, RlsParams, RlsParamsBuilder,
};
pub use svm::{
    fit_svm, fit_svm_reference, fit_svm_with, svm_kfold_errors_over_c, svm_loocv_errors,
    svm_loocv_errors_by_refit, svm_loocv_errors_over_c, DecompositionSettings, SupportVector,
    SvmModel, SvmPair, SvmParams, SvmParamsBuilder,
};
pub use svs::{superpose, svs_svg, ClassCells};

use crate::diag::Result;
use crate::runtime::{Controller, Label, WindowKey};

/// Which classifier.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ModelKind {
    Svm,
    Rls,
}

impl ModelKind {
    /// `svm` or `rls`, as in model files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Svm => "svm",
            ModelKind::Rls => "rls",
        }
    }
}

/// A trained classifier and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub classifier: Classifier,
    pub provenance: Provenance,
}

/// The fitted classifier of a [`Model`].
#[derive(Clone, Debug, PartialEq)]
pub enum Classifier {
    Svm(SvmModel),
    Rls(RlsModel),
}

impl Model {
    /// A model with the provenance of this lrc and no recorded inputs.
    pub fn new(classifier: Classifier) -> Model {
        Model {
            classifier,
            provenance: Provenance::default(),
        }
    }

    pub fn kind(&self) -> ModelKind {
        match self.classifier {
            Classifier::Svm(_) => ModelKind::Svm,
            Classifier::Rls(_) => ModelKind::Rls,
        }
    }

    /// The classes the model can answer, ascending.
    pub fn classes(&self) -> &[Label] {
        match &self.classifier {
            Classifier::Svm(m) => m.classes(),
            Classifier::Rls(m) => m.classes(),
        }
    }

    /// The same model with its provenance replaced.
    pub fn with_provenance(mut self, provenance: Provenance) -> Model {
        self.provenance = provenance;
        self
    }

    /// A few lines for people: the kind, the parameters, and the support
    /// vectors per class (SVM) or the stored points (RLS).
    pub fn summary(&self) -> String {
        match &self.classifier {
            Classifier::Svm(m) => {
                let per_class: Vec<String> = svs::superpose(m)
                    .iter()
                    .map(|c| format!("{} {}", c.label, c.support_vectors))
                    .collect();
                format!(
                    "svm, C = {}, gamma = {}: {} support vectors ({})\n",
                    m.params().c(),
                    m.params().gamma(),
                    m.support_vectors().len(),
                    per_class.join(", ")
                )
            }
            Classifier::Rls(m) => {
                let classes: Vec<&str> = m.classes().iter().map(|l| l.name()).collect();
                format!(
                    "rls, lambda = {}, gamma = {}: {} distinct windows, classes {}\n",
                    m.params().lambda(),
                    m.params().gamma(),
                    m.points().len(),
                    classes.join(", ")
                )
            }
        }
    }

    /// The model file text (see [`model`]).
    pub fn to_json(&self) -> String {
        model::to_json(self)
    }
}

impl Controller for Model {
    #[inline]
    fn decide(&self, key: WindowKey) -> Label {
        match &self.classifier {
            Classifier::Svm(m) => m.decide(key),
            Classifier::Rls(m) => m.decide(key),
        }
    }
}

/// Fits the model of one grid point.
pub fn fit_model(data: &[(WindowKey, Label)], point: &GridPoint) -> Result<Model> {
    fit(data, &point.params)
}

/// Fits the model of these parameters (no cross-validation).
pub fn fit(data: &[(WindowKey, Label)], params: &PointParams) -> Result<Model> {
    Ok(Model::new(match params {
        PointParams::Svm(p) => Classifier::Svm(fit_svm(data, p)?),
        PointParams::Rls(p) => Classifier::Rls(fit_rls(data, p)?),
    }))
}

/// Checks, before any training, that `data` has samples of two classes at
/// least; `inputs` are the files it was read from, which the error names
/// with the one class there is (or says there is none).
pub fn check_classes(data: &[(WindowKey, Label)], inputs: &[String]) -> Result<()> {
    let classes: std::collections::BTreeSet<Label> = data.iter().map(|&(_, l)| l).collect();
    if classes.len() >= 2 {
        return Ok(());
    }
    let files = match inputs {
        [] => "no file".to_string(),
        [one] => one.clone(),
        many => format!("the {} files {}", many.len(), many.join(", ")),
    };
    let what = match classes.first() {
        None => "has no sample (no move, no decision)".to_string(),
        Some(c) => format!(
            "has a single class: all {} samples are labelled {c}",
            data.len()
        ),
    };
    Err(crate::diag::Error::usage(format!(
        "the training set of {files} {what}; a classifier needs samples of two classes at least"
    )))
}

/// The values of C (SVM) the solvers are given: beyond them the dual's
/// bounds (C × the samples a point merges) overflow or vanish in double
/// precision and the solve fails, which is no fault of the input's data.
pub const C_RANGE: std::ops::RangeInclusive<f64> = 1e-3..=1e7;

/// The values of γ: the kernel is exp(−γd) for Hamming distances d from 0
/// to 50, so below 1e-4 every kernel value is 1 to within 0.5% (the kernel
/// matrix is numerically singular), and above 100 every value but d = 0 is
/// below 1e-43 (each window only sees itself).
pub const GAMMA_RANGE: std::ops::RangeInclusive<f64> = 1e-4..=1e2;

/// The values of λ (RLS): G = K + λnI must stay positive definite in
/// double precision and its entries finite.
pub const LAMBDA_RANGE: std::ops::RangeInclusive<f64> = 1e-9..=1e3;

/// `Err` (a usage error naming `name` and the range) unless `v` lies in
/// `range`: one of [`C_RANGE`], [`GAMMA_RANGE`], [`LAMBDA_RANGE`].
pub fn check_range(name: &str, v: f64, range: &std::ops::RangeInclusive<f64>) -> Result<()> {
    if range.contains(&v) {
        return Ok(());
    }
    // The value as the user would write it: 0.5 and 60000 plainly, 1e308
    // and 1e-320 as exponents (not 309 digits).
    let shown = if v.is_finite() && v != 0.0 && !(1e-3..1e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    };
    Err(crate::diag::Error::usage(format!(
        "{name} must be a number from {:e} to {:e}, not {shown}",
        range.start(),
        range.end()
    )))
}
