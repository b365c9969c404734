//! The decomposition solver of a binary dual: sequential minimal
//! optimisation with second-order working-set selection (Fan, Chen and
//! Lin 2005, the method of LIBSVM), a kernel-row cache bounded in bytes,
//! and shrinking.
//!
//! Each step picks the working set {i, j} by the optimality conditions:
//! i the most violating index that can move up (max −yᵢ∇ᵢ over
//! I_up), j among those that can move down the one whose step decreases
//! the objective most (−b²/a, with a = K_ii + K_jj − 2K_ij). The sub-QP
//! in two variables along the line that keeps yᵀα = 0 has a closed form:
//! the unconstrained step b/a clipped to the box. That is the same
//! sub-problem clarabel would solve on a working set of two, without the
//! cost of an interior-point solve per step; clarabel solves whole
//! problems as the reference ([`BinaryDual::solve_reference`]). The
//! gradient ∇ = Qα − 1 is updated from the two kernel rows, which the
//! cache keeps (least recently used first out, within
//! [`DecompositionSettings::cache_bytes`]). Shrinking sets aside indices
//! at a bound that cannot be selected (their −y∇ lies beyond the current
//! extremes); before stopping, their gradients are rebuilt from the
//! support vectors and the whole problem is checked again, so the answer
//! is an optimum of the whole dual at the stated tolerance.
//!
//! A key design decision is that a solve runs in two stages: first to
//! LIBSVM's tolerance (a gap of 10⁻³), after which the caller polishes the
//! answer on its active sets (an exact linear solve, accepted only when
//! every optimality condition holds at [`KKT_TOLERANCE`]); when that
//! fails the iteration goes on from where it stopped down to
//! [`DecompositionSettings::tolerance`].

use super::dual::{BinaryDual, BinarySolution, WarmStart, KKT_TOLERANCE};
use crate::diag::{Error, Result};
use crate::runtime::KEY_BITS;

/// The settings of the decomposition solver. Build with
/// [`DecompositionSettings::builder`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DecompositionSettings {
    first_tolerance: f64,
    tolerance: f64,
    cache_bytes: usize,
    shrinking: bool,
}

/// Validating builder for [`DecompositionSettings`].
#[derive(Clone, Copy, Debug)]
pub struct DecompositionSettingsBuilder(DecompositionSettings);

impl Default for DecompositionSettings {
    fn default() -> Self {
        DecompositionSettings::builder()
            .build()
            .expect("the defaults are valid")
    }
}

impl DecompositionSettings {
    /// Defaults: first stage to a gap of 1e-3 (LIBSVM's), final tolerance
    /// [`KKT_TOLERANCE`]/2, 256 MiB of kernel rows per solve, shrinking on.
    pub fn builder() -> DecompositionSettingsBuilder {
        DecompositionSettingsBuilder(DecompositionSettings {
            first_tolerance: 1e-3,
            tolerance: KKT_TOLERANCE / 2.0,
            cache_bytes: 256 << 20,
            shrinking: true,
        })
    }

    pub fn cache_bytes(&self) -> usize {
        self.cache_bytes
    }
}

impl DecompositionSettingsBuilder {
    /// The gap of the first stage, before the active-set polish; default
    /// 1e-3. At most 1; set it to the final tolerance to skip the polish.
    pub fn first_tolerance(mut self, gap: f64) -> Self {
        self.0.first_tolerance = gap;
        self
    }

    /// The final gap max(−y∇ over I_up) − min(−y∇ over I_low); default
    /// 5e-7, so every margin is within [`KKT_TOLERANCE`] of its condition.
    pub fn tolerance(mut self, gap: f64) -> Self {
        self.0.tolerance = gap;
        self
    }

    /// The kernel-row cache of one solve, in bytes; default 256 MiB. At
    /// least two rows are kept whatever it says.
    pub fn cache_bytes(mut self, bytes: usize) -> Self {
        self.0.cache_bytes = bytes;
        self
    }

    /// Whether to shrink; default true.
    pub fn shrinking(mut self, on: bool) -> Self {
        self.0.shrinking = on;
        self
    }

    /// Checks 0 < tolerance ≤ KKT_TOLERANCE/2 and tolerance ≤ first ≤ 1.
    pub fn build(self) -> Result<DecompositionSettings> {
        let s = self.0;
        let ok = s.tolerance > 0.0
            && s.tolerance <= KKT_TOLERANCE / 2.0
            && s.first_tolerance >= s.tolerance
            && s.first_tolerance <= 1.0;
        if !ok {
            return Err(Error::usage(format!(
                "the decomposition needs 0 < tolerance <= {} and tolerance <= first tolerance <= 1, not {} and {}",
                KKT_TOLERANCE / 2.0,
                s.tolerance,
                s.first_tolerance
            )));
        }
        Ok(s)
    }
}

