//! The RBF kernel over window keys, and the merged training points.
//!
//! Features are the 50 key bits as 0/1, so ‖xi − xj‖² is the number of bits
//! in which two keys differ: `popcount(ki ^ kj)`, an integer in 0..=50. A key
//! design decision is to tabulate `exp(−γ d)` for those 51 distances once per
//! γ: a kernel value is then one XOR, one popcount and one load, exact (the
//! same `exp` of the same product scikit-learn computes) and allocation-free,
//! which is what a `Controller` deciding on board needs.

use std::collections::BTreeMap;

use crate::runtime::{Label, WindowKey, KEY_BITS};

/// Squared Euclidean distance between the feature vectors of two keys.
#[inline]
pub fn sq_distance(a: WindowKey, b: WindowKey) -> u32 {
    (a.bits() ^ b.bits()).count_ones()
}

/// `exp(−γ d)` for every possible squared distance d = 0..=50.
#[derive(Clone, Debug, PartialEq)]
pub struct RbfTable {
    gamma: f64,
    values: [f64; KEY_BITS as usize + 1],
}

impl RbfTable {
    /// The table for width `gamma` (validated by the callers' parameter
    /// builders: positive and finite).
    pub fn new(gamma: f64) -> RbfTable {
        let mut values = [0.0; KEY_BITS as usize + 1];
        for (d, v) in values.iter_mut().enumerate() {
            *v = (-gamma * d as f64).exp();
        }
        RbfTable { gamma, values }
    }

    /// The width γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// `exp(−γ d)` for a squared distance `d` in 0..=50.
    #[inline]
    pub fn at_distance(&self, d: u32) -> f64 {
        self.values[d as usize]
    }

    /// `exp(−γ ‖a − b‖²)`.
    #[inline]
    pub fn eval(&self, a: WindowKey, b: WindowKey) -> f64 {
        self.values[sq_distance(a, b) as usize]
    }
}

/// A distinct (window, label) pair of a training set and how often it
/// occurs. Merging repeats makes the SVM duals smaller and their solutions
/// unique; the order (by key, then label) makes every fit deterministic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Point {
    pub key: WindowKey,
    pub label: Label,
    pub weight: u32,
}

/// The distinct points of `data`, sorted by key then label.
pub(crate) fn merge(data: &[(WindowKey, Label)]) -> Vec<Point> {
    let mut counts: BTreeMap<(WindowKey, Label), u32> = BTreeMap::new();
    for &(key, label) in data {
        *counts.entry((key, label)).or_default() += 1;
    }
    counts
        .into_iter()
        .map(|((key, label), weight)| Point { key, label, weight })
        .collect()
}

/// The labels present in `data`, ascending.
pub(crate) fn classes(data: &[(WindowKey, Label)]) -> Vec<Label> {
    let mut seen = [false; 9];
    for &(_, l) in data {
        seen[l.index() as usize] = true;
    }
    Label::ALL
        .into_iter()
        .filter(|l| seen[l.index() as usize])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::Cell;

    #[test]
    fn distance_counts_differing_feature_bits() {
        let a = WindowKey::LONE;
        // Empty → module flips one bit; module → obstacle flips two.
        let b = a.with_cell(0, Cell::Module);
        let c = b.with_cell(0, Cell::Obstacle);
        assert_eq!(sq_distance(a, a), 0);
        assert_eq!(sq_distance(a, b), 1);
        assert_eq!(sq_distance(b, c), 2);
        let t = RbfTable::new(0.1);
        assert_eq!(t.eval(a, a), 1.0);
        assert_eq!(t.eval(b, c), (-0.2f64).exp());
    }

    #[test]
    fn merging_counts_repeats_and_sorts() {
        let a = WindowKey::LONE;
        let b = a.with_cell(3, Cell::Module);
        let data = [
            (b, Label::E),
            (a, Label::Stay),
            (b, Label::E),
            (b, Label::Stay),
        ];
        let pts = merge(&data);
        let got: Vec<_> = pts.iter().map(|p| (p.key, p.label, p.weight)).collect();
        assert_eq!(
            got,
            [(a, Label::Stay, 1), (b, Label::Stay, 1), (b, Label::E, 2)]
        );
        assert_eq!(classes(&data), [Label::Stay, Label::E]);
    }
}
