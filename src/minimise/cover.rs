//! Choosing the fewest cubes that cover an on-set: a set-cover problem.
//!
//! A key design decision is to solve it exactly when the instance is small
//! enough (branch and bound after removing dominated candidates, with a node
//! budget), and to fall back to greedy with redundancy removal, reporting
//! which of the two answered. The greedy answer is also the bound the
//! search starts from, so the search never returns anything worse.

/// A set of on-set indices, one bit per index.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct Bits(Vec<u64>);

impl Bits {
    pub fn empty(n: usize) -> Bits {
        Bits(vec![0; n.div_ceil(64)])
    }
    pub fn full(n: usize) -> Bits {
        let mut b = Bits::empty(n);
        for i in 0..n {
            b.insert(i);
        }
        b
    }
    pub fn insert(&mut self, i: usize) {
        self.0[i / 64] |= 1 << (i % 64);
    }
    pub fn contains(&self, i: usize) -> bool {
        self.0[i / 64] & (1 << (i % 64)) != 0
    }
    pub fn len(&self) -> usize {
        self.0.iter().map(|w| w.count_ones() as usize).sum()
    }
    pub fn is_empty(&self) -> bool {
        self.0.iter().all(|&w| w == 0)
    }
    pub fn and_count(&self, other: &Bits) -> usize {
        self.0
            .iter()
            .zip(&other.0)
            .map(|(a, b)| (a & b).count_ones() as usize)
            .sum()
    }
    pub fn is_subset(&self, other: &Bits) -> bool {
        self.0.iter().zip(&other.0).all(|(a, b)| a & !b == 0)
    }
    pub fn remove_all(&mut self, other: &Bits) {
        for (a, b) in self.0.iter_mut().zip(&other.0) {
            *a &= !b;
        }
    }
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.0.iter().enumerate().flat_map(|(i, &w)| {
            let mut rest = w;
            std::iter::from_fn(move || {
                (rest != 0).then(|| {
                    let b = rest.trailing_zeros() as usize;
                    rest &= rest - 1;
                    i * 64 + b
                })
            })
        })
    }
}

/// The answer of [`solve`]: indices of the chosen candidates, in the order
/// they were chosen, and whether the search proved the count minimum.
pub(crate) struct Chosen {
    pub picks: Vec<usize>,
    pub exact: bool,
}

/// Covers all `n` elements with the fewest of `sets`. `cost` breaks ties
/// between candidates covering the same (fewer constrained cells first).
/// Every element must be covered by some set.
pub(crate) fn solve(n: usize, sets: &[Bits], cost: &[u32], node_limit: u64) -> Chosen {
    let greedy = greedy(n, sets, cost);
    // Keep only undominated candidates: a set inside another is never needed
    // (ties: the cheaper, then the lower index, survives).
    let mut alive: Vec<usize> = (0..sets.len()).collect();
    alive.sort_by_key(|&i| (std::cmp::Reverse(sets[i].len()), cost[i], i));
    let mut kept: Vec<usize> = Vec::new();
    for i in alive {
        if !kept.iter().any(|&j| sets[i].is_subset(&sets[j])) {
            kept.push(i);
        }
    }
    // The element to branch on is the uncovered one with the fewest
    // candidates. A candidate holding an uncovered element always gains,
    // so those candidates (and their number) do not change during the
    // search: list them once per element, and rank the elements fewest
    // candidates first, then by index.
    let mut holders: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, &c) in kept.iter().enumerate() {
        for e in sets[c].iter() {
            holders[e].push(i);
        }
    }
    let mut by_holders: Vec<usize> = (0..n).collect();
    by_holders.sort_by_key(|&e| (holders[e].len(), e));
    let mut search = Search {
        sets,
        cands: kept,
        holders,
        by_holders,
        best: greedy.clone(),
        nodes: 0,
        limit: node_limit,
        chosen: Vec::new(),
    };
    let complete = search.branch(Bits::full(n), n);
    Chosen {
        picks: search.best,
        exact: complete,
    }
}

struct Search<'a> {
    sets: &'a [Bits],
    /// The undominated candidates, largest first.
    cands: Vec<usize>,
    /// Positions in `cands` of the candidates holding each element.
    holders: Vec<Vec<usize>>,
    by_holders: Vec<usize>,
    best: Vec<usize>,
    nodes: u64,
    limit: u64,
    chosen: Vec<usize>,
}

