//! The decomposition solver of a binary dual: sequential minimal
//! optimisation with second-order working-set selection (Fan, Chen and
//! Lin 2005, the method of LIBSVM), a kernel-row cache bounded in bytes,
//! and shrinking.
//!
//! The problem is `min ½αᵀQα − 1ᵀα, yᵀα = 0, 0 ≤ αₚ ≤ uₚ` over plain
//! arrays ([`Problem`]: each variable's key bits, sign yₚ and bound uₚ, and
//! the kernel by Hamming distance); this module knows nothing of classes,
//! merged points, the optimality check or the polish, which are the
//! dual's ([`super::dual`]). Each step picks the working set {i, j} by the
//! optimality conditions: i the most violating index that can move up
//! (max −yᵢ∇ᵢ over I_up), j among those that can move down the one whose
//! step decreases the objective most (−b²/a, with a = K_ii + K_jj −
//! 2K_ij). The sub-QP in two variables along the line that keeps yᵀα = 0
//! has a closed form: the unconstrained step b/a clipped to the box. That
//! is the same sub-problem clarabel would solve on a working set of two,
//! without the cost of an interior-point solve per step. The gradient
//! ∇ = Qα − 1 is updated from the two kernel rows, which the cache keeps
//! (least recently used first out, within
//! [`DecompositionSettings::cache_bytes`]). Shrinking sets aside indices
//! at a bound that cannot be selected (their −y∇ lies beyond the current
//! extremes); before stopping, their gradients are rebuilt from the
//! support vectors and the whole problem is checked again, so the answer
//! meets the gap on the whole problem.
//!
//! A key design decision is that a solve is resumable ([`Smo::run`] to a
//! gap, then to a smaller one, with [`Smo::answer`] read in between): the
//! caller decides when an answer is good enough (the dual polishes it
//! first at LIBSVM's gap of 10⁻³ and runs the slow tail only when that
//! fails). The gap the settings accept is at most [`MAX_GAP`], so that
//! every margin meets the optimality check the dual holds answers to.

use crate::diag::{Error, Result};
use crate::runtime::KEY_BITS;

/// The loosest gap [`DecompositionSettings`] accept (and their default):
/// at a gap of g every margin is within 2g of its condition, and the
/// dual's optimality check allows `KKT_TOLERANCE` = 2 · this.
pub const MAX_GAP: f64 = 5e-7;

/// The settings of the decomposition solver. Build with
/// [`DecompositionSettings::builder`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DecompositionSettings {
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
    /// Defaults: a gap of [`MAX_GAP`], 256 MiB of kernel rows per solve,
    /// shrinking on.
    pub fn builder() -> DecompositionSettingsBuilder {
        DecompositionSettingsBuilder(DecompositionSettings {
            tolerance: MAX_GAP,
            cache_bytes: 256 << 20,
            shrinking: true,
        })
    }

    /// The gap at which a solve stops.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    pub fn cache_bytes(&self) -> usize {
        self.cache_bytes
    }
}

impl DecompositionSettingsBuilder {
    /// The gap max(−y∇ over I_up) − min(−y∇ over I_low) at which the
    /// iteration stops; default [`MAX_GAP`] (5e-7), so every margin is
    /// within the dual's optimality tolerance of its condition.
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

    /// Checks 0 < tolerance ≤ [`MAX_GAP`] (a looser answer would fail the
    /// optimality check every answer is held to).
    pub fn build(self) -> Result<DecompositionSettings> {
        let s = self.0;
        if !(s.tolerance > 0.0 && s.tolerance <= MAX_GAP) {
            return Err(Error::usage(format!(
                "the decomposition needs 0 < tolerance <= {MAX_GAP}, not {}",
                s.tolerance
            )));
        }
        Ok(s)
    }
}

/// a = K_ii + K_jj − 2K_ij is replaced by this when it is not positive
/// (two copies of one window with opposite labels).
const TAU: f64 = 1e-12;

