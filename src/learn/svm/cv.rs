//! The SVM's cross-validation: leave-one-out or k-fold error counts along
//! C for one γ. It sits beside the solver because it is made of the
//! solver's parts (the binary duals, their warm starts and solutions, the
//! vote), which stay private to [`super`].
//!
//! A key design decision is that every shortcut is exact, not approximate:
//! - A fold removes copies of some merged points. Removing points that
//!   are not support vectors of a binary problem leaves its optimum
//!   unchanged, so only the problems where a removed point is a support
//!   vector are re-solved, on exactly the data a refit would see. Each is
//!   first answered by warm starts ([`WarmStart`]: the full solution as it
//!   is, the last C's fold solution as it is or on its active sets, the
//!   full solution's active sets), each accepted only when the fold's
//!   optimality conditions hold ([`BinaryDual::kkt_holds`]), and otherwise
//!   by the decomposition solver seeded with the full solution's α. A fold
//!   that leaves a class without samples drops that class's pairs, as a
//!   model trained on the rest would not have them. In leave-one-out,
//!   repeated (window, label) samples share one fold. The C values of a γ
//!   are solved in increasing order, each dual (full and per fold) warm
//!   started from its solution at the previous C.
//! - The vote bound: a leave-one-out fold re-solves only the pairs its
//!   point is a support vector of; before each, when every way the pairs
//!   still unsolved could vote gives the point the same predicted class
//!   ([`vote_regardless`]), the prediction is known and they are not solved.
//! - Along C: once no α of any solution in play (the full problems' and
//!   the folds') is at its bound C·w, every one of them stays optimal at
//!   every larger C, so the remaining C values of that γ have the same
//!   counts and are not solved.
//!
//! The slow reference ([`svm_loocv_errors_by_refit`]) refits for every
//! sample; tests check both give the same counts.

use rayon::prelude::*;

use super::{
    check_training_set, class_pairs, fit_svm, tally, vote, vote_regardless, BinaryDual,
    BinarySolution, DecompositionSettings, SvmParams, WarmStart,
};
use crate::diag::{Error, Result};
use crate::learn::kernel::{merge, Point, RbfTable};
use crate::runtime::{Controller, Label, WindowKey};

/// The SVM's leave-one-out error count at `params`, with the exact
/// support-vector shortcut.
pub fn svm_loocv_errors(data: &[(WindowKey, Label)], params: &SvmParams) -> Result<usize> {
    let errors = svm_loocv_errors_over_c(data, &[params.c()], params.gamma())?;
    Ok(errors[0])
}

/// The SVM's leave-one-out error counts at every C of `c_values` (any
/// order; the counts come back in that order) for one γ.
pub fn svm_loocv_errors_over_c(
    data: &[(WindowKey, Label)],
    c_values: &[f64],
    gamma: f64,
) -> Result<Vec<usize>> {
    let folds = leave_one_out_folds(data);
    svm_cv_errors_over_c(
        data,
        &folds,
        c_values,
        gamma,
        &DecompositionSettings::default(),
    )
}

/// The SVM's k-fold error counts at every C of `c_values` for one γ.
pub fn svm_kfold_errors_over_c(
    data: &[(WindowKey, Label)],
    k: usize,
    c_values: &[f64],
    gamma: f64,
) -> Result<Vec<usize>> {
    let folds = k_folds(data, k)?;
    svm_cv_errors_over_c(
        data,
        &folds,
        c_values,
        gamma,
        &DecompositionSettings::default(),
    )
}

/// One fold: the copies it removes of each merged point, and how many
/// identical folds it stands for (the copies of a repeated sample in
/// leave-one-out).
#[derive(Clone, Debug)]
pub(crate) struct Fold {
    removed: Vec<(usize, u32)>,
    repeats: usize,
}

