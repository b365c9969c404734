//! The properties of an explored graph: where success stays reachable, the
//! traps (sets of configurations no schedule leaves and from which success
//! is unreachable) and the cycles an unfair order could keep the robot in.
//!
//! A key design decision is to read everything off the strongly connected
//! components, found by an iterative Tarjan search straight over the
//! explored graph's compressed rows (no second copy of the graph, no stack
//! overflow on a long chain of states). Tarjan closes a component only after
//! every component it reaches, so "success is reachable" is settled in the
//! same pass, component by component, without reversed edges. A component
//! is *bottom* when no edge leaves it: a bottom component without success is
//! a certain failure, a deadlock when it is one configuration where nothing
//! can move, a livelock when modules move in it for ever. A component with a
//! cycle that an edge does leave, and from which success is still
//! reachable, is a cycle only an unfair order keeps the robot in. When the
//! search is incomplete the open states (found, not expanded, or with a move
//! past the coordinate limit) count as "success may be reachable": every
//! trap reported is then still certain, but its absence proves nothing.

use super::explore::Explored;

/// A trap: a bottom component without success.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Trap {
    /// The component's states, sorted (the first is the shallowest, since
    /// states are numbered breadth first).
    pub states: Vec<u32>,
    pub kind: TrapKind,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum TrapKind {
    /// One configuration where no module's decision changes anything.
    Deadlock,
    /// One configuration where the only moves decided would disconnect the
    /// robot: every fair order ends `disconnected` there.
    DisconnectOnly,
    /// Configurations the modules move between for ever.
    Livelock,
}

/// What the components say about one explored start.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Properties {
    /// Per state: success (or, for an incomplete search, an open state) is
    /// reachable from it.
    pub can_succeed: Vec<bool>,
    /// Bottom components without success, shallowest first.
    pub traps: Vec<Trap>,
    /// Components with a cycle that an edge leaves and from which success
    /// is reachable, shallowest first.
    pub unfair_cycles: Vec<Vec<u32>>,
    /// The bytes Tarjan's two stacks held at their deepest (as deep as the
    /// longest path the depth-first search followed, often most states).
    pub stack_bytes: u64,
}

impl Properties {
    /// States from which success is certainly unreachable.
    pub fn doomed(&self) -> usize {
        self.can_succeed.iter().filter(|&&c| !c).count()
    }
}