/// One box-constrained dual for the decomposition, variable by variable.
pub(crate) struct Problem {
    /// The window key bits of each variable.
    pub keys: Vec<u64>,
    /// yₚ, +1 or −1.
    pub y: Vec<f64>,
    /// The upper bound uₚ of αₚ.
    pub upper: Vec<f64>,
    /// K at each Hamming distance 0..=50.
    pub kernel: [f64; KEY_BITS as usize + 1],
    /// The scale of the bounds (C), for the balance of a seed.
    pub c: f64,
}

/// The decomposition did not reach its gap within its step budget.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct NoConvergence {
    pub steps: u64,
}

/// The state of one decomposition solve. Variables are kept by position:
/// the active ones (not shrunk) first, so every pass runs over one
/// contiguous prefix; `local[p]` is the variable a position holds.
pub(crate) struct Smo {
    values: [f64; KEY_BITS as usize + 1],
    local: Vec<usize>,
    keys: Vec<u64>,
    y: Vec<f64>,
    upper: Vec<f64>,
    alpha: Vec<f64>,
    grad: Vec<f64>,
    /// Whether αₚ can move along yₚ (I_up) and against it (I_low).
    up: Vec<bool>,
    low: Vec<bool>,
    active: usize,
    cache: RowCache,
    shrinking: bool,
    iterations: u64,
    max_iterations: u64,
}

/// The extremes of one pass: max −y∇ over I_up and where, max y∇ over I_low.
#[derive(Clone, Copy)]
struct Extremes {
    gmax: f64,
    arg: Option<usize>,
    gmax2: f64,
}

impl Extremes {
    const NONE: Extremes = Extremes {
        gmax: f64::NEG_INFINITY,
        arg: None,
        gmax2: f64::NEG_INFINITY,
    };

    #[inline]
    fn see(&mut self, p: usize, yg: f64, up: bool, low: bool) {
        if up && -yg >= self.gmax {
            self.gmax = -yg;
            self.arg = Some(p);
        }
        if low && yg >= self.gmax2 {
            self.gmax2 = yg;
        }
    }

    fn gap(&self) -> f64 {
        self.gmax + self.gmax2
    }
}

impl Smo {
    /// A solve of `problem` from `seed`'s α (by variable; clipped to the
    /// box and rebalanced so yᵀα = 0) or from α = 0.
    pub(crate) fn new(
        problem: Problem,
        seed: Option<Vec<f64>>,
        settings: &DecompositionSettings,
    ) -> Self {
        let Problem {
            keys,
            y,
            upper,
            kernel,
            c,
        } = problem;
        let n = keys.len();
        let mut smo = Smo {
            values: kernel,
            local: (0..n).collect(),
            keys,
            y,
            upper,
            alpha: vec![0.0; n],
            grad: vec![-1.0; n],
            up: vec![false; n],
            low: vec![false; n],
            active: n,
            cache: RowCache::new(n, settings.cache_bytes),
            shrinking: settings.shrinking,
            iterations: 0,
            max_iterations: (100 * n as u64).max(10_000_000),
        };
        if let Some(seed) = seed {
            smo.seed(seed, c);
        }
        for p in 0..n {
            smo.mark(p);
        }
        smo
    }

    #[inline]
    fn mark(&mut self, p: usize) {
        let (a, u) = (self.alpha[p], self.upper[p]);
        if self.y[p] > 0.0 {
            self.up[p] = a < u;
            self.low[p] = a > 0.0;
        } else {
            self.up[p] = a > 0.0;
            self.low[p] = a < u;
        }
    }


