//! Expansion: from one on-set window to prime cubes that avoid the off-set.
//!
//! A key design decision is to see a cube around a seed window `m` as the
//! set of bits it keeps, and the off-set as *difference sets* `d = m ^ q`: the
//! cube with mask `M` avoids the off window `q` exactly when `M` meets `d`. A
//! valid cube is then a hitting set of the differences, and a prime one a
//! minimal hitting set. The differences are reduced once per seed (a bit that
//! alone separates `m` from some `q` is mandatory, and a difference that
//! contains another is implied by it), which makes every later validity
//! check a short scan.

use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64;

use crate::cube::{Cube, FREE_BITS};
use crate::runtime::{CENTRE, SIDE};

/// The reduced off-set differences around one seed.
pub(crate) struct Blocking {
    /// Bits every valid cube around the seed must keep.
    pub must: u64,
    /// Differences not already met by `must`, none containing another.
    pub rest: Vec<u64>,
}

impl Blocking {
    /// Reduces the differences of `seed` to every window of `off`.
    pub fn new(seed: u64, off: &[u64]) -> Blocking {
        let mut must = 0;
        for &q in off {
            let d = (seed ^ q) & FREE_BITS;
            if d != 0 && d & (d - 1) == 0 {
                must |= d;
            }
        }
        // The differences `must` does not meet, smallest first by a counting
        // sort on their size: a difference can only contain one of at most
        // its own size, so one pass in this order keeps exactly the minimal
        // ones (a duplicate contains the copy kept before it).
        let mut by_size = [0usize; FREE_BITS.count_ones() as usize + 2];
        let mut diffs: Vec<(u8, u64)> = Vec::with_capacity(off.len());
        for &q in off {
            let d = (seed ^ q) & FREE_BITS;
            if d & must == 0 {
                let n = d.count_ones() as u8;
                by_size[n as usize + 1] += 1;
                diffs.push((n, d));
            }
        }
        for i in 1..by_size.len() {
            by_size[i] += by_size[i - 1];
        }
        let mut sorted = vec![0u64; diffs.len()];
        for &(n, d) in &diffs {
            let slot = &mut by_size[n as usize];
            sorted[*slot] = d;
            *slot += 1;
        }
        let mut rest: Vec<u64> = Vec::new();
        for d in sorted {
            if !rest.iter().any(|&r| r & !d == 0) {
                rest.push(d);
            }
        }
        rest.sort_unstable_by_key(|d| (d.count_ones(), *d));
        Blocking { must, rest }
    }

    /// Whether the cube around the seed that keeps the bits `mask` avoids
    /// the whole off-set.
    #[inline]
    pub fn valid(&self, mask: u64) -> bool {
        mask & self.must == self.must && self.rest.iter().all(|d| d & mask != 0)
    }
}

/// The key bits of the eight cells around the centre.
const NEAR_BITS: u64 = {
    let mut bits = 0u64;
    let mut k = 0;
    while k < SIDE * SIDE {
        let (c, r) = ((k / SIDE) as i64 - 2, (k % SIDE) as i64 - 2);
        if k != CENTRE && c.abs() <= 1 && r.abs() <= 1 {
            bits |= 3 << (2 * k);
        }
        k += 1;
    }
    bits
};

/// An off-set grouped by the eight cells around the centre, built once per
/// problem so that each seed's [`Blocking`] can pass over a whole group at
/// once: every difference of a group contains the group's difference on
/// those cells, so a group whose near difference meets `must` or contains
/// a kept difference holds nothing new.
pub(crate) struct OffGroups {
    /// The off windows, sorted by their near cells, then by key.
    windows: Vec<u64>,
    /// Each group's near bits and the range of `windows` it holds.
    groups: Vec<(u64, std::ops::Range<usize>)>,
}

impl OffGroups {
    pub fn new(off: &[u64]) -> OffGroups {
        let mut windows = off.to_vec();
        windows.sort_unstable_by_key(|&q| (q & NEAR_BITS, q));
        let mut groups: Vec<(u64, std::ops::Range<usize>)> = Vec::new();
        for (i, &q) in windows.iter().enumerate() {
            match groups.last_mut() {
                Some((near, range)) if *near == q & NEAR_BITS => range.end = i + 1,
                _ => groups.push((q & NEAR_BITS, i..i + 1)),
            }
        }
        OffGroups { windows, groups }
    }
}