/// The leave-one-out folds over the merged points of `data` (in
/// [`merge`]'s order): repeated samples share one.
pub(crate) fn leave_one_out_folds(data: &[(WindowKey, Label)]) -> Vec<Fold> {
    merge(data)
        .iter()
        .enumerate()
        .map(|(i, p)| Fold {
            removed: vec![(i, 1)],
            repeats: p.weight as usize,
        })
        .collect()
}

/// The `k` folds of consecutive samples over the merged points of `data`
/// (in [`merge`]'s order). `Err` for fewer than two folds or more folds
/// than samples.
pub(crate) fn k_folds(data: &[(WindowKey, Label)], k: usize) -> Result<Vec<Fold>> {
    let points = merge(data);
            let n = data.len();
            if k < 2 {
                return Err(Error::usage(format!(
                    "k-fold cross-validation needs 2 folds at least, not {k}"
                )));
            }
            if k > n {
                return Err(Error::usage(format!(
                    "{k}-fold cross-validation needs at least {k} samples; the training set has {n}"
                )));
            }
            let index = |key: WindowKey, label: Label| {
                points
                    .binary_search_by(|p| (p.key, p.label).cmp(&(key, label)))
                    .expect("every sample is a merged point")
            };
            let mut start = 0;
            Ok((0..k)
                .map(|f| {
                    let len = n / k + usize::from(f < n % k);
                    let mut removed: Vec<(usize, u32)> = Vec::new();
                    let mut idx: Vec<usize> = data[start..start + len]
                        .iter()
                        .map(|&(key, label)| index(key, label))
                        .collect();
                    start += len;
                    idx.sort_unstable();
                    for i in idx {
                        match removed.last_mut() {
                            Some((j, c)) if *j == i => *c += 1,
                            _ => removed.push((i, 1)),
                        }
                    }
                    Fold {
                        removed,
                        repeats: 1,
                    }
                })
                .collect())
}

/// How often the two exact shortcuts of [`svm_cv_errors_over_c`] answered
/// without solving (for tests and measurements).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct CvShortcuts {
    /// C values whose counts were those of a smaller C (no α at a bound).
    pub c_values: usize,
    /// Fold problems left unsolved because the vote did not depend on them.
    pub fold_pairs: usize,
}

/// The error counts of `folds` at every C of `c_values` for one γ: see
/// the module text for the shortcuts.
pub(crate) fn svm_cv_errors_over_c(
    data: &[(WindowKey, Label)],
    folds: &[Fold],
    c_values: &[f64],
    gamma: f64,
    solver: &DecompositionSettings,
) -> Result<Vec<usize>> {
    Ok(svm_cv_errors_over_c_counted(data, folds, c_values, gamma, solver)?.0)
}

