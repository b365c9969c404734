//! The verifier's report, for people (`to_text`) and as data (`to_json`).
//!
//! The JSON holds no timing, so the same controller and start set give the
//! same bytes; the text adds the wall-clock time and the rate.

use serde_json::{json, Value};

use super::{Kind, Report, StartReport, Verdict};

impl StartReport {
    fn safety_text(&self) -> String {
        match self.safety {
            Verdict::Holds => "holds".to_string(),
            Verdict::Unknown => "unknown (incomplete)".to_string(),
            Verdict::Fails => format!(
                "FAILS: {} in {}",
                plural(self.disconnecting_moves, "disconnecting move"),
                plural(self.disconnecting_states, "configuration")
            ),
        }
    }

    fn progress_text(&self) -> String {
        let mut parts = Vec::new();
        if self.deadlocks > 0 {
            parts.push(plural(self.deadlocks, "deadlock"));
        }
        if self.livelocks > 0 {
            parts.push(format!(
                "{} ({})",
                plural(self.livelocks, "livelock"),
                plural(self.livelock_states, "configuration")
            ));
        }
        if self.disconnect_traps > 0 {
            parts.push(format!(
                "{} where only disconnecting moves are left",
                plural(self.disconnect_traps, "configuration")
            ));
        }
        match self.progress {
            Verdict::Holds => "holds".to_string(),
            Verdict::Unknown => "unknown (incomplete)".to_string(),
            Verdict::Fails => format!(
                "FAILS: goal unreachable from {}: {}",
                plural(self.doomed_states, "configuration"),
                parts.join(", ")
            ),
        }
    }

    fn to_json(&self) -> Value {
        json!({
            "start": self.name,
            "modules": self.modules,
            "goal_dx": self.goal_dx,
            "states": self.states,
            "expanded": self.expanded,
            "edges": self.edges,
            "success_states": self.success_states,
            "complete": self.complete,
            "state_bound_hit": self.bound_hit && !self.memory_hit,
            "memory_bound_hit": self.memory_hit,
            "proved_depth": self.proved_depth,
            "peak_bytes": self.peak_bytes,
            "beyond_coordinate_limit": self.beyond_limit,
            "safety": self.safety.name(),
            "progress": self.progress.name(),
            "disconnecting_moves": self.disconnecting_moves,
            "disconnecting_states": self.disconnecting_states,
            "deadlocks": self.deadlocks,
            "disconnect_traps": self.disconnect_traps,
            "livelocks": self.livelocks,
            "livelock_states": self.livelock_states,
            "doomed_states": self.doomed_states,
            "unfair_cycles": self.unfair_cycles,
            "unfair_states": self.unfair_states,
            "counterexamples": self.counterexamples.iter().map(|c| json!({
                "kind": c.kind.name(),
                "rank": c.rank,
                "name": c.stem(),
                "depth": c.depth,
                "cycle": c.cycle,
                "what": c.what,
                "picture": c.picture(),
                "trace": c.trace_text(),
            })).collect::<Vec<_>>(),
        })
    }
}

/// The goal distances of the starts: `5`, or `5 (courses/a.world 12)`.
fn goals(starts: &[StartReport]) -> String {
    let other: Vec<String> = starts
        .iter()
        .filter(|s| s.goal_dx != crate::sim::DEFAULT_GOAL_DX)
        .map(|s| format!("{} {}", s.name, s.goal_dx))
        .collect();
    if other.is_empty() {
        crate::sim::DEFAULT_GOAL_DX.to_string()
    } else {
        format!(
            "{} cells, except {}",
            crate::sim::DEFAULT_GOAL_DX,
            other.join(", ")
        )
    }
}

/// `1 deadlock`, `2 deadlocks`.
pub(super) fn plural(n: usize, word: &str) -> String {
    if n == 1 {
        format!("1 {word}")
    } else {
        format!("{n} {word}s")
    }
}