impl Blocking {
    /// The same reduction as [`Blocking::new`] over a grouped off-set
    /// (the kept set does not depend on the order the off-set is read in).
    pub fn grouped(seed: u64, off: &OffGroups) -> Blocking {
        let windows = |range: &std::ops::Range<usize>| off.windows[range.clone()].iter();
        // A single-bit difference lies in a group whose near difference
        // has at most one bit.
        let mut must = 0;
        let mut by_size: Vec<(u32, usize)> = Vec::with_capacity(off.groups.len());
        for (g, (near, range)) in off.groups.iter().enumerate() {
            let n = ((seed ^ near) & NEAR_BITS).count_ones();
            if n <= 1 {
                for &q in windows(range) {
                    let d = (seed ^ q) & FREE_BITS;
                    if d != 0 && d & (d - 1) == 0 {
                        must |= d;
                    }
                }
            }
            by_size.push((n, g));
        }
        // Groups nearest first, so that small differences are kept early
        // and whole groups are passed over; within a group, the minimal
        // differences kept as an antichain (one that a new difference
        // contains leaves).
        by_size.sort_unstable();
        let mut rest: Vec<u64> = Vec::new();
        for &(_, g) in &by_size {
            let (near, range) = &off.groups[g];
            let near_diff = (seed ^ near) & NEAR_BITS;
            if near_diff & must != 0 || rest.iter().any(|&r| r & !near_diff == 0) {
                continue;
            }
            for &q in windows(range) {
                let d = (seed ^ q) & FREE_BITS;
                if d & must != 0 || rest.iter().any(|&r| r & !d == 0) {
                    continue;
                }
                rest.retain(|&r| d & !r != 0);
                rest.push(d);
            }
        }
        rest.sort_unstable_by_key(|d| (d.count_ones(), *d));
        Blocking { must, rest }
    }
}

/// Cells from the window's rim inwards (then by index): literals are
/// dropped in this order, so rules keep the cells closest to the mover.
const RIM_FIRST_CELLS: [usize; SIDE * SIDE - 1] = rim_first_cells();

const fn rim_first_cells() -> [usize; SIDE * SIDE - 1] {
    // Ring (Chebyshev distance to the centre), then Manhattan distance,
    // both descending, then index ascending: a const insertion sort.
    const fn rank(k: usize) -> i64 {
        let c = (k / SIDE) as i64 - 2;
        let r = (k % SIDE) as i64 - 2;
        let (c, r) = (c.abs(), r.abs());
        let ring = if c > r { c } else { r };
        -(ring * 10 + c + r) * 100 + k as i64
    }
    let mut cells = [0usize; SIDE * SIDE - 1];
    let mut n = 0;
    let mut k = 0;
    while k < SIDE * SIDE {
        if k != CENTRE {
            let mut i = n;
            while i > 0 && rank(cells[i - 1]) > rank(k) {
                cells[i] = cells[i - 1];
                i -= 1;
            }
            cells[i] = k;
            n += 1;
        }
        k += 1;
    }
    cells
}

/// Makes `mask` prime: drops whole cells, then single bits, while the cube
/// stays valid.
pub(crate) fn make_prime(blocking: &Blocking, mut mask: u64) -> u64 {
    let cells = &RIM_FIRST_CELLS;
    for &k in cells {
        let bits = 3u64 << (2 * k);
        if mask & bits != 0 && blocking.valid(mask & !bits) {
            mask &= !bits;
        }
    }
    for &k in cells {
        for bit in [1u64 << (2 * k), 2u64 << (2 * k)] {
            if mask & bit != 0 && blocking.valid(mask & !bit) {
                mask &= !bit;
            }
        }
    }
    mask
}

/// Primes around `seed`: for each visiting order of the on-set, grow the
/// cube by merging every on window whose supercube stays valid, then make
/// it prime. Order 0 visits the on-set by distance to the seed (then by
/// window); the others are seeded shuffles of that order. `on` must be
/// sorted.
pub(crate) fn primes(
    seed: u64,
    on: &[u64],
    off: &OffGroups,
    orders: usize,
    rng_seed: u64,
) -> Vec<Cube> {
    let blocking = Blocking::grouped(seed, off);
    // Each on window as its difference to the seed, flagged when the two
    // alone span a valid cube: a window that does not can never be merged
    // (a cube only shrinks its mask, and validity is lost, never regained,
    // as the mask shrinks), so the merge loops skip it at a glance.
    let diffs: Vec<(u8, u64)> = on
        .iter()
        .filter(|&&p| p != seed)
        .map(|&p| {
            let e = p ^ seed;
            let flag = if blocking.valid(FREE_BITS & !e) {
                MERGEABLE
            } else {
                0
            };
            (((e & FREE_BITS).count_ones()) as u8, e | flag)
        })
        .collect();
    // By distance, a stable counting sort over the sorted on-set.
    let mut by_size = [0usize; FREE_BITS.count_ones() as usize + 2];
    for &(n, _) in &diffs {
        by_size[n as usize + 1] += 1;
    }
    for i in 1..by_size.len() {
        by_size[i] += by_size[i - 1];
    }
    let mut by_distance = vec![0u64; diffs.len()];
    for &(n, e) in &diffs {
        let slot = &mut by_size[n as usize];
        by_distance[*slot] = e;
        *slot += 1;
    }
    let mut rng = Pcg64::seed_from_u64(rng_seed ^ seed);
    let mut out = Vec::with_capacity(orders.max(1));
    let mut visit = by_distance.clone();
    for order in 0..orders.max(1) {
        if order > 0 {
            visit.copy_from_slice(&by_distance);
            shuffle(&mut visit, &mut rng);
        }
        let mut mask = FREE_BITS;
        for &e in &visit {
            if e & MERGEABLE != 0 {
                let merged = mask & !e;
                if merged != mask && blocking.valid(merged) {
                    mask = merged;
                }
            }
        }
        out.push(Cube::new(make_prime(&blocking, mask), seed));
    }
    out.sort();
    out.dedup();
    out
}

