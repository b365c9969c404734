//! The fitted one-versus-one SVM as a value: its support vectors, one
//! binary classifier per pair of classes, and the vote that decides.
//!
//! A key design decision is that the model keeps support vectors alone,
//! each stored once however many pairs use it, and that deciding
//! allocates nothing: a decision is a vote over the pairs, each a sum of
//! table lookups ([`RbfTable`]), so the model is a [`Controller`].

use super::dual::BinarySolution;
use super::SvmParams;
use crate::learn::kernel::{Point, RbfTable};
use crate::runtime::{Controller, Label, WindowKey};

/// A support vector: a training window and its label.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct SupportVector {
    pub key: WindowKey,
    pub label: Label,
}

/// One binary classifier of the one-versus-one scheme.
#[derive(Clone, Debug, PartialEq)]
pub struct SvmPair {
    /// The class voted for when the decision value is positive (the lower).
    pub positive: Label,
    /// The class voted for otherwise.
    pub negative: Label,
    /// b in f(x) = Σ coefᵢ K(svᵢ, x) + b.
    pub bias: f64,
    /// (index into the model's support vectors, αᵢyᵢ), by index.
    pub coef: Vec<(u32, f64)>,
}

/// A fitted one-versus-one SVM.
#[derive(Clone, Debug, PartialEq)]
pub struct SvmModel {
    pub(crate) params: SvmParams,
    pub(crate) table: RbfTable,
    pub(crate) classes: Vec<Label>,
    pub(crate) support_vectors: Vec<SupportVector>,
    pub(crate) pairs: Vec<SvmPair>,
}

impl SvmModel {
    /// Assembles a model from its parts (used by the model file reader,
    /// which has validated them).
    pub(crate) fn from_parts(
        params: SvmParams,
        classes: Vec<Label>,
        support_vectors: Vec<SupportVector>,
        pairs: Vec<SvmPair>,
    ) -> SvmModel {
        SvmModel {
            params,
            table: RbfTable::new(params.gamma()),
            classes,
            support_vectors,
            pairs,
        }
    }

    pub fn params(&self) -> SvmParams {
        self.params
    }

    /// The classes of the training set, ascending.
    pub fn classes(&self) -> &[Label] {
        &self.classes
    }

    /// The support vectors, sorted by key then label.
    pub fn support_vectors(&self) -> &[SupportVector] {
        &self.support_vectors
    }

    /// The binary classifiers, in LIBSVM's order (0 vs 1, 0 vs 2, …).
    pub fn pairs(&self) -> &[SvmPair] {
        &self.pairs
    }

    /// The decision values of every pair for `key`, in pair order.
    pub fn decision_values(&self, key: WindowKey) -> Vec<f64> {
        self.pairs.iter().map(|p| self.pair_value(p, key)).collect()
    }

    #[inline]
    fn pair_value(&self, pair: &SvmPair, key: WindowKey) -> f64 {
        let mut f = pair.bias;
        for &(i, c) in &pair.coef {
            f += c * self.table.eval(self.support_vectors[i as usize].key, key);
        }
        f
    }
}

impl Controller for SvmModel {
    fn decide(&self, key: WindowKey) -> Label {
        let mut votes = [0u32; 9];
        for p in &self.pairs {
            let winner = if self.pair_value(p, key) > 0.0 {
                p.positive
            } else {
                p.negative
            };
            votes[winner.index() as usize] += 1;
        }
        most_voted(&self.classes, &votes)
    }
}

/// The class with most votes, ties to the lower label.
fn most_voted(classes: &[Label], votes: &[u32; 9]) -> Label {
    let mut best = classes[0];
    for &c in classes {
        if votes[c.index() as usize] > votes[best.index() as usize] {
            best = c;
        }
    }
    best
}

/// Assembles the model of the solved pairs: the support vectors of every
/// pair, deduplicated and sorted, and each pair's coefficients on them.
pub(crate) fn assemble(
    points: &[Point],
    classes: Vec<Label>,
    solutions: &[BinarySolution],
    params: SvmParams,
) -> SvmModel {
    let mut used: Vec<usize> = solutions
        .iter()
        .flat_map(|s| s.coef.iter().map(|&(i, _)| i))
        .collect();
    used.sort_unstable();
    used.dedup();
    let support_vectors = used
        .iter()
        .map(|&i| SupportVector {
            key: points[i].key,
            label: points[i].label,
        })
        .collect();
    let pairs = solutions
        .iter()
        .map(|s| SvmPair {
            positive: s.positive,
            negative: s.negative,
            bias: s.bias,
            coef: s
                .coef
                .iter()
                .map(|&(i, c)| (used.binary_search(&i).unwrap_or(0) as u32, c))
                .collect(),
        })
        .collect();
    SvmModel::from_parts(params, classes, support_vectors, pairs)
}

