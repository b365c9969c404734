//! The binary dual of one pair of classes as a value, its solutions, and
//! the warm starts that answer it without a solve.
//!
//! For classes `positive` < `negative` over the merged points, the dual is
//! `min ½αᵀQα − 1ᵀα, yᵀα = 0, 0 ≤ αᵢ ≤ C·wᵢ` with y = +1 for the lower
//! class, Qᵢⱼ = yᵢyⱼK(xᵢ, xⱼ) and wᵢ the copies of a merged (window,
//! label) point in this problem (0 leaves it out: a leave-one-out or
//! k-fold problem is the full one with fewer copies). A key design
//! decision is that every answer, however found, is accepted only through
//! [`BinaryDual::kkt_holds`]: the optimality conditions of the whole
//! problem, checked over every member at [`KKT_TOLERANCE`]. A guess that
//! passes is an optimum (the conditions are sufficient for this convex
//! problem); one that fails costs a check and falls through to the next
//! [`WarmStart`], then to the decomposition solver ([`super::smo`]): first
//! on the members near the seed's optimum alone (its support vectors and
//! the members within [`NEAR_MARGIN`] of the margin), which a neighbouring
//! problem's optimum rarely leaves, and on the whole problem only when that
//! answer does not pass the check.
//!
//! The decomposition's answer is polished once, here: its active sets are
//! solved exactly as a linear system ([`WarmStart::ActiveSets`]), kept only
//! when every condition holds, so its α are the exact optimum to rounding.
//! The polish is first tried at LIBSVM's gap of 10⁻³ ([`LOOSE_GAP`]), and
//! the slow tail of the iteration to [`KKT_TOLERANCE`]/2 is only run when
//! the active sets found there do not verify (which made leave-one-out
//! over 2 259 samples 1.7 times faster, with the same counts).
//! clarabel solves the whole dual as an interior-point problem
//! ([`BinaryDual::solve_reference`]): the reference for small problems and
//! tests, not the production path, since its time and memory grow with
//! the square and cube of the pair's size.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use faer::{linalg::solvers::Solve, Mat};

use super::smo::{self, DecompositionSettings, NoConvergence, Problem, Smo};
use crate::diag::{Error, Result};
use crate::learn::kernel::{Point, RbfTable};
use crate::runtime::{Label, WindowKey};

/// A point is a support vector when its α exceeds this fraction of C.
pub const SV_THRESHOLD: f64 = 1e-8;

/// An α counts as strictly inside its box [0, C·w] when it is below
/// (1 − this)·C·w. The solvers end within ~1e-10·C·w of a bound (clarabel)
/// or exactly on it (the decomposition), so an α at its bound never passes
/// for a free one.
pub const BOX_MARGIN: f64 = 1e-6;

/// The optimality conditions hold when every margin yᵢf(xᵢ) is within
/// this of its condition: = 1 for a free α, ≤ 1 at the upper bound, ≥ 1
/// at zero.
pub const KKT_TOLERANCE: f64 = 1e-6;

// The decomposition's loosest gap is half the tolerance, so its answers
// can pass the check.
const _: () = assert!(KKT_TOLERANCE == 2.0 * smo::MAX_GAP);

/// The gap of the decomposition's first stop (LIBSVM's stopping
/// tolerance), where its answer is first polished.
const LOOSE_GAP: f64 = 1e-3;

/// The largest free set solved exactly by a dense system (an
/// [`WarmStart::ActiveSets`] guess, or the polish of a decomposition
/// answer); beyond it the cube of the size costs more than it saves.
pub const ACTIVE_SET_LIMIT: usize = 600;

/// How far beyond the margin a member counts as near an optimum for
/// [`BinaryDual::solve_near`].
pub const NEAR_MARGIN: f64 = 0.25;

/// One binary problem of the one-versus-one scheme.
#[derive(Clone, Debug)]
pub(crate) struct BinaryDual<'a> {
    points: &'a [Point],
    weights: &'a [u32],
    positive: Label,
    negative: Label,
    c: f64,
    table: &'a RbfTable,
    members: Vec<usize>,
}

/// One α of a solution: the merged point, its value, and whether it was
/// at its upper bound in the problem it was solved for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Alpha {
    pub index: usize,
    pub value: f64,
    pub at_bound: bool,
}