    /// Takes `seed`'s α, clipped to this box, with the imbalance of yᵀα
    /// removed from the heavier side in index order (until it is below
    /// 10⁻¹²·`c`), and computes ∇.
    fn seed(&mut self, seed: Vec<f64>, c: f64) {
        let n = self.alpha.len();
        for (t, a) in seed.into_iter().enumerate() {
            self.alpha[t] = a.clamp(0.0, self.upper[t]);
        }
        let mut balance: f64 = (0..n).map(|t| self.y[t] * self.alpha[t]).sum();
        for t in 0..n {
            if balance.abs() <= 1e-12 * c {
                break;
            }
            if (balance > 0.0) == (self.y[t] > 0.0) && self.alpha[t] > 0.0 {
                let cut = self.alpha[t].min(balance.abs());
                self.alpha[t] -= cut;
                balance -= self.y[t] * cut;
            }
        }
        self.rebuild_gradient(0);
    }

    /// ∇ₚ = Σₜ Qₚₜαₜ − 1 from scratch for the positions from `from` on.
    fn rebuild_gradient(&mut self, from: usize) {
        let n = self.alpha.len();
        // Each support term as (key, yₜ, αₜ), read from one array:
        // Qₚₜαₜ = yₚ·yₜ·K(p, t)·αₜ, multiplied in that order.
        let support: Vec<(u64, f64, f64)> = (0..n)
            .filter(|&t| self.alpha[t] > 0.0)
            .map(|t| (self.keys[t], self.y[t], self.alpha[t]))
            .collect();
        for p in from..n {
            let (kp, yp) = (self.keys[p], self.y[p]);
            let mut g = -1.0;
            for &(kt, yt, at) in &support {
                g += yp * yt * self.values[(kp ^ kt).count_ones() as usize] * at;
            }
            self.grad[p] = g;
        }
    }

    fn extremes(&self) -> Extremes {
        let mut e = Extremes::NONE;
        for p in 0..self.active {
            e.see(p, self.y[p] * self.grad[p], self.up[p], self.low[p]);
        }
        e
    }

    /// Row Qₚ· over the active positions into `row`.
    fn fill(
        values: &[f64; KEY_BITS as usize + 1],
        keys: &[u64],
        y: &[f64],
        p: usize,
        row: &mut Vec<f64>,
    ) {
        let (kp, yp) = (keys[p], y[p]);
        row.clear();
        row.extend(
            keys.iter()
                .zip(y)
                .map(|(&kt, &yt)| yp * yt * values[(kp ^ kt).count_ones() as usize]),
        );
    }

    /// Iterates until the gap of the whole problem is at most `gap`.
    pub(crate) fn run(&mut self, gap: f64) -> std::result::Result<(), NoConvergence> {
        let n = self.alpha.len();
        let interval = n.clamp(1, 1000);
        let mut countdown = interval;
        let mut unshrunk_near_the_end = false;
        let mut e = self.extremes();
        loop {
            if self.shrinking {
                countdown -= 1;
                if countdown == 0 {
                    countdown = interval;
                    if !unshrunk_near_the_end && e.gap() <= 10.0 * gap {
                        // Near the end, check once that nothing was set
                        // aside too early.
                        unshrunk_near_the_end = true;
                        self.unshrink();
                    }
                    self.shrink(e);
                    e = self.extremes();
                }
            }
            let Some(i) = e.arg.filter(|_| e.gap() >= gap) else {
                if self.active < n {
                    self.unshrink();
                    countdown = interval;
                    e = self.extremes();
                    continue;
                }
                return Ok(());
            };
            let m = self.active;
            let slot_i = {
                let (values, keys, y) = (&self.values, &self.keys[..m], &self.y[..m]);
                self.cache.fetch(self.local[i], None, |row| {
                    Self::fill(values, keys, y, i, row)
                })
            };
            // j: the I_low index whose step decreases the objective most,
            // max b²/a over b = gmax + yₚ∇ₚ > 0.
            let (mut best, mut j) = (0.0f64, usize::MAX);
            {
                let row_i = &self.cache.row(slot_i)[..m];
                let yi = self.y[i];
                for (p, &q_ip) in row_i.iter().enumerate() {
                    let b = e.gmax + self.y[p] * self.grad[p];
                    if !self.low[p] || b <= 0.0 {
                        continue;
                    }
                    let a = (2.0 - 2.0 * yi * self.y[p] * q_ip).max(TAU);
                    let gain = b * b / a;
                    if gain >= best {
                        best = gain;
                        j = p;
                    }
                }
            }
            if j == usize::MAX {
                return Ok(());
            }
            let slot_j = {
                let (values, keys, y) = (&self.values, &self.keys[..m], &self.y[..m]);
                self.cache.fetch(self.local[j], Some(slot_i), |row| {
                    Self::fill(values, keys, y, j, row)
                })
            };
            e = self.step(i, j, e.gmax, slot_i, slot_j);
            self.iterations += 1;
            if self.iterations > self.max_iterations {
                return Err(NoConvergence {
                    steps: self.max_iterations,
                });
            }
        }
    }