/// The vote's winner when it does not depend on the `open` pairs (given as
/// (positive, negative)): `votes` are the other pairs' (a [`tally`]), and
/// every way the open ones could vote gives the same winner. `None` when it
/// depends on them (or more than [`VOTE_BOUND_MAX_OPEN`] are open). Exact:
/// the leave-one-out shortcut uses it to skip re-solving pairs whose answer
/// cannot change the removed point's prediction.
pub(crate) fn vote_regardless(
    classes: &[Label],
    votes: &[u32; 9],
    open: &[(Label, Label)],
) -> Option<Label> {
    if open.len() > VOTE_BOUND_MAX_OPEN {
        return None;
    }
    let mut answer = None;
    for mask in 0u32..1 << open.len() {
        let mut v = *votes;
        for (b, &(pos, neg)) in open.iter().enumerate() {
            let winner = if mask >> b & 1 == 1 { pos } else { neg };
            v[winner.index() as usize] += 1;
        }
        let label = most_voted(classes, &v);
        match answer {
            None => answer = Some(label),
            Some(a) if a != label => return None,
            Some(_) => {}
        }
    }
    answer
}

/// The most open pairs [`vote_regardless`] enumerates (2^N outcomes).
pub(crate) const VOTE_BOUND_MAX_OPEN: usize = 10;

/// The decision of a set of solved pairs over merged points: the same vote
/// as [`SvmModel::decide`], on unassembled solutions. A pair left out of a
/// fold (one of its classes has no sample there) is `None` and does not
/// vote, as a model trained on the remaining classes would not have it.
pub(crate) fn vote(
    classes: &[Label],
    solutions: &[Option<&BinarySolution>],
    points: &[Point],
    table: &RbfTable,
    key: WindowKey,
) -> Label {
    most_voted(classes, &tally(solutions, points, table, key))
}

/// The votes of a set of solved pairs at `key`, per label number.
pub(crate) fn tally(
    solutions: &[Option<&BinarySolution>],
    points: &[Point],
    table: &RbfTable,
    key: WindowKey,
) -> [u32; 9] {
    let mut votes = [0u32; 9];
    for s in solutions.iter().flatten() {
        let winner = if s.value(points, table, key) > 0.0 {
            s.positive
        } else {
            s.negative
        };
        votes[winner.index() as usize] += 1;
    }
    votes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::kernel::RbfTable;

    /// A pair that votes for `positive` when `bias` > 0 (no support vector).
    fn constant(positive: Label, negative: Label, bias: f64) -> BinarySolution {
        BinarySolution {
            positive,
            negative,
            c: 1.0,
            coef: Vec::new(),
            bias,
            alpha: Vec::new(),
        }
    }

    #[test]
    fn the_vote_bound_answers_only_when_no_open_pair_can_change_the_winner() {
        use Label::{Stay, E, N};
        let classes = [Stay, N, E];
        let table = RbfTable::new(0.1);
        let key = WindowKey::from_fn(|_, _| crate::runtime::Cell::Empty);
        let stay_n = constant(Stay, N, 1.0);
        let stay_e = constant(Stay, E, 1.0);
        // STAY wins both of its pairs: two votes, whatever N against E does.
        let fixed = [Some(&stay_n), Some(&stay_e), None];
        assert_eq!(
            vote_regardless(&classes, &tally(&fixed, &[], &table, key), &[(N, E)]),
            Some(Stay)
        );
        // With STAY against E open, E may tie STAY or N may win.
        let n_wins = constant(Stay, N, -1.0);
        let fixed = [Some(&n_wins), None, None];
        assert_eq!(
            vote_regardless(
                &classes,
                &tally(&fixed, &[], &table, key),
                &[(Stay, E), (N, E)]
            ),
            None
        );
        // Nothing open: the plain vote.
        let all = [Some(&n_wins), Some(&stay_e), Some(&constant(N, E, 1.0))];
        assert_eq!(
            vote_regardless(&classes, &tally(&all, &[], &table, key), &[]),
            Some(vote(&classes, &all, &[], &table, key))
        );
    }
}