/// A solved binary dual over some of the merged points.
#[derive(Clone, Debug)]
pub(crate) struct BinarySolution {
    pub positive: Label,
    pub negative: Label,
    /// The C it was solved at.
    pub c: f64,
    /// (index into the merged points, αᵢyᵢ) of the support vectors.
    pub coef: Vec<(usize, f64)>,
    /// b in f(x) = Σ αᵢyᵢK(xᵢ, x) + b.
    pub bias: f64,
    /// Every non-zero α, by index; points not listed have α = 0.
    pub alpha: Vec<Alpha>,
}

impl BinarySolution {
    /// Whether merged point `i` is a support vector of this problem.
    pub fn is_support(&self, i: usize) -> bool {
        self.coef.binary_search_by_key(&i, |&(j, _)| j).is_ok()
    }

    /// Whether some α is at its upper bound C·w (in the problem it was
    /// solved for).
    pub fn has_bounded_alpha(&self) -> bool {
        self.alpha.iter().any(|a| a.at_bound)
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

/// A guess at a dual's optimum, from a neighbouring problem's solution.
#[derive(Clone, Copy, Debug)]
pub(crate) enum WarmStart<'s> {
    /// The solution as it is: exact when the neighbour's bounds that
    /// changed are inactive (a larger C with no α at its bound; a fold
    /// that removes copies of points whose α stays inside the new box).
    Unchanged(&'s BinarySolution),
    /// The neighbour's free and bounded sets, with α and b re-solved from
    /// the linear system they imply: exact when the sets are the same
    /// (the regularisation path is piecewise linear in C, and one point
    /// fewer rarely moves them).
    ActiveSets(&'s BinarySolution),
}

impl<'a> BinaryDual<'a> {
    /// The dual of `positive` < `negative` over the merged `points`, with
    /// copies from `weights` (0 leaves a point out), at `c`.
    pub fn new(
        points: &'a [Point],
        weights: &'a [u32],
        (positive, negative): (Label, Label),
        c: f64,
        table: &'a RbfTable,
    ) -> BinaryDual<'a> {
        let members = (0..points.len())
            .filter(|&i| {
                weights[i] > 0 && (points[i].label == positive || points[i].label == negative)
            })
            .collect();
        BinaryDual {
            points,
            weights,
            positive,
            negative,
            c,
            table,
            members,
        }
    }

    /// Whether both classes have a member (else there is nothing to solve).
    pub fn has_both_classes(&self) -> bool {
        let pos = self.members.iter().any(|&i| self.y(i) > 0.0);
        let neg = self.members.iter().any(|&i| self.y(i) < 0.0);
        pos && neg
    }

    /// yᵢ: +1 for the lower class, −1 for the other.
    #[inline]
    pub fn y(&self, i: usize) -> f64 {
        if self.points[i].label == self.positive {
            1.0
        } else {
            -1.0
        }
    }

    /// The upper bound C·wᵢ of αᵢ.
    #[inline]
    pub fn upper(&self, i: usize) -> f64 {
        self.c * self.weights[i] as f64
    }

    /// Qᵢⱼ = yᵢyⱼK(xᵢ, xⱼ).
    #[inline]
    fn q(&self, i: usize, j: usize) -> f64 {
        self.y(i) * self.y(j) * self.table.eval(self.points[i].key, self.points[j].key)
    }

    /// The solution with these α (by merged index, any order) and bias:
    /// support vectors above [`SV_THRESHOLD`]·C, bounds marked against
    /// this problem's box.
    pub fn solution(
        &self,
        alpha: impl IntoIterator<Item = (usize, f64)>,
        bias: f64,
    ) -> BinarySolution {
        let mut alpha: Vec<Alpha> = alpha
            .into_iter()
            .filter(|&(_, a)| a != 0.0)
            .map(|(i, a)| Alpha {
                index: i,
                value: a,
                at_bound: self.weights[i] > 0 && a >= (1.0 - BOX_MARGIN) * self.upper(i),
            })
            .collect();
        alpha.sort_unstable_by_key(|a| a.index);
        let threshold = SV_THRESHOLD * self.c;
        let coef = alpha
            .iter()
            .filter(|a| a.value > threshold)
            .map(|a| (a.index, a.value * self.y(a.index)))
            .collect();
        BinarySolution {
            positive: self.positive,
            negative: self.negative,
            c: self.c,
            coef,
            bias,
            alpha,
        }
    }

    /// Whether `sol` is an optimum of this problem: its α are feasible
    /// (members only, inside their boxes, yᵀα = 0) and every member meets
    /// its condition at [`KKT_TOLERANCE`]: margin = 1 for a free α, ≤ 1 at
    /// the upper bound, ≥ 1 at zero.
    pub fn kkt_holds(&self, sol: &BinarySolution) -> bool {
        if (sol.positive, sol.negative) != (self.positive, self.negative) {
            return false;
        }
        let threshold = SV_THRESHOLD * self.c;
        let mut balance = 0.0;
        let mut scale = 1.0;
        for a in &sol.alpha {
            let member = self.members.binary_search(&a.index).is_ok();
            if a.value > threshold && !member {
                return false;
            }
            if a.value < 0.0 || (member && a.value > self.upper(a.index) * (1.0 + 1e-12)) {
                return false;
            }
            if member {
                balance += self.y(a.index) * a.value;
                scale += a.value;
            }
        }
        if balance.abs() > 1e-9 * scale {
            return false;
        }
        let value = self.decision(sol);
        let mut k = 0;
        self.members.iter().all(|&i| {
            while k < sol.alpha.len() && sol.alpha[k].index < i {
                k += 1;
            }
            let a = match sol.alpha.get(k) {
                Some(a) if a.index == i => a.value,
                _ => 0.0,
            };
            let margin = self.y(i) * value(self.points[i].key.bits());
            if a <= threshold {
                margin >= 1.0 - KKT_TOLERANCE
            } else if a >= (1.0 - BOX_MARGIN) * self.upper(i) {
                margin <= 1.0 + KKT_TOLERANCE
            } else {
                (margin - 1.0).abs() <= KKT_TOLERANCE
            }
        })
    }

    /// The answer of one warm start, if it is an optimum of this problem.
    pub fn try_warm(&self, start: WarmStart) -> Option<BinarySolution> {
        let sol = self.guess(start)?;
        self.kkt_holds(&sol).then_some(sol)
    }

    /// One warm start's guess at the optimum, not yet checked (`None` when
    /// an active-set guess cannot be made).
    fn guess(&self, start: WarmStart) -> Option<BinarySolution> {
        match start {
            WarmStart::Unchanged(s) => {
                Some(self.solution(s.alpha.iter().map(|a| (a.index, a.value)), s.bias))
            }
            WarmStart::ActiveSets(s) => self.solve_on_active_sets(s),
        }
    }

    /// The decision value of `sol` at a key's bits: the same sum, in the
    /// same order, as [`BinarySolution::value`], read from one array of the
    /// support vectors' keys and coefficients instead of through the points.
    fn decision<'s>(&self, sol: &'s BinarySolution) -> impl Fn(u64) -> f64 + 's
    where
        'a: 's,
    {
        let support: Vec<(u64, f64)> = sol
            .coef
            .iter()
            .map(|&(j, c)| (self.points[j].key.bits(), c))
            .collect();
        let (bias, table) = (sol.bias, self.table);
        move |key| {
            let mut f = bias;
            for &(k, c) in &support {
                f += c * table.at_distance((k ^ key).count_ones());
            }
            f
        }
    }

    /// The optimum: the first of `starts` that is one, else the
    /// decomposition solver from the last active-set guess that failed its
    /// check (when one was made: it is the exact optimum of a problem with
    /// nearly the same active sets, so it starts the solver close), or from
    /// `seed`'s α (projected onto this problem's box), or from zero.
    pub fn solve_from(
        &self,
        starts: &[WarmStart],
        seed: Option<&BinarySolution>,
        settings: &DecompositionSettings,
    ) -> Result<BinarySolution> {
        let mut guess = None;
        for &start in starts {
            let Some(sol) = self.guess(start) else {
                continue;
            };
            if self.kkt_holds(&sol) {
                return Ok(sol);
            }
            if matches!(start, WarmStart::ActiveSets(_)) {
                guess = Some(sol);
            }
        }
        let seed = guess.as_ref().or(seed);
        if let Some(s) = seed {
            if let Some(sol) = self.solve_near(s, settings)? {
                return Ok(sol);
            }
        }
        self.solve(seed, settings)
    }

    /// The decomposition solver on the members near `seed`'s optimum only
    /// (its support vectors and the members whose margin under it is below
    /// 1 + [`NEAR_MARGIN`]; the others kept at α = 0), then checked on the
    /// whole problem. A neighbouring problem's optimum changes only there,
    /// so the smaller problem usually is the whole answer; when the check
    /// fails, the whole problem is solved from the smaller one's α. `None`
    /// when the near set is not much smaller than the problem.
    fn solve_near(
        &self,
        seed: &BinarySolution,
        settings: &DecompositionSettings,
    ) -> Result<Option<BinarySolution>> {
        let threshold = SV_THRESHOLD * self.c;
        let value = self.decision(seed);
        let mut k = 0;
        let near: Vec<usize> = self
            .members
            .iter()
            .copied()
            .filter(|&i| {
                while k < seed.alpha.len() && seed.alpha[k].index < i {
                    k += 1;
                }
                if matches!(seed.alpha.get(k), Some(a) if a.index == i && a.value > threshold) {
                    return true;
                }
                self.y(i) * value(self.points[i].key.bits()) < 1.0 + NEAR_MARGIN
            })
            .collect();
        if 4 * near.len() > 3 * self.members.len() {
            return Ok(None);
        }
        let smaller = BinaryDual {
            members: near,
            ..self.clone()
        };
        if !smaller.has_both_classes() {
            return Ok(None);
        }
        let part = smaller.solve(Some(seed), settings)?;
        let whole = self.solution(part.alpha.iter().map(|a| (a.index, a.value)), part.bias);
        if self.kkt_holds(&whole) {
            return Ok(Some(whole));
        }
        self.solve(Some(&whole), settings).map(Some)
    }

    /// The optimum by the decomposition solver ([`super::smo`]) from
    /// `seed`'s α or from zero, polished on its active sets when the free
    /// set is small enough ([`ACTIVE_SET_LIMIT`]) and the polished answer
    /// verifies: then the α are the exact solution of the optimality
    /// system, to rounding. The polish is tried at [`LOOSE_GAP`] first
    /// (see the module text), then once at the settings' gap.
    pub fn solve(
        &self,
        seed: Option<&BinarySolution>,
        settings: &DecompositionSettings,
    ) -> Result<BinarySolution> {
        if !self.has_both_classes() {
            return Err(self.failed("one class has no sample"));
        }
        let mut smo = Smo::new(self.problem(), seed.map(|s| self.alpha_of(s)), settings);
        let stalled = |e: NoConvergence| {
            self.failed(&format!(
                "no convergence in {} decomposition steps",
                e.steps
            ))
        };
        if LOOSE_GAP > settings.tolerance() {
            smo.run(LOOSE_GAP).map_err(stalled)?;
            if let Some(polished) = self.try_warm(WarmStart::ActiveSets(&self.answer(&smo))) {
                return Ok(polished);
            }
        }
        smo.run(settings.tolerance()).map_err(stalled)?;
        let sol = self.answer(&smo);
        Ok(self.try_warm(WarmStart::ActiveSets(&sol)).unwrap_or(sol))
    }

    /// The problem as the decomposition sees it: one variable per member.
    fn problem(&self) -> Problem {
        let members = &self.members;
        Problem {
            keys: members.iter().map(|&i| self.points[i].key.bits()).collect(),
            y: members.iter().map(|&i| self.y(i)).collect(),
            upper: members.iter().map(|&i| self.upper(i)).collect(),
            kernel: std::array::from_fn(|d| self.table.at_distance(d as u32)),
            c: self.c,
        }
    }

    /// `sol`'s α by member (0 where it has none).
    fn alpha_of(&self, sol: &BinarySolution) -> Vec<f64> {
        let mut alpha = vec![0.0; self.members.len()];
        for a in &sol.alpha {
            if let Ok(t) = self.members.binary_search(&a.index) {
                alpha[t] = a.value;
            }
        }
        alpha
    }

    /// The decomposition's current answer as a solution of this problem.
    fn answer(&self, smo: &Smo) -> BinarySolution {
        let (alpha, bias) = smo.answer();
        self.solution(self.members.iter().copied().zip(alpha), bias)
    }

    /// Solves the optimality system on `template`'s active sets: with the
    /// members split into free F, bounded B (α = C·w) and zero, the
    /// conditions are `[Q_FF y_F; y_Fᵀ 0][α_F; b] = [1 − Q_FB·α_B;
    /// −y_Bᵀα_B]`. `None` when there is no free α or too many
    /// ([`ACTIVE_SET_LIMIT`]); the caller verifies the inequalities.
    fn solve_on_active_sets(&self, template: &BinarySolution) -> Option<BinarySolution> {
        let threshold = SV_THRESHOLD * template.c;
        let mut free = Vec::new();
        let mut bounded = Vec::new();
        for a in &template.alpha {
            if self.weights[a.index] == 0 || a.value <= threshold {
                continue;
            }
            if a.at_bound {
                bounded.push(a.index);
            } else {
                free.push(a.index);
            }
        }
        let m = free.len();
        if m == 0 || m > ACTIVE_SET_LIMIT {
            return None;
        }
        let lhs = Mat::from_fn(m + 1, m + 1, |r, col| match (r < m, col < m) {
            (true, true) => self.q(free[r], free[col]),
            (true, false) => self.y(free[r]),
            (false, true) => self.y(free[col]),
            (false, false) => 0.0,
        });
        let rhs = Mat::from_fn(m + 1, 1, |r, _| {
            if r < m {
                1.0 - bounded
                    .iter()
                    .map(|&j| self.q(free[r], j) * self.upper(j))
                    .sum::<f64>()
            } else {
                -bounded
                    .iter()
                    .map(|&j| self.y(j) * self.upper(j))
                    .sum::<f64>()
            }
        });
        let x = lhs.partial_piv_lu().solve(&rhs);
        let bias = x[(m, 0)];
        let finite = (0..=m).all(|r| x[(r, 0)].is_finite());
        if !finite {
            return None;
        }
        let alpha = free
            .iter()
            .enumerate()
            .map(|(r, &i)| (i, x[(r, 0)]))
            .chain(bounded.iter().map(|&i| (i, self.upper(i))));
        Some(self.solution(alpha, bias))
    }

    /// The whole dual handed to clarabel as one dense interior-point
    /// problem (P the upper triangle of Q: a lower-only P silently becomes
    /// diagonal; the bias is the multiplier of the equality row). The
    /// reference for small problems and tests.
    pub fn solve_reference(&self) -> Result<BinarySolution> {
        let members = &self.members;
        let n = members.len();
        let y: Vec<f64> = members.iter().map(|&i| self.y(i)).collect();
        let mut colptr = Vec::with_capacity(n + 1);
        let mut rowval = Vec::with_capacity(n * (n + 1) / 2);
        let mut nzval = Vec::with_capacity(n * (n + 1) / 2);
        colptr.push(0);
        for j in 0..n {
            for i in 0..=j {
                rowval.push(i);
                nzval.push(self.q(members[i], members[j]));
            }
            colptr.push(rowval.len());
        }
        let p = CscMatrix::new(n, n, colptr, rowval, nzval);
        let q = vec![-1.0; n];
        // A: row 0 is yᵀ (= 0); rows 1..=n are −α + s = 0; rows n+1..=2n
        // are α + s = C·w; both slack blocks non-negative.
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
            b[1 + n + k] = self.upper(i);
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
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings)
            .map_err(|e| self.failed(&e.to_string()))?;
        solver.solve();
        let sol = &solver.solution;
        if !matches!(
            sol.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ) {
            return Err(self.failed(&format!("{:?}", sol.status)));
        }
        Ok(self.solution(members.iter().copied().zip(sol.x.iter().copied()), sol.z[0]))
    }

    /// The error of a solver that did not finish.
    pub fn failed(&self, what: &str) -> Error {
        Error::solver(format!(
            "the SVM dual of {} against {} did not solve ({what}) at C = {}, gamma = {}",
            self.positive,
            self.negative,
            self.c,
            self.table.gamma()
        ))
    }
}