/// Computes the properties of `ex`.
///
/// The components come from Pearce's variant of Tarjan's search ("A
/// space-efficient algorithm for finding strongly connected components",
/// 2016): one number a state (its depth-first index while open, which
/// doubles as the low link, then its component's number, counted down from
/// n − 1, which is above every open index), where Tarjan keeps three; a
/// move's target is then one read of one array, and the search, which
/// reads a random state per move, misses the caches a third as often.
pub fn properties<B>(ex: &Explored<B>) -> Properties {
    let n = ex.states.len();
    if n == 0 {
        return Properties {
            can_succeed: Vec::new(),
            traps: Vec::new(),
            unfair_cycles: Vec::new(),
            stack_bytes: 0,
        };
    }
    let open = ex.open();
    // 0: not visited; below `next_component`: the open state's index or low
    // link; else the closed state's component (counted down from n − 1).
    let mut rindex = vec![0u32; n];
    let mut index = 1u32;
    let mut next_component = n as u32 - 1;
    // Per component, in the order closed: success or an open state is
    // reachable from it.
    let mut component_can = Vec::new();
    // The visited states that are not roots of their component, yet.
    let mut stack: Vec<u32> = Vec::new();
    // The depth-first path: a state, its next move, and whether it is
    // still its component's root (the high bit of the second word clear).
    let mut calls: Vec<(u32, u32)> = Vec::new();
    const NOT_ROOT: u32 = 1 << 31;
    let mut deepest = (0usize, 0usize);
    let mut traps = Vec::new();
    let mut unfair_cycles = Vec::new();
    let mut members: Vec<u32> = Vec::new();
    for root in 0..n as u32 {
        if rindex[root as usize] != 0 {
            continue;
        }
        rindex[root as usize] = index;
        index += 1;
        calls.push((root, 0));
        while let Some(&mut (v, ref mut next)) = calls.last_mut() {
            let edges = ex.edges(v as usize);
            let at = (*next & !NOT_ROOT) as usize;
            if at < edges.len() {
                let w = edges[at];
                *next += 1;
                let rw = rindex[w as usize];
                if rw == 0 {
                    rindex[w as usize] = index;
                    index += 1;
                    calls.push((w, 0));
                    deepest.1 = deepest.1.max(calls.len());
                } else if rw < rindex[v as usize] {
                    rindex[v as usize] = rw;
                    *next |= NOT_ROOT;
                }
                continue;
            }
            let is_root = *next & NOT_ROOT == 0;
            calls.pop();
            if is_root {
                // v roots a component: itself and the states above the
                // first one on the stack visited before it.
                let c = next_component;
                let low = rindex[v as usize];
                members.clear();
                members.push(v);
                while let Some(&top) = stack.last() {
                    if rindex[top as usize] < low {
                        break;
                    }
                    members.push(top);
                    stack.pop();
                }
                index -= members.len() as u32;
                for &s in &members {
                    rindex[s as usize] = c;
                }
                next_component = next_component.wrapping_sub(1);
                let (mut leaves, mut can) = (false, false);
                for &s in &members {
                    can |= ex.success[s as usize] || open[s as usize];
                    for &t in ex.edges(s as usize) {
                        let ct = rindex[t as usize];
                        if ct != c {
                            leaves = true;
                            can |= component_can[(n as u32 - 1 - ct) as usize];
                        }
                    }
                }
                component_can.push(can);
                let reached_goal_or_open = members
                    .iter()
                    .any(|&s| ex.success[s as usize] || open[s as usize]);
                let cyclic = members.len() > 1;
                if !leaves && !reached_goal_or_open {
                    let mut states = members.clone();
                    states.sort_unstable();
                    let kind = if cyclic {
                        TrapKind::Livelock
                    } else if ex
                        .disconnections
                        .binary_search_by_key(&states[0], |d| d.state)
                        .is_ok()
                    {
                        TrapKind::DisconnectOnly
                    } else {
                        TrapKind::Deadlock
                    };
                    traps.push(Trap { states, kind });
                } else if cyclic && leaves && can {
                    let mut states = members.clone();
                    states.sort_unstable();
                    unfair_cycles.push(states);
                }
            } else {
                stack.push(v);
                deepest.0 = deepest.0.max(stack.len());
            }
            if let Some((u, next_u)) = calls.last_mut() {
                // The child's low link flows up to its parent (a closed
                // child's component number is above every open index).
                if rindex[v as usize] < rindex[*u as usize] {
                    rindex[*u as usize] = rindex[v as usize];
                    *next_u |= NOT_ROOT;
                }
            }
        }
    }
    traps.sort_unstable_by_key(|t| t.states[0]);
    unfair_cycles.sort_unstable_by_key(|c| c[0]);
    let can_succeed = rindex
        .iter()
        .map(|&c| component_can[(n as u32 - 1 - c) as usize])
        .collect();
    Properties {
        can_succeed,
        traps,
        unfair_cycles,
        stack_bytes: (deepest.0 * 4 + deepest.1 * std::mem::size_of::<(u32, u32)>()) as u64,
    }
}

/// The shortest cycle through `entry` inside the component `states`
/// (sorted): the states after `entry`, ending with `entry` again.
pub fn cycle_through<B>(ex: &Explored<B>, states: &[u32], entry: u32) -> Vec<u32> {
    use std::collections::{HashMap, VecDeque};
    let inside = |s: u32| states.binary_search(&s).is_ok();
    let mut came_from: HashMap<u32, u32> = HashMap::new();
    let mut queue = VecDeque::from([entry]);
    while let Some(s) = queue.pop_front() {
        for &t in ex.edges(s as usize) {
            if !inside(t) || came_from.contains_key(&t) {
                continue;
            }
            came_from.insert(t, s);
            if t == entry {
                let mut cycle = vec![entry];
                let mut at = s;
                while at != entry {
                    cycle.push(at);
                    at = came_from[&at];
                }
                cycle.reverse();
                return cycle;
            }
            queue.push_back(t);
        }
    }
    Vec::new()
}