/// [`svm_cv_errors_over_c`], and how often its shortcuts answered.
fn svm_cv_errors_over_c_counted(
    data: &[(WindowKey, Label)],
    folds: &[Fold],
    c_values: &[f64],
    gamma: f64,
    solver: &DecompositionSettings,
) -> Result<(Vec<usize>, CvShortcuts)> {
    let mut shortcuts = CvShortcuts::default();
    let classes = check_training_set(data)?;
    let points = merge(data);
    let weights: Vec<u32> = points.iter().map(|p| p.weight).collect();
    let table = RbfTable::new(gamma);
    let pairs = class_pairs(&classes);
    let mut class_count = [0u32; 9];
    for p in &points {
        class_count[p.label.index() as usize] += p.weight;
    }
    let mut order: Vec<usize> = (0..c_values.len()).collect();
    order.sort_by(|&a, &b| c_values[a].total_cmp(&c_values[b]));
    let mut errors = vec![0usize; c_values.len()];
    let mut full: Vec<Option<BinarySolution>> = vec![None; pairs.len()];
    // cache[f][k]: the last solution of pair k in fold f, when re-solved.
    let mut cache: Vec<Vec<Option<BinarySolution>>> = vec![vec![None; pairs.len()]; folds.len()];
    for (step, &ci) in order.iter().enumerate() {
        let c = c_values[ci];
        SvmParams::builder().c(c).gamma(gamma).build()?;
        full = pairs
            .par_iter()
            .zip(full)
            .map(|(&pair, last)| {
                let dual = BinaryDual::new(&points, &weights, pair, c, &table);
                match &last {
                    Some(s) => dual.solve_from(
                        &[WarmStart::Unchanged(s), WarmStart::ActiveSets(s)],
                        Some(s),
                        solver,
                    ),
                    None => dual.solve(None, solver),
                }
                .map(Some)
            })
            .collect::<Result<Vec<_>>>()?;
        let full_now: Vec<&BinarySolution> = full.iter().flatten().collect();
        let fold_errors = folds
            .par_iter()
            .zip(cache.par_iter_mut())
            .map(|(fold, fold_cache)| {
                let mut fold_weights = weights.clone();
                let mut count = class_count;
                for &(i, k) in &fold.removed {
                    fold_weights[i] -= k;
                    count[points[i].label.index() as usize] -= k;
                }
                let present: Vec<Label> = classes
                    .iter()
                    .copied()
                    .filter(|l| count[l.index() as usize] > 0)
                    .collect();
                // Per pair: left out (a class absent), unchanged (no removed
                // point is a support vector) or to be re-solved.
                let status: Vec<Option<bool>> = full_now
                    .iter()
                    .map(|s| {
                        let both = present.contains(&s.positive) && present.contains(&s.negative);
                        both.then(|| fold.removed.iter().any(|&(i, _)| s.is_support(i)))
                    })
                    .collect();
                let mut open: Vec<usize> = (0..status.len())
                    .filter(|&k| status[k] == Some(true))
                    .collect();
                // The exact vote bound of a single removed point: when every
                // way the open pairs could vote gives the same winner, its
                // prediction is known without solving them.
                let single = match fold.removed.as_slice() {
                    [(i, copies)] if present.len() > 1 => Some((*i, *copies)),
                    _ => None,
                };
                let fixed: Vec<Option<&BinarySolution>> = full_now
                    .iter()
                    .zip(&status)
                    .map(|(s, st)| (*st == Some(false)).then_some(*s))
                    .collect();
                // The votes known so far at the removed point: the unchanged
                // pairs', then each re-solved pair's as it is solved.
                let mut votes = single.map(|(i, _)| tally(&fixed, &points, &table, points[i].key));
                let mut settled: Vec<usize> = Vec::new();
                let mut known = None;
                while let Some(&k) = open.first() {
                    if let Some(v) = &votes {
                        let undecided: Vec<(Label, Label)> = open
                            .iter()
                            .map(|&j| (full_now[j].positive, full_now[j].negative))
                            .collect();
                        known = vote_regardless(&present, v, &undecided);
                        if known.is_some() {
                            break;
                        }
                    }
                    open.remove(0);
                    let s = full_now[k];
                    let dual = BinaryDual::new(
                        &points,
                        &fold_weights,
                        (s.positive, s.negative),
                        c,
                        &table,
                    );
                    let last = fold_cache[k].take();
                    let mut starts = vec![WarmStart::Unchanged(s)];
                    if let Some(f) = &last {
                        starts.push(WarmStart::Unchanged(f));
                        starts.push(WarmStart::ActiveSets(f));
                    }
                    starts.push(WarmStart::ActiveSets(s));
                    fold_cache[k] = Some(dual.solve_from(&starts, Some(s), solver)?);
                    if let (Some(v), Some((i, _))) = (&mut votes, single) {
                        let solved = [fold_cache[k].as_ref()];
                        let add = tally(&solved, &points, &table, points[i].key);
                        for (a, b) in v.iter_mut().zip(add) {
                            *a += b;
                        }
                    }
                    settled.push(k);
                }
                if let (Some(label), Some((i, copies))) = (known, single) {
                    // The solutions this answer rests on are the unchanged
                    // full ones (in `all_free` below) and those solved
                    // before it was known.
                    let free = settled
                        .iter()
                        .flat_map(|&j| fold_cache[j].as_ref())
                        .all(|s| !s.has_bounded_alpha());
                    let wrong = usize::from(label != points[i].label) * copies as usize;
                    return Ok((wrong * fold.repeats, free, open.len()));
                }
                let refs: Vec<Option<&BinarySolution>> = full_now
                    .iter()
                    .enumerate()
                    .map(|(k, s)| {
                        match status[k] {
                            None => None,
                            Some(false) => Some(*s),
                            Some(true) => fold_cache[k].as_ref(),
                        }
                    })
                    .collect();
                // Whether every solution this fold votes with has all its
                // α strictly inside the box (then it stays optimal at any
                // larger C).
                let free = refs.iter().flatten().all(|s| !s.has_bounded_alpha());
                let mut wrong = 0usize;
                for &(i, copies) in &fold.removed {
                    let p: Point = points[i];
                    let predicted = match present.as_slice() {
                        [only] => *only,
                        _ => vote(&present, &refs, &points, &table, p.key),
                    };
                    if predicted != p.label {
                        wrong += copies as usize;
                    }
                }
                Ok((wrong * fold.repeats, free, 0))
            })
            .collect::<Result<Vec<(usize, bool, usize)>>>()?;
        errors[ci] = fold_errors.iter().map(|&(e, _, _)| e).sum();
        shortcuts.fold_pairs += fold_errors.iter().map(|&(_, _, n)| n).sum::<usize>();
        // An exact shortcut along C: when no α of any solution in play (the
        // full problems' and every fold's) is at its upper bound C·w, each
        // stays optimal for every larger C (its free α stay free, its zero
        // α keep their margins), so the support vectors, the folds that
        // touch them, their solutions and every vote are the same: so are
        // the error counts.
        let all_free = full_now.iter().all(|s| !s.has_bounded_alpha())
            && fold_errors.iter().all(|&(_, free, _)| free);
        if all_free {
            for &later in &order[step + 1..] {
                errors[later] = errors[ci];
            }
            shortcuts.c_values = order.len() - step - 1;
            break;
        }
    }
    Ok((errors, shortcuts))
}