/// a = K_ii + K_jj − 2K_ij is replaced by this when it is not positive
/// (two copies of one window with opposite labels).
const TAU: f64 = 1e-12;

/// Solves `dual` from `seed`'s α (clipped to the box and rebalanced so
/// yᵀα = 0) or from α = 0; see the module text for the two stages.
pub(crate) fn solve(
    dual: &BinaryDual,
    seed: Option<&BinarySolution>,
    settings: &DecompositionSettings,
) -> Result<BinarySolution> {
    if !dual.has_both_classes() {
        return Err(dual.failed("one class has no sample"));
    }
    let mut smo = Smo::new(dual, seed, settings);
    smo.run(settings.first_tolerance)?;
    let first = smo.solution();
    if settings.first_tolerance <= settings.tolerance {
        return Ok(first);
    }
    if let Some(polished) = dual.try_warm(WarmStart::ActiveSets(&first)) {
        return Ok(polished);
    }
    smo.run(settings.tolerance)?;
    Ok(smo.solution())
}

/// The state of one decomposition solve, over the dual's members by
/// local index 0..n.
struct Smo<'d, 'a> {
    dual: &'d BinaryDual<'a>,
    kernel: Kernel,
    positive: Vec<bool>,
    upper: Vec<f64>,
    alpha: Vec<f64>,
    grad: Vec<f64>,
    active: Vec<usize>,
    cache: RowCache,
    shrinking: bool,
    iterations: u64,
    max_iterations: u64,
}

impl<'d, 'a> Smo<'d, 'a> {
    fn new(
        dual: &'d BinaryDual<'a>,
        seed: Option<&BinarySolution>,
        settings: &DecompositionSettings,
    ) -> Self {
        let members = dual.members();
        let n = members.len();
        let points = dual.points();
        let mut smo = Smo {
            dual,
            kernel: Kernel {
                keys: members.iter().map(|&i| points[i].key.bits()).collect(),
                positive: members.iter().map(|&i| dual.y(i) > 0.0).collect(),
                values: std::array::from_fn(|d| dual.table().at_distance(d as u32)),
            },
            positive: members.iter().map(|&i| dual.y(i) > 0.0).collect(),
            upper: members.iter().map(|&i| dual.upper(i)).collect(),
            alpha: vec![0.0; n],
            grad: vec![-1.0; n],
            active: (0..n).collect(),
            cache: RowCache::new(n, settings.cache_bytes),
            shrinking: settings.shrinking,
            iterations: 0,
            max_iterations: (100 * n as u64).max(10_000_000),
        };
        if let Some(seed) = seed {
            smo.seed(seed);
        }
        smo
    }

    #[inline]
    fn y(&self, t: usize) -> f64 {
        if self.positive[t] {
            1.0
        } else {
            -1.0
        }
    }

    /// Whether αₜ can move in the direction of yₜ (I_up) / against it (I_low).
    #[inline]
    fn in_up(&self, t: usize) -> bool {
        if self.positive[t] {
            self.alpha[t] < self.upper[t]
        } else {
            self.alpha[t] > 0.0
        }
    }

    #[inline]
    fn in_low(&self, t: usize) -> bool {
        if self.positive[t] {
            self.alpha[t] > 0.0
        } else {
            self.alpha[t] < self.upper[t]
        }
    }

    /// Takes `seed`'s α, clipped to this box, with the imbalance of yᵀα
    /// removed from the heavier side in index order, and computes ∇.
    fn seed(&mut self, seed: &BinarySolution) {
        let members = self.dual.members();
        for a in &seed.alpha {
            if let Ok(t) = members.binary_search(&a.index) {
                self.alpha[t] = a.value.clamp(0.0, self.upper[t]);
            }
        }
        let mut balance: f64 = (0..self.alpha.len())
            .map(|t| self.y(t) * self.alpha[t])
            .sum();
        for t in 0..self.alpha.len() {
            if balance == 0.0 {
                break;
            }
            if (balance > 0.0) == self.positive[t] && self.alpha[t] > 0.0 {
                let cut = self.alpha[t].min(balance.abs());
                self.alpha[t] -= cut;
                balance -= self.y(t) * cut;
                if balance.abs() < 1e-12 * self.dual.c() {
                    balance = 0.0;
                }
            }
        }
        let all: Vec<usize> = (0..self.alpha.len()).collect();
        self.rebuild_gradient(&all);
    }

    /// ∇ₜ = Σⱼ Qₜⱼαⱼ − 1 from scratch for the given indices.
    fn rebuild_gradient(&mut self, indices: &[usize]) {
        let support: Vec<usize> = (0..self.alpha.len())
            .filter(|&j| self.alpha[j] > 0.0)
            .collect();
        for &t in indices {
            let mut g = -1.0;
            for &j in &support {
                g += self.kernel.q(t, j) * self.alpha[j];
            }
            self.grad[t] = g;
        }
    }

