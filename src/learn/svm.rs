//! C-SVC with the RBF kernel, multi-class one-versus-one, each binary dual
//! solved by clarabel.
//!
//! For every pair of classes (i < j, ascending labels) the dual
//! `min ½αᵀQα − 1ᵀα, yᵀα = 0, 0 ≤ α ≤ C·w` is handed to clarabel, with y = +1
//! for the lower class, Q = (yᵢyⱼK(xᵢ, xⱼ)) given as its upper triangle (a
//! lower-only P silently becomes diagonal), and w the number of copies of a
//! merged (window, label) point. The bias is the multiplier of the equality
//! row. A decision votes for the lower class when its pair's decision value
//! is positive, as LIBSVM does, and the most voted class wins, ties to the
//! lower label.
//!
//! clarabel solves each dual by working sets: first the 40 points nearest
//! the other class (or, in a leave-one-out fold, the full problem's support
//! vectors), then every left-out point that breaks its optimality condition
//! yᵢf(xᵢ) ≥ 1 − [`KKT_TOLERANCE`] is added, until none does. The answer is
//! an optimum of the whole problem, found from much smaller QPs.
//!
//! A key design decision is that a support vector is a point whose α exceeds
//! [`SV_THRESHOLD`] · C (an interior-point solver never returns an exact
//! zero), and that the model keeps support vectors alone: the fitted model,
//! the LOOCV shortcut and a full refit all decide through the same
//! thresholded sums, so they agree exactly.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};

use faer::{linalg::solvers::Solve, Mat};

use super::kernel::{classes, merge, Point, RbfTable};
use crate::diag::{Error, Result};
use crate::runtime::{Controller, Label, WindowKey};

/// A point is a support vector when its α exceeds this fraction of C.
pub const SV_THRESHOLD: f64 = 1e-8;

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
            table: RbfTable::new(params.gamma),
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

/// A solved binary dual over some of the merged points.
#[derive(Clone, Debug)]
pub(crate) struct BinarySolution {
    pub positive: Label,
    pub negative: Label,
    /// (index into the merged points, αᵢyᵢ) of the support vectors.
    pub coef: Vec<(usize, f64)>,
    /// b, the multiplier of the equality row.
    pub bias: f64,
    /// (index into the merged points, α) of every point of the final
    /// working set, thresholded or not; points outside it have α = 0.
    pub alpha: Vec<(usize, f64)>,
}

impl BinarySolution {
    /// Whether merged point `i` is a support vector of this problem.
    pub fn is_support(&self, i: usize) -> bool {
        self.coef.binary_search_by_key(&i, |&(j, _)| j).is_ok()
    }

    /// The decision value at `key`.
    pub fn value(&self, points: &[Point], table: &RbfTable, key: WindowKey) -> f64 {
        let mut f = self.bias;
        for &(i, c) in &self.coef {
            f += c * table.eval(points[i].key, key);
        }
        f
    }
}

/// An α counts as strictly inside its box [0, C·w] when it is below
/// (1 − this)·C·w. The solver's tolerances are 1e-10, so an α that is at
/// its bound at the optimum comes back within ~1e-10·C·w of it: this margin
/// is 10⁴ times that, and an α at the bound can never pass for a free one.
pub const BOX_MARGIN: f64 = 1e-6;

/// Reuses a solution solved at C₁ for the same problem at a larger C₂,
/// when that is exact, or `None`.
///
/// Why it is exact: the dual at C is `min ½αᵀQα − 1ᵀα, yᵀα = 0,
/// 0 ≤ α ≤ C·w`. If the optimum α* at C₁ has every αᵢ < C₁·wᵢ (no upper
/// bound active), its KKT conditions are those of the problem with the
/// upper bounds dropped: αᵢ > 0 ⇒ yᵢf(xᵢ) = 1, αᵢ = 0 ⇒ yᵢf(xᵢ) ≥ 1, with
/// the same bias. C appears in none of them, and α* is feasible for every
/// C₂ > C₁, so α* (and b) is optimal at C₂ too; the dual's optimum on
/// merged points gives one classifier, so the decision values, and hence
/// every vote and LOOCV error, are those a fresh solve at C₂ gives. The
/// box test uses [`BOX_MARGIN`]; the support vectors are re-thresholded at
/// [`SV_THRESHOLD`]·C₂ as a fresh solve would be; and rather than trust
/// the argument blindly the KKT conditions are re-checked at C₂ over every
/// point of the pair (`weights`, > 0), at [`KKT_TOLERANCE`], as a working
/// set solve checks its own answer.
pub(crate) fn reuse_at_larger_c(
    solution: &BinarySolution,
    points: &[Point],
    weights: &[u32],
    c1: f64,
    c2: f64,
    table: &RbfTable,
) -> Option<BinarySolution> {
    if c2 < c1 {
        return None;
    }
    let inside = solution
        .alpha
        .iter()
        .all(|&(i, a)| a < (1.0 - BOX_MARGIN) * c1 * weights[i] as f64);
    if !inside {
        return None;
    }
    let threshold = SV_THRESHOLD * c2;
    let sign = |i: usize| {
        if points[i].label == solution.positive {
            1.0
        } else {
            -1.0
        }
    };
    let reused = BinarySolution {
        positive: solution.positive,
        negative: solution.negative,
        coef: solution
            .alpha
            .iter()
            .filter(|&&(_, a)| a > threshold)
            .map(|&(i, a)| (i, a * sign(i)))
            .collect(),
        bias: solution.bias,
        alpha: solution.alpha.clone(),
    };
    let members = pair_members(points, weights, solution.positive, solution.negative);
    let kkt = members.iter().all(|&i| {
        let margin = sign(i) * reused.value(points, table, points[i].key);
        if reused.is_support(i) {
            (margin - 1.0).abs() <= KKT_TOLERANCE
        } else {
            margin >= 1.0 - KKT_TOLERANCE
        }
    });
    kkt.then_some(reused)
}