    /// The closed-form step on {i, j}: α_i += y_i·δ, α_j −= y_j·δ (yᵀα
    /// unchanged), δ = b/a clipped to the room both have in their boxes;
    /// the gradient update pass also finds the next extremes.
    fn step(&mut self, i: usize, j: usize, gmax: f64, slot_i: usize, slot_j: usize) -> Extremes {
        let b = gmax + self.y[j] * self.grad[j];
        let k_ij = self.y[i] * self.y[j] * self.cache.row(slot_i)[j];
        let a = (2.0 - 2.0 * k_ij).max(TAU);
        let room_i = if self.y[i] > 0.0 {
            self.upper[i] - self.alpha[i]
        } else {
            self.alpha[i]
        };
        let room_j = if self.y[j] > 0.0 {
            self.alpha[j]
        } else {
            self.upper[j] - self.alpha[j]
        };
        let delta = (b / a).min(room_i).min(room_j);
        let (old_i, old_j) = (self.alpha[i], self.alpha[j]);
        // Land exactly on a bound when the step is clipped there.
        self.alpha[i] = if delta == room_i {
            if self.y[i] > 0.0 {
                self.upper[i]
            } else {
                0.0
            }
        } else {
            old_i + self.y[i] * delta
        };
        self.alpha[j] = if delta == room_j {
            if self.y[j] > 0.0 {
                0.0
            } else {
                self.upper[j]
            }
        } else {
            old_j - self.y[j] * delta
        };
        self.mark(i);
        self.mark(j);
        let di = self.alpha[i] - old_i;
        let dj = self.alpha[j] - old_j;
        let m = self.active;
        let row_i = &self.cache.row(slot_i)[..m];
        let row_j = &self.cache.row(slot_j)[..m];
        let mut e = Extremes::NONE;
        for p in 0..m {
            let g = self.grad[p] + row_i[p] * di + row_j[p] * dj;
            self.grad[p] = g;
            e.see(p, self.y[p] * g, self.up[p], self.low[p]);
        }
        e
    }

    /// Sets aside active positions at a bound whose −y∇ lies beyond the
    /// extremes of the side they could move to, moving the rest to the
    /// front (in order) and the cached rows with them.
    fn shrink(&mut self, e: Extremes) {
        let m = self.active;
        let out = |p: usize| {
            let g = self.grad[p];
            let at_upper = self.alpha[p] >= self.upper[p];
            let at_zero = self.alpha[p] <= 0.0;
            match (self.y[p] > 0.0, at_upper, at_zero) {
                (true, true, _) => -g > e.gmax,
                (false, true, _) => -g > e.gmax2,
                (true, false, true) => g > e.gmax2,
                (false, false, true) => g > e.gmax,
                _ => false,
            }
        };
        let kept: Vec<usize> = (0..m).filter(|&p| !out(p)).collect();
        if kept.len() == m {
            return;
        }
        let mut order = kept.clone();
        order.extend((0..m).filter(|&p| out(p)));
        order.extend(m..self.alpha.len());
        self.permute(&order);
        self.active = kept.len();
        self.cache.compact(&kept);
    }