impl Search<'_> {
    /// Explores covers of `uncovered` (`left` elements); false when the
    /// node budget ran out.
    fn branch(&mut self, uncovered: Bits, left: usize) -> bool {
        if left == 0 {
            if self.chosen.len() < self.best.len() {
                self.best = self.chosen.clone();
            }
            return true;
        }
        self.nodes += 1;
        if self.nodes > self.limit {
            return false;
        }
        // Lower bound: the rest needs at least ceil(left / largest gain).
        // Gains are counted element by element through the holder lists,
        // which costs the uncovered elements' holders rather than every
        // candidate's whole set.
        let mut gains = vec![0usize; self.cands.len()];
        for e in uncovered.iter() {
            for &i in &self.holders[e] {
                gains[i] += 1;
            }
        }
        let largest = gains.iter().copied().max().unwrap_or(0).max(1);
        if self.chosen.len() + left.div_ceil(largest) >= self.best.len() {
            return true;
        }
        // Branch on the element with the fewest candidates, its candidates
        // by gain (largest first), then index.
        let elem = *self
            .by_holders
            .iter()
            .find(|&&e| uncovered.contains(e))
            .expect("uncovered is not empty");
        let mut options: Vec<(usize, usize)> = self.holders[elem]
            .iter()
            .map(|&i| (self.cands[i], gains[i]))
            .collect();
        options.sort_by_key(|&(c, g)| (std::cmp::Reverse(g), c));
        for (c, g) in options {
            let mut rest = uncovered.clone();
            rest.remove_all(&self.sets[c]);
            self.chosen.push(c);
            let complete = self.branch(rest, left - g);
            self.chosen.pop();
            if !complete {
                return false;
            }
        }
        true
    }
}

/// Greedy set cover (most new elements, then cheapest, then lowest index),
/// then removal of sets made redundant by later picks.
pub(crate) fn greedy(n: usize, sets: &[Bits], cost: &[u32]) -> Vec<usize> {
    let mut uncovered = Bits::full(n);
    let mut picks = Vec::new();
    while !uncovered.is_empty() {
        let best = (0..sets.len())
            .map(|i| (i, sets[i].and_count(&uncovered)))
            .filter(|&(_, g)| g > 0)
            .max_by_key(|&(i, g)| (g, std::cmp::Reverse(cost[i]), std::cmp::Reverse(i)));
        let Some((i, _)) = best else { break };
        uncovered.remove_all(&sets[i]);
        picks.push(i);
    }
    remove_redundant(n, sets, picks)
}