/// Solves the dual over `weights` at `c` by guessing that its active sets
/// are those of `template` (solved over `template_weights` at
/// `template_c`), or `None` when the guess is wrong.
///
/// Why it is exact: with the points split into free F (0 < α < C·w),
/// bounded B (α = C·w) and zero Z (α = 0), the KKT conditions of the dual
/// are the linear system yᵢf(xᵢ) = 1 on F with yᵀα = 0, i.e.
/// `[Q_FF y_F; y_Fᵀ 0][α_F; b] = [1 − Q_FB·α_B; −y_Bᵀα_B]`, plus the
/// inequalities 0 < α_F < C·w, yᵢf(xᵢ) ≤ 1 on B and ≥ 1 on Z. A solution
/// of the system that meets the inequalities (checked here over every
/// point of the pair at [`KKT_TOLERANCE`], α_F against [`BOX_MARGIN`] and
/// [`SV_THRESHOLD`]) is an optimum of the dual, whatever the guess came
/// from: the next C of a grid (the sets stay put while C moves a little:
/// the regularisation path is piecewise linear) or the full problem for a
/// leave-one-out fold (one point fewer). Every guess is verified; a wrong
/// one costs a small dense solve and falls back to clarabel.
pub(crate) fn solve_on_active_sets(
    template: &BinarySolution,
    template_weights: &[u32],
    template_c: f64,
    points: &[Point],
    weights: &[u32],
    c: f64,
    table: &RbfTable,
) -> Option<BinarySolution> {
    let sign = |i: usize| {
        if points[i].label == template.positive {
            1.0
        } else {
            -1.0
        }
    };
    let mut free = Vec::new();
    let mut bounded = Vec::new();
    for &(i, a) in &template.alpha {
        if weights[i] == 0 || a <= SV_THRESHOLD * template_c {
            continue;
        }
        if a > (1.0 - BOX_MARGIN) * template_c * template_weights[i] as f64 {
            bounded.push(i);
        } else {
            free.push(i);
        }
    }
    if free.is_empty() {
        return None;
    }
    let m = free.len();
    let k = |i: usize, j: usize| sign(i) * sign(j) * table.eval(points[i].key, points[j].key);
    let bound = |i: usize| c * weights[i] as f64;
    let lhs = Mat::from_fn(m + 1, m + 1, |r, col| match (r < m, col < m) {
        (true, true) => k(free[r], free[col]),
        (true, false) => sign(free[r]),
        (false, true) => sign(free[col]),
        (false, false) => 0.0,
    });
    let rhs = Mat::from_fn(m + 1, 1, |r, _| {
        if r < m {
            1.0 - bounded
                .iter()
                .map(|&j| k(free[r], j) * bound(j))
                .sum::<f64>()
        } else {
            -bounded.iter().map(|&j| sign(j) * bound(j)).sum::<f64>()
        }
    });
    let x = lhs.partial_piv_lu().solve(&rhs);
    let mut alpha: Vec<(usize, f64)> = Vec::with_capacity(m + bounded.len());
    for (r, &i) in free.iter().enumerate() {
        let a = x[(r, 0)];
        let ok = a.is_finite() && a > SV_THRESHOLD * c && a < (1.0 - BOX_MARGIN) * bound(i);
        if !ok {
            return None;
        }
        alpha.push((i, a));
    }
    alpha.extend(bounded.iter().map(|&i| (i, bound(i))));
    alpha.sort_unstable_by_key(|&(i, _)| i);
    let bias = x[(m, 0)];
    if !bias.is_finite() {
        return None;
    }
    let solution = BinarySolution {
        positive: template.positive,
        negative: template.negative,
        coef: alpha.iter().map(|&(i, a)| (i, a * sign(i))).collect(),
        bias,
        alpha,
    };
    let members = pair_members(points, weights, template.positive, template.negative);
    let kkt = members.iter().all(|&i| {
        let margin = sign(i) * solution.value(points, table, points[i].key);
        if free.binary_search(&i).is_ok() {
            (margin - 1.0).abs() <= KKT_TOLERANCE
        } else if bounded.binary_search(&i).is_ok() {
            margin <= 1.0 + KKT_TOLERANCE
        } else {
            margin >= 1.0 - KKT_TOLERANCE
        }
    });
    kkt.then_some(solution)
}

