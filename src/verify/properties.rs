//! The properties of an explored graph: where success stays reachable, the
//! traps (sets of configurations no schedule leaves and from which success
//! is unreachable) and the cycles an unfair order could keep the robot in.
//!
//! A key design decision is to read everything off the strongly connected
//! components (petgraph's `kosaraju_scc`, iterative, so a long chain of
//! states cannot overflow the stack). A component is *bottom* when no edge
//! leaves it: a bottom component without success is a certain failure, a
//! deadlock when it is one configuration where nothing can move, a livelock
//! when modules move in it for ever. A component with a cycle that an edge
//! does leave, and from which success is still reachable, is a cycle only an
//! unfair order keeps the robot in. When the search is incomplete the open
//! states (found, not expanded, or with a move past the coordinate limit)
//! count as "success may be reachable": every
//! trap reported is then still certain, but its absence proves nothing.

use petgraph::algo::kosaraju_scc;
use petgraph::graph::{DiGraph, NodeIndex};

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
}

impl Properties {
    /// States from which success is certainly unreachable.
    pub fn doomed(&self) -> usize {
        self.can_succeed.iter().filter(|&&c| !c).count()
    }
}

/// Computes the properties of `ex`.
pub fn properties(ex: &Explored) -> Properties {
    let n = ex.states.len();
    let mut graph: DiGraph<(), (), u32> = DiGraph::with_capacity(n, ex.targets.len());
    for _ in 0..n {
        graph.add_node(());
    }
    for i in 0..ex.expanded {
        for &j in ex.edges(i) {
            graph.add_edge(NodeIndex::new(i), NodeIndex::new(j as usize), ());
        }
    }
    // Open states: not expanded, or with a move past the coordinate limit.
    let open_states = ex.open();
    let can_succeed = co_reachable(ex, &graph, &open_states);
    let mut component = vec![0u32; n];
    let mut sccs: Vec<Vec<u32>> = kosaraju_scc(&graph)
        .into_iter()
        .map(|c| {
            let mut c: Vec<u32> = c.into_iter().map(|v| v.index() as u32).collect();
            c.sort_unstable();
            c
        })
        .collect();
    sccs.sort_unstable_by_key(|c| c[0]);
    for (k, c) in sccs.iter().enumerate() {
        for &s in c {
            component[s as usize] = k as u32;
        }
    }
    let disconnecting: std::collections::BTreeSet<u32> =
        ex.disconnections.iter().map(|d| d.state).collect();
    let mut traps = Vec::new();
    let mut unfair_cycles = Vec::new();
    for (k, c) in sccs.into_iter().enumerate() {
        let open = c.iter().any(|&s| open_states[s as usize]);
        let success = c.iter().any(|&s| ex.success[s as usize]);
        let leaves = c.iter().any(|&s| {
            ex.edges(s as usize)
                .iter()
                .any(|&t| component[t as usize] != k as u32)
        });
        let cyclic = c.len() > 1;
        if !leaves && !open && !success {
            let kind = if cyclic {
                TrapKind::Livelock
            } else if disconnecting.contains(&c[0]) {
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
    }
}

/// Per state, whether a success state or an open state is reachable:
/// a breadth-first search backwards from them.
fn co_reachable(ex: &Explored, graph: &DiGraph<(), (), u32>, open: &[bool]) -> Vec<bool> {
    let n = ex.states.len();
    let mut reach = vec![false; n];
    let mut queue: Vec<usize> = (0..n).filter(|&i| ex.success[i] || open[i]).collect();
    for &i in &queue {
        reach[i] = true;
    }
    while let Some(i) = queue.pop() {
        for j in graph.neighbors_directed(NodeIndex::new(i), petgraph::Direction::Incoming) {
            if !reach[j.index()] {
                reach[j.index()] = true;
                queue.push(j.index());
            }
        }
    }
    reach
}

/// The shortest cycle through `entry` inside the component `states`
/// (sorted): the states after `entry`, ending with `entry` again.
pub fn cycle_through(ex: &Explored, states: &[u32], entry: u32) -> Vec<u32> {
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