#[cfg(test)]
mod tests {
    use super::super::config::Space;
    use super::super::explore::Disconnection;
    use super::*;
    use crate::lattice::World;
    use proptest::prelude::*;

    /// The properties by their definitions, on a small graph: components
    /// as the sets of mutually reachable states, success reachable by
    /// search from every state. The reference Pearce's search is held to.
    fn by_definition<B>(ex: &Explored<B>) -> Properties {
        let n = ex.states.len();
        let open = ex.open();
        let reach: Vec<Vec<bool>> = (0..n)
            .map(|s| {
                let mut seen = vec![false; n];
                let mut queue = vec![s];
                seen[s] = true;
                while let Some(v) = queue.pop() {
                    for &t in ex.edges(v) {
                        if !std::mem::replace(&mut seen[t as usize], true) {
                            queue.push(t as usize);
                        }
                    }
                }
                seen
            })
            .collect();
        let can_succeed: Vec<bool> = (0..n)
            .map(|s| (0..n).any(|t| reach[s][t] && (ex.success[t] || open[t])))
            .collect();
        let mut components: Vec<Vec<u32>> = (0..n)
            .map(|s| (0..n).filter(|&t| reach[s][t] && reach[t][s]).map(|t| t as u32).collect())
            .collect();
        components.sort();
        components.dedup();
        let (mut traps, mut unfair_cycles) = (Vec::new(), Vec::new());
        for c in components {
            let leaves = c
                .iter()
                .any(|&s| ex.edges(s as usize).iter().any(|t| c.binary_search(t).is_err()));
            let reached = c.iter().any(|&s| ex.success[s as usize] || open[s as usize]);
            let cyclic = c.len() > 1;
            if !leaves && !reached {
                let kind = if cyclic {
                    TrapKind::Livelock
                } else if ex.disconnections.iter().any(|d| d.state == c[0]) {
                    TrapKind::DisconnectOnly
                } else {
                    TrapKind::Deadlock
                };
                traps.push(Trap { states: c, kind });
            } else if cyclic && leaves && can_succeed[c[0] as usize] {
                unfair_cycles.push(c);
            }
        }
        Properties {
            can_succeed,
            traps,
            unfair_cycles,
            stack_bytes: 0,
        }
    }

    /// A graph of `n` states with the given edges (sources at or past
    /// `expanded` dropped: open states have none), successes and
    /// disconnecting states.
    fn graph(n: usize, edges: &[(usize, usize)], expanded: usize, success: &[bool]) -> Explored<()> {
        let mut ex = Explored::new(Space::of(&World::rectangle(1, 1)), (), 0, 5);
        ex.states = vec![(); n];
        ex.success = (0..n).map(|i| success[i % success.len()]).collect();
        ex.expanded = expanded.min(n);
        ex.offsets = vec![0];
        for s in 0..ex.expanded {
            if !ex.success[s] {
                ex.targets.extend(edges.iter().filter(|e| e.0 % n == s).map(|e| (e.1 % n) as u32));
            }
            ex.offsets.push(ex.targets.len() as u32);
        }
        ex.disconnections = (0..n as u32)
            .filter(|s| s % 3 == 0)
            .map(|state| Disconnection {
                state,
                from: crate::lattice::Pos::new(0, 0),
                dir: crate::runtime::Label::N,
            })
            .collect();
        ex
    }

    proptest! {
        /// Pearce's search finds the components the definitions give: the
        /// same reachability, traps and unfair cycles, whatever the graph.
        #[test]
        fn the_components_are_the_definitions(
            n in 1usize..40,
            edges in proptest::collection::vec((0usize..40, 0usize..40), 0..120),
            open in 0usize..4,
            success in proptest::collection::vec(proptest::bool::weighted(0.1), 1..8),
        ) {
            let ex = graph(n, &edges, n - open.min(n - 1), &success);
            let (got, want) = (properties(&ex), by_definition(&ex));
            prop_assert_eq!(got.can_succeed, want.can_succeed);
            prop_assert_eq!(got.traps, want.traps);
            prop_assert_eq!(got.unfair_cycles, want.unfair_cycles);
        }
    }
}