/// Solves the binary dual of classes `positive` < `negative` over the
/// merged `points`, whose weights are taken from `weights` (a point of
/// weight 0 is left out).
pub(crate) fn solve_pair(
    points: &[Point],
    weights: &[u32],
    positive: Label,
    negative: Label,
    params: SvmParams,
    table: &RbfTable,
) -> Result<BinarySolution> {
    let members = pair_members(points, weights, positive, negative);
    solve_members(points, weights, &members, positive, negative, params, table)
}

/// The merged points of a pair's problem: its two classes, weight > 0.
fn pair_members(points: &[Point], weights: &[u32], positive: Label, negative: Label) -> Vec<usize> {
    (0..points.len())
        .filter(|&i| weights[i] > 0 && (points[i].label == positive || points[i].label == negative))
        .collect()
}

/// A point outside the working set is left at α = 0 when its margin
/// yᵢf(xᵢ) is at least 1 − this.
pub const KKT_TOLERANCE: f64 = 1e-6;

/// Solves the same problem as [`solve_pair`] by a working set: first on
/// `initial` (for a leave-one-out fold, the full problem's support
/// vectors), then adding every point whose α = 0 breaks the optimality
/// condition yᵢf(xᵢ) ≥ 1, until none does. The result is an optimum of the
/// whole problem (every KKT condition holds), which the dual's uniqueness
/// on merged points makes the same solution up to solver tolerance.
pub(crate) fn solve_pair_from(
    points: &[Point],
    weights: &[u32],
    positive: Label,
    negative: Label,
    params: SvmParams,
    table: &RbfTable,
    initial: &[usize],
) -> Result<BinarySolution> {
    let members = pair_members(points, weights, positive, negative);
    let mut inside = vec![false; points.len()];
    let mut work: Vec<usize> = Vec::new();
    for &i in initial {
        if members.binary_search(&i).is_ok() && !inside[i] {
            inside[i] = true;
            work.push(i);
        }
    }
    loop {
        work.sort_unstable();
        let has_both = work.iter().any(|&i| points[i].label == positive)
            && work.iter().any(|&i| points[i].label == negative);
        if !has_both || work.len() == members.len() {
            return solve_pair(points, weights, positive, negative, params, table);
        }
        let sol = solve_members(points, weights, &work, positive, negative, params, table)?;
        let violators: Vec<usize> = members
            .iter()
            .copied()
            .filter(|&i| !inside[i])
            .filter(|&i| {
                let y = if points[i].label == positive {
                    1.0
                } else {
                    -1.0
                };
                y * sol.value(points, table, points[i].key) < 1.0 - KKT_TOLERANCE
            })
            .collect();
        if violators.is_empty() {
            return Ok(sol);
        }
        for i in violators {
            inside[i] = true;
            work.push(i);
        }
    }
}