/// The slow reference: refits the SVM without each sample in turn. A refit
/// left with one class (impossible to train) counts as an error.
pub fn svm_loocv_errors_by_refit(data: &[(WindowKey, Label)], params: &SvmParams) -> Result<usize> {
    check_training_set(data)?;
    let mut errors = 0;
    for i in 0..data.len() {
        let mut rest = data.to_vec();
        let (key, label) = rest.remove(i);
        if crate::learn::kernel::classes(&rest).len() < 2 {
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


#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::svm::tests::synthetic;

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
    fn the_shortcuts_answer_and_agree_with_refits() {
        // A set where both exact shortcuts answer: the counts along C and
        // of the folds they leave unsolved equal refits.
        let data = crate::learn::svm::tests::random_set(60, 7);
        let folds = leave_one_out_folds(&data);
        let cs = [1.0, 1000.0, 60000.0];
        let mut seen = CvShortcuts::default();
        for gamma in [0.05, 0.3] {
            let (errors, s) = svm_cv_errors_over_c_counted(
                &data,
                &folds,
                &cs,
                gamma,
                &DecompositionSettings::default(),
            )
            .unwrap();
            seen.c_values += s.c_values;
            seen.fold_pairs += s.fold_pairs;
            for (&c, &fast) in cs.iter().zip(&errors) {
                let params = SvmParams::builder().c(c).gamma(gamma).build().unwrap();
                let slow = svm_loocv_errors_by_refit(&data, &params).unwrap();
                assert_eq!(fast, slow, "C = {c}, gamma = {gamma}");
            }
        }
        assert!(seen.c_values > 0, "{seen:?}");
        assert!(seen.fold_pairs > 0, "{seen:?}");
    }
}