/// Drops, last pick first, every set whose elements the others cover.
pub(crate) fn remove_redundant(n: usize, sets: &[Bits], mut picks: Vec<usize>) -> Vec<usize> {
    let mut i = picks.len();
    while i > 0 {
        i -= 1;
        let mut others = Bits::empty(n);
        for (j, &p) in picks.iter().enumerate() {
            if j != i {
                for e in sets[p].iter() {
                    others.insert(e);
                }
            }
        }
        if sets[picks[i]].is_subset(&others) {
            picks.remove(i);
        }
    }
    picks
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The search as first written (every gain by a set intersection, the
    /// branching element by a count over the candidates at every node): the
    /// reference the faster search must follow node for node, so that both
    /// stop at the same cover when the budget runs out.
    fn solve_plainly(n: usize, sets: &[Bits], cost: &[u32], node_limit: u64) -> Chosen {
        struct Plain<'a> {
            sets: &'a [Bits],
            cands: Vec<usize>,
            best: Vec<usize>,
            nodes: u64,
            limit: u64,
            chosen: Vec<usize>,
        }
        impl Plain<'_> {
            fn branch(&mut self, uncovered: Bits) -> bool {
                if uncovered.is_empty() {
                    if self.chosen.len() < self.best.len() {
                        self.best = self.chosen.clone();
                    }
                    return true;
                }
                self.nodes += 1;
                if self.nodes > self.limit {
                    return false;
                }
                let gains: Vec<(usize, usize)> = self
                    .cands
                    .iter()
                    .map(|&c| (c, self.sets[c].and_count(&uncovered)))
                    .filter(|&(_, g)| g > 0)
                    .collect();
                let largest = gains.iter().map(|&(_, g)| g).max().unwrap_or(1);
                if self.chosen.len() + uncovered.len().div_ceil(largest) >= self.best.len() {
                    return true;
                }
                let elem = uncovered
                    .iter()
                    .min_by_key(|&e| {
                        gains
                            .iter()
                            .filter(|&&(c, _)| self.sets[c].contains(e))
                            .count()
                    })
                    .unwrap();
                let mut options: Vec<(usize, usize)> = gains
                    .into_iter()
                    .filter(|&(c, _)| self.sets[c].contains(elem))
                    .collect();
                options.sort_by_key(|&(c, g)| (std::cmp::Reverse(g), c));
                for (c, _) in options {
                    let mut rest = uncovered.clone();
                    rest.remove_all(&self.sets[c]);
                    self.chosen.push(c);
                    let complete = self.branch(rest);
                    self.chosen.pop();
                    if !complete {
                        return false;
                    }
                }
                true
            }
        }
        let mut alive: Vec<usize> = (0..sets.len()).collect();
        alive.sort_by_key(|&i| (std::cmp::Reverse(sets[i].len()), cost[i], i));
        let mut kept: Vec<usize> = Vec::new();
        for i in alive {
            if !kept.iter().any(|&j| sets[i].is_subset(&sets[j])) {
                kept.push(i);
            }
        }
        let mut search = Plain {
            sets,
            cands: kept,
            best: greedy(n, sets, cost),
            nodes: 0,
            limit: node_limit,
            chosen: Vec::new(),
        };
        let exact = search.branch(Bits::full(n));
        Chosen {
            picks: search.best,
            exact,
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        #[test]
        fn the_search_follows_the_plain_one_node_for_node(
            n in 1usize..90,
            raw in proptest::collection::vec(proptest::collection::vec(0usize..90, 1..30), 1..40),
            costs in proptest::collection::vec(0u32..4, 40),
            limit in prop_oneof![Just(0u64), 1u64..40, Just(100_000)],
        ) {
            // Every element gets a singleton too, so that a cover exists.
            let mut sets: Vec<Bits> = raw.iter().map(|s| {
                let elems: Vec<usize> = s.iter().map(|&e| e % n).collect();
                set(n, &elems)
            }).collect();
            sets.extend((0..n).map(|e| set(n, &[e])));
            let cost: Vec<u32> = (0..sets.len()).map(|i| costs[i % costs.len()]).collect();
            let fast = solve(n, &sets, &cost, limit);
            let plain = solve_plainly(n, &sets, &cost, limit);
            prop_assert_eq!(fast.picks, plain.picks);
            prop_assert_eq!(fast.exact, plain.exact);
        }
    }

    fn set(n: usize, elems: &[usize]) -> Bits {
        let mut b = Bits::empty(n);
        for &e in elems {
            b.insert(e);
        }
        b
    }

    #[test]
    fn exact_search_beats_greedy_on_the_classic_trap() {
        // Greedy takes the straddling sets of 8, 4 and 2 (none redundant);
        // the two halves suffice.
        let n = 14;
        let sets = [
            set(n, &[0, 1, 2, 3, 4, 5, 6]),
            set(n, &[7, 8, 9, 10, 11, 12, 13]),
            set(n, &[0, 1, 2, 3, 7, 8, 9, 10]),
            set(n, &[4, 5, 11, 12]),
            set(n, &[6, 13]),
        ];
        let cost = [1; 5];
        assert_eq!(greedy(n, &sets, &cost).len(), 3);
        let chosen = solve(n, &sets, &cost, 10_000);
        assert!(chosen.exact);
        let mut picks = chosen.picks;
        picks.sort();
        assert_eq!(picks, [0, 1]);
        // With no budget the greedy answer stands, and says so.
        let capped = solve(n, &sets, &cost, 0);
        assert!(!capped.exact);
        assert_eq!(capped.picks.len(), 3);
    }

    #[test]
    fn bits_behave_as_sets() {
        let a = set(130, &[0, 64, 129]);
        let b = set(130, &[0, 1, 64, 129]);
        assert!(a.is_subset(&b) && !b.is_subset(&a));
        assert_eq!(a.and_count(&b), 3);
        assert_eq!(b.iter().collect::<Vec<_>>(), [0, 1, 64, 129]);
        let mut c = b.clone();
        c.remove_all(&a);
        assert_eq!(c.iter().collect::<Vec<_>>(), [1]);
    }
}