/// Solves the dual over the given merged points (sorted indices).
fn solve_members(
    points: &[Point],
    weights: &[u32],
    members: &[usize],
    positive: Label,
    negative: Label,
    params: SvmParams,
    table: &RbfTable,
) -> Result<BinarySolution> {
    let n = members.len();
    let y: Vec<f64> = members
        .iter()
        .map(|&i| {
            if points[i].label == positive {
                1.0
            } else {
                -1.0
            }
        })
        .collect();
    // P: the upper triangle of Q, column by column.
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::with_capacity(n * (n + 1) / 2);
    let mut nzval = Vec::with_capacity(n * (n + 1) / 2);
    colptr.push(0);
    for j in 0..n {
        for i in 0..=j {
            rowval.push(i);
            nzval.push(y[i] * y[j] * table.eval(points[members[i]].key, points[members[j]].key));
        }
        colptr.push(rowval.len());
    }
    let p = CscMatrix::new(n, n, colptr, rowval, nzval);
    let q = vec![-1.0; n];
    // A: row 0 is yᵀ (= 0); rows 1..=n are −α + s = 0; rows n+1..=2n are
    // α + s = C·w; both slack blocks non-negative.
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::with_capacity(3 * n);
    let mut nzval = Vec::with_capacity(3 * n);
    colptr.push(0);
    for (j, &yj) in y.iter().enumerate() {
        rowval.extend([0, 1 + j, 1 + n + j]);
        nzval.extend([yj, -1.0, 1.0]);
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(2 * n + 1, n, colptr, rowval, nzval);
    let mut b = vec![0.0; 2 * n + 1];
    for (k, &i) in members.iter().enumerate() {
        b[1 + n + k] = params.c * weights[i] as f64;
    }
    let cones = [ZeroConeT(1), NonnegativeConeT(2 * n)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(400)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .tol_ktratio(1e-8)
        .direct_solve_method("faer".to_owned())
        .max_threads(1)
        .build()
        .map_err(|e| Error::internal(format!("clarabel settings: {e}")))?;
    let failed = |what: String| {
        Error::solver(format!(
            "the SVM dual of {positive} against {negative} did not solve ({what}) at C = {}, gamma = {}",
            params.c, params.gamma
        ))
    };
    let mut solver =
        DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(|e| failed(e.to_string()))?;
    solver.solve();
    let sol = &solver.solution;
    if !matches!(
        sol.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        return Err(failed(format!("{:?}", sol.status)));
    }
    let threshold = SV_THRESHOLD * params.c;
    let coef = members
        .iter()
        .zip(&y)
        .zip(&sol.x)
        .filter(|&(_, &alpha)| alpha > threshold)
        .map(|((&i, &yi), &alpha)| (i, alpha * yi))
        .collect();
    let alpha = members.iter().copied().zip(sol.x.iter().copied()).collect();
    Ok(BinarySolution {
        positive,
        negative,
        coef,
        bias: sol.z[0],
        alpha,
    })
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

/// Fits the merged points with the given weights (the LOOCV refits share
/// this with [`fit_svm`]).
pub(crate) fn fit_points(
    points: &[Point],
    weights: &[u32],
    classes: &[Label],
    params: SvmParams,
    table: &RbfTable,
) -> Result<Vec<BinarySolution>> {
    class_pairs(classes)
        .into_iter()
        .map(|(a, b)| fit_pair(points, weights, a, b, params, table))
        .collect()
}

/// Fits one pair of a full problem, from its points nearest the other class.
pub(crate) fn fit_pair(
    points: &[Point],
    weights: &[u32],
    positive: Label,
    negative: Label,
    params: SvmParams,
    table: &RbfTable,
) -> Result<BinarySolution> {
    let initial = nearest_to_the_other_class(points, weights, positive, negative);
    solve_pair_from(points, weights, positive, negative, params, table, &initial)
}

/// How many points a pair's first working set holds.
const FIRST_WORKING_SET: usize = 40;

/// The first working set of a pair: its points closest to the other class
/// (the likely support vectors), ties by index. Only a starting guess:
/// [`solve_pair_from`] adds whatever the optimum needs.
fn nearest_to_the_other_class(
    points: &[Point],
    weights: &[u32],
    positive: Label,
    negative: Label,
) -> Vec<usize> {
    let members = pair_members(points, weights, positive, negative);
    let mut by_distance: Vec<(u32, usize)> = members
        .iter()
        .map(|&i| {
            let d = members
                .iter()
                .filter(|&&j| points[j].label != points[i].label)
                .map(|&j| super::kernel::sq_distance(points[i].key, points[j].key))
                .min()
                .unwrap_or(0);
            (d, i)
        })
        .collect();
    by_distance.sort_unstable();
    by_distance
        .into_iter()
        .take(FIRST_WORKING_SET)
        .map(|(_, i)| i)
        .collect()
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

/// Fits a one-versus-one RBF SVM to `data`. `Err` for an empty or
/// single-class training set, or a dual clarabel cannot solve.
pub fn fit_svm(data: &[(WindowKey, Label)], params: &SvmParams) -> Result<SvmModel> {
    let classes = check_training_set(data)?;
    let points = merge(data);
    let weights: Vec<u32> = points.iter().map(|p| p.weight).collect();
    let table = RbfTable::new(params.gamma);
    let solutions = fit_points(&points, &weights, &classes, *params, &table)?;
    Ok(assemble(&points, classes, &solutions, *params))
}

/// The decision of a set of solved pairs over merged points: the same vote
/// as [`SvmModel::decide`], on unassembled solutions.
pub(crate) fn vote(
    classes: &[Label],
    solutions: &[&BinarySolution],
    points: &[Point],
    table: &RbfTable,
    key: WindowKey,
) -> Label {
    let mut votes = [0u32; 9];
    for s in solutions {
        let winner = if s.value(points, table, key) > 0.0 {
            s.positive
        } else {
            s.negative
        };
        votes[winner.index() as usize] += 1;
    }
    most_voted(classes, &votes)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::runtime::Cell;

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
        let s = solve_pair(&points, &weights, Label::Stay, Label::E, params, &table).unwrap();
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
}