impl Report {
    /// The verdict table, the unfair cycles, totals, and the first
    /// `show` counterexamples drawn.
    pub fn to_text(&self, show: usize) -> String {
        let mut out = format!(
            "{} starts; any module may take the next turn; success: the centre of mass advanced by the goal distance ({}); at most {} states per start\n",
            self.starts.len(),
            goals(&self.starts),
            self.settings.max_states()
        );
        let width = self
            .starts
            .iter()
            .map(|s| s.name.len())
            .max()
            .unwrap_or(5)
            .max(5);
        out.push_str(&format!(
            "{:<width$}  modules     states  complete  safety / progress\n",
            "start"
        ));
        for s in &self.starts {
            out.push_str(&format!(
                "{:<width$}  {:>7}  {:>9}  {:<8}  safety {}; progress {}\n",
                s.name,
                s.modules,
                s.states,
                if s.complete { "yes" } else { "NO" },
                s.safety_text(),
                s.progress_text()
            ));
        }
        let unfair: Vec<String> = self
            .starts
            .iter()
            .filter(|s| s.unfair_cycles > 0)
            .map(|s| {
                format!(
                    "{} {} ({})",
                    s.name,
                    s.unfair_cycles,
                    plural(s.unfair_states, "configuration")
                )
            })
            .collect();
        if !unfair.is_empty() {
            out.push_str(&format!(
                "cycles without progress that a schedule can leave (possible under an unfair order only): {}\n",
                unfair.join(", ")
            ));
        }
        let incomplete: Vec<&str> = self
            .starts
            .iter()
            .filter(|s| !s.complete)
            .map(|s| s.name.as_str())
            .collect();
        for (memory, why) in [(false, "state bound hit"), (true, "memory bound hit")] {
            let hit: Vec<String> = self
                .starts
                .iter()
                .filter(|s| s.bound_hit && s.memory_hit == memory)
                .map(|s| match s.proved_depth {
                    Some(d) => format!("{} (proved to depth {d})", s.name),
                    None => format!("{} (nothing proved)", s.name),
                })
                .collect();
            if !hit.is_empty() {
                out.push_str(&format!(
                    "incomplete ({why}; proved to depth d: no configuration reachable in d moves or fewer has a disconnecting decision or is a deadlock; livelocks and the goal's reachability are not proved): {}\n",
                    hit.join(", ")
                ));
            }
        }
        let beyond: Vec<String> = self
            .starts
            .iter()
            .filter(|s| s.beyond_limit > 0)
            .map(|s| format!("{} ({})", s.name, plural(s.beyond_limit, "move")))
            .collect();
        if !beyond.is_empty() {
            out.push_str(&format!(
                "incomplete (coordinate limit: moves that take a module past lrc's 16-bit coordinates, x and y from -32768 to 32767, are not followed; the other moves are, and nothing is proved): {}\n",
                beyond.join(", ")
            ));
        }
        let states = self.states();
        let peak = self.starts.iter().map(|s| s.peak_bytes).max().unwrap_or(0);
        let per_state = self
            .starts
            .iter()
            .max_by_key(|s| s.peak_bytes)
            .map_or(0.0, StartReport::bytes_per_state);
        let mib = |b: u64| format!("{:.1}", b as f64 / (1u64 << 20) as f64);
        // A search in worker processes: each process's share of the peak.
        let processes = match self.starts.iter().max_by_key(|s| s.peak_bytes) {
            Some(s) if !s.process_peak_bytes.is_empty() => {
                let states = s.states.max(1) as f64;
                let each: Vec<String> = s.process_peak_bytes[1..]
                    .iter()
                    .map(|&b| format!("{} MiB ({:.0})", mib(b), b as f64 / states))
                    .collect();
                format!(
                    "; coordinator {} MiB ({:.0} bytes per state), workers {}",
                    mib(s.process_peak_bytes[0]),
                    s.process_peak_bytes[0] as f64 / states,
                    each.join(", ")
                )
            }
            _ => String::new(),
        };
        out.push_str(&format!(
            "total: {} states in {:.2} s ({:.0} states/s), {} windows decided; memory at the peak {} MiB ({:.0} bytes per state){processes}\n",
            states,
            self.seconds,
            states as f64 / self.seconds.max(1e-9),
            self.windows,
            mib(peak),
            per_state
        ));
        let failed = self
            .starts
            .iter()
            .filter(|s| s.safety == Verdict::Fails || s.progress == Verdict::Fails)
            .count();
        out.push_str(&if self.is_clean() {
            "verdict: safe and live on every start (exhaustive)\n".to_string()
        } else {
            format!(
                "verdict: {} of {} starts fail a property, {} incomplete\n",
                failed,
                self.starts.len(),
                incomplete.len()
            )
        });
        // The shortest counterexamples first, unfair cycles last.
        let mut examples: Vec<_> = self.counterexamples().filter(|c| c.rank == 1).collect();
        examples.sort_by_key(|c| (c.kind == Kind::UnfairCycle, c.depth + c.cycle));
        for c in examples.into_iter().take(show) {
            out.push_str(&format!(
                "\n{} {}: {} from the start{}\n",
                c.start,
                c.kind.name(),
                plural(c.depth, "move"),
                if c.cycle > 0 {
                    format!(", then a cycle of {}", plural(c.cycle, "move"))
                } else {
                    String::new()
                }
            ));
            out.push_str(&format!("  {}\n", c.what));
            for row in c.picture().lines() {
                out.push_str(&format!("  {row}\n"));
            }
        }
        out
    }

    /// The report as data: settings, per start its counts, verdicts and
    /// counterexamples (traces as JSON Lines text).
    pub fn to_json(&self) -> String {
        let v = json!({
            "semantics": "interleaving",
            "max_states": self.settings.max_states(),
            "clean": self.is_clean(),
            "states": self.states(),
            "windows": self.windows,
            "starts": self.starts.iter().map(StartReport::to_json).collect::<Vec<_>>(),
        });
        serde_json::to_string_pretty(&v).expect("a report serialises") + "\n"
    }
}