    /// max −y∇ over I_up (and its index) and max y∇ over I_low, among the
    /// active indices.
    fn extremes(&self) -> (f64, Option<usize>, f64) {
        let (mut gmax, mut arg, mut gmax2) = (f64::NEG_INFINITY, None, f64::NEG_INFINITY);
        for &t in &self.active {
            let yg = self.y(t) * self.grad[t];
            if self.in_up(t) && -yg >= gmax {
                gmax = -yg;
                arg = Some(t);
            }
            if self.in_low(t) && yg >= gmax2 {
                gmax2 = yg;
            }
        }
        (gmax, arg, gmax2)
    }

    /// Iterates until the gap of the whole problem is at most `gap`.
    fn run(&mut self, gap: f64) -> Result<()> {
        let n = self.alpha.len();
        let interval = n.clamp(1, 1000);
        let mut countdown = interval;
        loop {
            if self.shrinking {
                countdown -= 1;
                if countdown == 0 {
                    countdown = interval;
                    self.shrink();
                }
            }
            let (gmax, i, gmax2) = self.extremes();
            let Some(i) = i.filter(|_| gmax + gmax2 >= gap) else {
                if self.active.len() < n {
                    self.unshrink();
                    countdown = interval;
                    continue;
                }
                return Ok(());
            };
            let kernel = &self.kernel;
            let slot_i = self.cache.fetch(i, None, |row| kernel.fill(i, row));
            let mut best: Option<(f64, usize)> = None;
            {
                let row_i = self.cache.row(slot_i);
                for &t in &self.active {
                    if !self.in_low(t) {
                        continue;
                    }
                    let b = gmax + self.y(t) * self.grad[t];
                    if b <= 0.0 {
                        continue;
                    }
                    let k_it = self.y(i) * self.y(t) * row_i[t];
                    let a = (2.0 - 2.0 * k_it).max(TAU);
                    let obj = -b * b / a;
                    if best.is_none_or(|(o, _)| obj <= o) {
                        best = Some((obj, t));
                    }
                }
            }
            let Some((_, j)) = best else {
                return Ok(());
            };
            let kernel = &self.kernel;
            let slot_j = self.cache.fetch(j, Some(slot_i), |row| kernel.fill(j, row));
            self.step(i, j, gmax, slot_i, slot_j);
            self.iterations += 1;
            if self.iterations > self.max_iterations {
                return Err(self.dual.failed(&format!(
                    "no convergence in {} decomposition steps",
                    self.max_iterations
                )));
            }
        }
    }

    /// The closed-form step on {i, j}: α_i += y_i·δ, α_j −= y_j·δ (yᵀα
    /// unchanged), δ = b/a clipped to the room both have in their boxes.
    fn step(&mut self, i: usize, j: usize, gmax: f64, slot_i: usize, slot_j: usize) {
        let b = gmax + self.y(j) * self.grad[j];
        let row_i = self.cache.row(slot_i);
        let k_ij = self.y(i) * self.y(j) * row_i[j];
        let a = (2.0 - 2.0 * k_ij).max(TAU);
        let room_i = if self.positive[i] {
            self.upper[i] - self.alpha[i]
        } else {
            self.alpha[i]
        };
        let room_j = if self.positive[j] {
            self.alpha[j]
        } else {
            self.upper[j] - self.alpha[j]
        };
        let delta = (b / a).min(room_i).min(room_j);
        let (old_i, old_j) = (self.alpha[i], self.alpha[j]);
        let yi = self.y(i);
        let yj = self.y(j);
        // Land exactly on a bound when the step is clipped there.
        self.alpha[i] = if delta == room_i {
            if self.positive[i] {
                self.upper[i]
            } else {
                0.0
            }
        } else {
            old_i + yi * delta
        };
        self.alpha[j] = if delta == room_j {
            if self.positive[j] {
                0.0
            } else {
                self.upper[j]
            }
        } else {
            old_j - yj * delta
        };
        let di = self.alpha[i] - old_i;
        let dj = self.alpha[j] - old_j;
        let row_i = self.cache.row(slot_i);
        let row_j = self.cache.row(slot_j);
        for &t in &self.active {
            self.grad[t] += row_i[t] * di + row_j[t] * dj;
        }
    }

    /// Sets aside active indices at a bound whose −y∇ lies beyond the
    /// extremes of the side they could move to.
    fn shrink(&mut self) {
        let (gmax, _, gmax2) = self.extremes();
        let keep: Vec<usize> = self
            .active
            .iter()
            .copied()
            .filter(|&t| {
                let g = self.grad[t];
                let at_upper = self.alpha[t] >= self.upper[t];
                let at_zero = self.alpha[t] <= 0.0;
                let out = match (self.positive[t], at_upper, at_zero) {
                    (true, true, _) => -g > gmax,
                    (false, true, _) => -g > gmax2,
                    (true, false, true) => g > gmax2,
                    (false, false, true) => g > gmax,
                    _ => false,
                };
                !out
            })
            .collect();
        self.active = keep;
    }

