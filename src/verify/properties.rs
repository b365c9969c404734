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
pub fn properties<B>(ex: &Explored<B>) -> Properties {
    const NONE: u32 = u32::MAX;
    let n = ex.states.len();
    let open = ex.open();
    // Tarjan's depth-first number and low link; the component of a closed
    // state (NONE while it is still on Tarjan's stack or unvisited).
    let mut number = vec![NONE; n];
    let mut low = vec![0u32; n];
    let mut component = vec![NONE; n];
    // Per component, in the order closed: success or an open state is
    // reachable from it.
    let mut component_can = Vec::new();
    let mut stack: Vec<u32> = Vec::new();
    let mut calls: Vec<(u32, u32)> = Vec::new();
    let mut counter = 0u32;
    let mut deepest = (0usize, 0usize);
    let mut traps = Vec::new();
    let mut unfair_cycles = Vec::new();
    for root in 0..n as u32 {
        if number[root as usize] != NONE {
            continue;
        }
        number[root as usize] = counter;
        low[root as usize] = counter;
        counter += 1;
        stack.push(root);
        calls.push((root, 0));
        while let Some(&mut (v, ref mut next)) = calls.last_mut() {
            let edges = ex.edges(v as usize);
            if (*next as usize) < edges.len() {
                let w = edges[*next as usize];
                *next += 1;
                if number[w as usize] == NONE {
                    number[w as usize] = counter;
                    low[w as usize] = counter;
                    counter += 1;
                    stack.push(w);
                    calls.push((w, 0));
                    deepest = (deepest.0.max(stack.len()), deepest.1.max(calls.len()));
                } else if component[w as usize] == NONE {
                    low[v as usize] = low[v as usize].min(number[w as usize]);
                }
                continue;
            }
            calls.pop();
            if let Some(&(u, _)) = calls.last() {
                low[u as usize] = low[u as usize].min(low[v as usize]);
            }
            if low[v as usize] != number[v as usize] {
                continue;
            }
            // v roots a component: the stack down to v.
            let k = component_can.len() as u32;
            let at = stack.iter().rposition(|&s| s == v).expect("v is on the stack");
            let members = &stack[at..];
            for &s in members {
                component[s as usize] = k;
            }
            let (mut leaves, mut can) = (false, false);
            for &s in members {
                can |= ex.success[s as usize] || open[s as usize];
                for &t in ex.edges(s as usize) {
                    let c = component[t as usize];
                    if c != k {
                        leaves = true;
                        can |= component_can[c as usize];
                    }
                }
            }
            component_can.push(can);
            let reached_goal_or_open = members
                .iter()
                .any(|&s| ex.success[s as usize] || open[s as usize]);
            let cyclic = members.len() > 1;
            if !leaves && !reached_goal_or_open {
                let mut states = members.to_vec();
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
                let mut states = members.to_vec();
                states.sort_unstable();
                unfair_cycles.push(states);
            }
            stack.truncate(at);
        }
    }
    traps.sort_unstable_by_key(|t| t.states[0]);
    unfair_cycles.sort_unstable_by_key(|c| c[0]);
    let can_succeed = component
        .iter()
        .map(|&c| component_can[c as usize])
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