    /// Reorders every per-position array: new position k holds old
    /// position `order[k]`.
    fn permute(&mut self, order: &[usize]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            *v = order.iter().map(|&p| v[p]).collect();
        }
        apply(&mut self.local, order);
        apply(&mut self.keys, order);
        apply(&mut self.y, order);
        apply(&mut self.upper, order);
        apply(&mut self.alpha, order);
        apply(&mut self.grad, order);
        apply(&mut self.up, order);
        apply(&mut self.low, order);
    }

    /// Brings every position back, with its gradient rebuilt; cached rows
    /// cover the active prefix only, so they go.
    fn unshrink(&mut self) {
        if self.active == self.alpha.len() {
            return;
        }
        self.rebuild_gradient(self.active);
        self.active = self.alpha.len();
        self.cache.clear();
    }

    /// The current α (by variable) and bias. b is the mean of −yₜ∇ₜ over
    /// free α, or the middle of the interval the bounded and zero α allow.
    pub(crate) fn answer(&self) -> (Vec<f64>, f64) {
        let n = self.alpha.len();
        let (mut sum, mut free) = (0.0, 0usize);
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for p in 0..n {
            let yg = self.y[p] * self.grad[p];
            let at_upper = self.alpha[p] >= self.upper[p];
            let at_zero = self.alpha[p] <= 0.0;
            if !at_upper && !at_zero {
                sum += -yg;
                free += 1;
            } else if at_zero == (self.y[p] > 0.0) {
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
        let mut alpha = vec![0.0; n];
        for p in 0..n {
            alpha[self.local[p]] = self.alpha[p];
        }
        (alpha, bias)
    }
}

/// Kernel rows Qₚ· of one solve over the active positions, keyed by
/// member, least recently used out first.
struct RowCache {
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
            capacity: (bytes / row_bytes).clamp(2, n.max(2)),
            rows: Vec::new(),
            owner: Vec::new(),
            stamp: Vec::new(),
            slot_of: vec![u32::MAX; n],
            clock: 0,
        }
    }

    /// The slot holding the row of member `id`, filled by `fill` when it is
    /// not cached; the slot `keep` is not evicted.
    fn fetch(&mut self, id: usize, keep: Option<usize>, fill: impl FnOnce(&mut Vec<f64>)) -> usize {
        self.clock += 1;
        let cached = self.slot_of[id];
        if cached != u32::MAX {
            self.stamp[cached as usize] = self.clock;
            return cached as usize;
        }
        let slot = if self.rows.len() < self.capacity {
            self.rows.push(Vec::new());
            self.owner.push(id);
            self.stamp.push(0);
            self.rows.len() - 1
        } else {
            let victim = (0..self.rows.len())
                .filter(|&s| Some(s) != keep)
                .min_by_key(|&s| self.stamp[s])
                .expect("at least two slots");
            self.slot_of[self.owner[victim]] = u32::MAX;
            self.owner[victim] = id;
            victim
        };
        fill(&mut self.rows[slot]);
        self.slot_of[id] = slot as u32;
        self.stamp[slot] = self.clock;
        slot
    }

    fn row(&self, slot: usize) -> &[f64] {
        &self.rows[slot]
    }

    /// Keeps in every row the entries of the old positions `kept`
    /// (ascending), in that order.
    fn compact(&mut self, kept: &[usize]) {
        for row in &mut self.rows {
            for (k, &p) in kept.iter().enumerate() {
                row[k] = row[p];
            }
            row.truncate(kept.len());
        }
    }

    fn clear(&mut self) {
        for &id in &self.owner {
            self.slot_of[id] = u32::MAX;
        }
        self.rows.clear();
        self.owner.clear();
        self.stamp.clear();
    }
}