    /// Brings every index back, with its gradient rebuilt.
    fn unshrink(&mut self) {
        let n = self.alpha.len();
        let mut inactive = vec![true; n];
        for &t in &self.active {
            inactive[t] = false;
        }
        let rest: Vec<usize> = (0..n).filter(|&t| inactive[t]).collect();
        self.rebuild_gradient(&rest);
        self.active = (0..n).collect();
    }

    /// The current α and bias as a solution of the dual. b is the mean of
    /// −yₜ∇ₜ over free α, or the middle of the interval the bounded and
    /// zero α allow.
    fn solution(&self) -> BinarySolution {
        let n = self.alpha.len();
        let (mut sum, mut free) = (0.0, 0usize);
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for t in 0..n {
            let yg = self.y(t) * self.grad[t];
            let at_upper = self.alpha[t] >= self.upper[t];
            let at_zero = self.alpha[t] <= 0.0;
            if !at_upper && !at_zero {
                sum += -yg;
                free += 1;
            } else if at_zero == self.positive[t] {
                // y = +1 at zero or y = −1 at the bound: b ≥ −y∇.
                lo = lo.max(-yg);
            } else {
                hi = hi.min(-yg);
            }
        }
        let bias = if free > 0 {
            sum / free as f64
        } else if lo.is_finite() && hi.is_finite() {
            (lo + hi) / 2.0
        } else if lo.is_finite() {
            lo
        } else {
            hi
        };
        let members = self.dual.members();
        self.dual
            .solution((0..n).map(|t| (members[t], self.alpha[t])), bias)
    }
}

/// Qᵢⱼ of one solve: the members' keys and classes and the 51 values of
/// the RBF table.
struct Kernel {
    keys: Vec<u64>,
    positive: Vec<bool>,
    values: [f64; KEY_BITS as usize + 1],
}

impl Kernel {
    #[inline]
    fn q(&self, i: usize, t: usize) -> f64 {
        let k = self.values[(self.keys[i] ^ self.keys[t]).count_ones() as usize];
        if self.positive[i] == self.positive[t] {
            k
        } else {
            -k
        }
    }

    /// Row Qᵢ· into `row`.
    fn fill(&self, i: usize, row: &mut [f64]) {
        let (ki, pi) = (self.keys[i], self.positive[i]);
        for ((r, &kt), &pt) in row.iter_mut().zip(&self.keys).zip(&self.positive) {
            let k = self.values[(ki ^ kt).count_ones() as usize];
            *r = if pi == pt { k } else { -k };
        }
    }
}

/// Kernel rows Qᵢ· of one solve, least recently used out first.
struct RowCache {
    n: usize,
    capacity: usize,
    rows: Vec<Vec<f64>>,
    owner: Vec<usize>,
    stamp: Vec<u64>,
    slot_of: Vec<u32>,
    clock: u64,
}

impl RowCache {
    fn new(n: usize, bytes: usize) -> RowCache {
        let row_bytes = (n * std::mem::size_of::<f64>()).max(1);
        RowCache {
            n,
            capacity: (bytes / row_bytes).clamp(2, n.max(2)),
            rows: Vec::new(),
            owner: Vec::new(),
            stamp: Vec::new(),
            slot_of: vec![u32::MAX; n],
            clock: 0,
        }
    }

    /// The slot holding row `i`, filled by `fill` when it is not cached;
    /// the slot `keep` is not evicted.
    fn fetch(&mut self, i: usize, keep: Option<usize>, fill: impl FnOnce(&mut [f64])) -> usize {
        self.clock += 1;
        let cached = self.slot_of[i];
        if cached != u32::MAX {
            self.stamp[cached as usize] = self.clock;
            return cached as usize;
        }
        let slot = if self.rows.len() < self.capacity {
            self.rows.push(vec![0.0; self.n]);
            self.owner.push(i);
            self.stamp.push(0);
            self.rows.len() - 1
        } else {
            let victim = (0..self.rows.len())
                .filter(|&s| Some(s) != keep)
                .min_by_key(|&s| self.stamp[s])
                .expect("at least two slots");
            self.slot_of[self.owner[victim]] = u32::MAX;
            self.owner[victim] = i;
            victim
        };
        fill(&mut self.rows[slot]);
        self.slot_of[i] = slot as u32;
        self.stamp[slot] = self.clock;
        slot
    }

    fn row(&self, slot: usize) -> &[f64] {
        &self.rows[slot]
    }
}