/// The flag [`primes`] sets on a difference whose window can be merged
/// into the seed's cube at all (above every key bit).
const MERGEABLE: u64 = 1 << 63;

/// The cube with the fewest constrained cells (then literals) that contains
/// every window of `points` and avoids `off`, found greedily; `fallback` (a
/// valid cube containing `points`) when the greedy one is not better.
pub(crate) fn fewest_cells(points: &[u64], off: &[u64], fallback: Cube) -> Cube {
    let Some(&first) = points.first() else {
        return fallback;
    };
    let allowed = points
        .iter()
        .fold(FREE_BITS, |m, &p| m & !(p ^ first) & FREE_BITS);
    let blocking = Blocking::new(first, off);
    if blocking.must & !allowed != 0 {
        return fallback;
    }
    let mut remaining: Vec<u64> = blocking
        .rest
        .iter()
        .map(|d| d & allowed)
        .filter(|&d| d & blocking.must == 0)
        .collect();
    if remaining.contains(&0) {
        return fallback;
    }
    let mut mask = blocking.must;
    let cells = &RIM_FIRST_CELLS;
    while !remaining.is_empty() {
        // The cell (its allowed bits) that meets the most differences; ties
        // go to the cell nearest the centre.
        let best = cells
            .iter()
            .rev()
            .map(|&k| 3u64 << (2 * k) & allowed)
            .filter(|&bits| bits != 0)
            .max_by_key(|&bits| remaining.iter().filter(|&&d| d & bits != 0).count());
        let Some(bits) = best else {
            return fallback;
        };
        mask |= bits;
        remaining.retain(|d| d & bits == 0);
    }
    let mask = make_prime(&blocking, mask);
    let cube = Cube::new(mask, first);
    if (cube.cells(), cube.literals()) < (fallback.cells(), fallback.literals()) {
        cube
    } else {
        fallback
    }
}

/// Improves a cover of `on` by emptying cubes: a cube whose own windows
/// (those no other cube holds) can each be taken in by growing another cube
/// to its supercube with the window, without touching the off-set, is
/// dropped. Repeats until no cube can go. The cover stays valid throughout.
pub(crate) fn absorb(mut cubes: Vec<Cube>, on: &[u64], off: &[u64]) -> Vec<Cube> {
    let avoids = |c: Cube| off.iter().all(|&q| !c.contains(q));
    loop {
        let mut improved = false;
        let mut i = 0;
        while i < cubes.len() {
            let own: Vec<u64> = on
                .iter()
                .copied()
                .filter(|&p| {
                    cubes[i].contains(p)
                        && cubes
                            .iter()
                            .enumerate()
                            .all(|(j, c)| j == i || !c.contains(p))
                })
                .collect();
            let mut trial = cubes.clone();
            let victim = trial.remove(i);
            let mut ok = true;
            for &p in &own {
                if trial.iter().any(|c| c.contains(p)) {
                    continue;
                }
                // The other cube that needs to grow least.
                let grown = trial
                    .iter()
                    .enumerate()
                    .map(|(j, c)| (j, c.supercube(p)))
                    .filter(|&(_, g)| avoids(g))
                    .max_by_key(|&(j, g)| (g.literals(), std::cmp::Reverse(j)));
                match grown {
                    Some((j, g)) => trial[j] = g,
                    None => {
                        ok = false;
                        break;
                    }
                }
            }
            if ok {
                debug_assert!(on
                    .iter()
                    .all(|&p| !victim.contains(p) || trial.iter().any(|c| c.contains(p))));
                cubes = trial;
                improved = true;
            } else {
                i += 1;
            }
        }
        if !improved {
            return cubes;
        }
    }
}

