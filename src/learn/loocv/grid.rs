//! The grids a cross-validation searches and how it counts errors.

use super::super::ModelKind;
use crate::diag::{Error, Result};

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
    pub(super) kind: ModelKind,
    pub(super) c: Grid,
    pub(super) gamma: Grid,
    pub(super) lambda: Grid,
    pub(super) validation: Validation,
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


#[cfg(test)]
mod tests {
    use super::*;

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
}