/// Fisher–Yates with the portable generator, so orders are the same on
/// every platform.
fn shuffle(v: &mut [u64], rng: &mut Pcg64) {
    for i in (1..v.len()).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        v.swap(i, j);
    }
}

/// The robot bit of the cell at offset `(dx, dy)`, for readers of masks in
/// tests.
#[cfg(test)]
pub(crate) fn bit_of(dx: i32, dy: i32) -> u64 {
    let k = crate::runtime::WindowKey::offset_index(dx, dy).expect("in the window");
    1u64 << (2 * k)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::{Cell, WindowKey};
    use proptest::prelude::*;

    /// The reduction as first written (sort every difference, then filter):
    /// the reference the counting-sort pass must agree with.
    fn blocking_by_sorting(seed: u64, off: &[u64]) -> Blocking {
        let mut diffs: Vec<u64> = off.iter().map(|&q| (seed ^ q) & FREE_BITS).collect();
        let must = diffs
            .iter()
            .filter(|d| d.count_ones() == 1)
            .fold(0, |m, d| m | d);
        diffs.retain(|d| d & must == 0);
        diffs.sort_unstable_by_key(|d| (d.count_ones(), *d));
        diffs.dedup();
        let mut rest: Vec<u64> = Vec::new();
        for d in diffs {
            if !rest.iter().any(|&r| r & !d == 0) {
                rest.push(d);
            }
        }
        Blocking { must, rest }
    }

    /// Windows that differ from a base in a few random bits, so that
    /// differences contain one another often.
    fn near_windows() -> impl Strategy<Value = (u64, Vec<u64>)> {
        let flips = proptest::collection::vec(0u32..48, 0..6);
        (any::<u64>(), proptest::collection::vec(flips, 0..40)).prop_map(|(base, offs)| {
            let base = base & FREE_BITS;
            // Free bit b of 48: the centre's two bits (24, 25) are skipped.
            let bit = |b: u32| 1u64 << if b < 24 { b } else { b + 2 };
            let off = offs
                .iter()
                .map(|f| f.iter().fold(base, |w, &b| w ^ bit(b)))
                .collect();
            (base, off)
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        #[test]
        fn the_counting_pass_keeps_the_minimal_differences((seed, off) in near_windows()) {
            let fast = Blocking::new(seed, &off);
            let grouped = Blocking::grouped(seed, &OffGroups::new(&off));
            let reference = blocking_by_sorting(seed, &off);
            prop_assert_eq!(fast.must, reference.must);
            prop_assert_eq!(&fast.rest, &reference.rest);
            prop_assert_eq!(grouped.must, reference.must);
            prop_assert_eq!(grouped.rest, reference.rest);
        }
    }

    #[test]
    fn cells_are_dropped_from_the_rim_inwards() {
        let mut cells: Vec<usize> = (0..SIDE * SIDE).filter(|&k| k != CENTRE).collect();
        let ring = |k: usize| {
            let (c, r) = ((k / SIDE) as i32 - 2, (k % SIDE) as i32 - 2);
            c.abs().max(r.abs()) * 10 + c.abs() + r.abs()
        };
        cells.sort_by_key(|&k| (std::cmp::Reverse(ring(k)), k));
        assert_eq!(RIM_FIRST_CELLS.to_vec(), cells);
    }

    #[test]
    fn primes_avoid_the_off_set_and_cannot_grow() {
        let e = WindowKey::offset_index(1, 0).unwrap();
        let n = WindowKey::offset_index(0, 1).unwrap();
        let base = WindowKey::LONE;
        // On: east empty; off: east a module. North varies in both.
        let on = [
            base.bits(),
            base.with_cell(n, Cell::Module).bits(),
            base.with_cell(n, Cell::Obstacle).bits(),
        ];
        let off = [
            base.with_cell(e, Cell::Module).bits(),
            base.with_cell(e, Cell::Module)
                .with_cell(n, Cell::Module)
                .bits(),
        ];
        let cubes = primes(on[0], &on, &OffGroups::new(&off), 3, 7);
        assert_eq!(cubes.len(), 1);
        let cube = cubes[0];
        assert_eq!(
            cube.mask(),
            bit_of(1, 0),
            "only `east is not a module` is needed"
        );
        assert!(on.iter().all(|&p| cube.contains(p)));
        assert!(off.iter().all(|&q| !cube.contains(q)));
        let b = Blocking::new(on[0], &off);
        assert_eq!(b.must, bit_of(1, 0));
        assert!(
            b.rest.is_empty(),
            "the second difference contains the first"
        );
    }
}
