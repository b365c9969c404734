//! The compile report, for people (`text`) and as data (`to_json`).

use super::CompileReport;

impl CompileReport {
    /// The terminal report: model, windows, states, rules, cells, stage
    /// times, and the table's evaluation on the start set.
    pub fn text(&self) -> String {
        let p = self.chosen();
        let e = &self.enumeration;
        let m = &self.minimised;
        let a = &self.agreement;
        let mut out = String::new();
        out.push_str(&format!(
            "model      {}\n           ({} chosen by {}; LOOCV {}/{} wrong; {} samples)\n",
            self.model_summary.trim_end(),
            param_text(p),
            self.select.name(),
            p.loocv_errors,
            p.n,
            self.samples
        ));
        out.push_str(&format!(
            "windows    {} collected: {} training, {} episodes, {} all-orders states\n",
            e.windows.len(),
            e.training,
            e.episodes,
            e.states()
        ));
        let hit = e.bound_hit();
        if !hit.is_empty() {
            out.push_str(&format!(
                "           state bound hit on {} of {} searched starts: {}\n",
                hit.len(),
                e.orders.len(),
                hit.join(", ")
            ));
        }
        let per_label: Vec<String> = m
            .labels
            .iter()
            .map(|l| {
                format!(
                    "{} {}{}",
                    l.label,
                    l.cubes.len(),
                    if l.exact { "" } else { "~" }
                )
            })
            .collect();
        out.push_str(&format!(
            "rules      {} rules, {} constrained cells ({})\n",
            m.rules.len(),
            m.constrained_cells(),
            per_label.join(", ")
        ));
        let stages: Vec<String> = self
            .stages
            .iter()
            .map(|s| format!("{} {:.2}s", s.name, s.time.as_secs_f64()))
            .collect();
        match self.guard_stays {
            Some(n) => out.push_str(&format!(
                "guard      {n} collected windows where the model's move may disconnect the robot are STAY\n"
            )),
            None => out.push_str(
                "guard      none: the table is unguarded (meta unguarded), its moves may disconnect the robot\n",
            ),
        }
        out.push_str(&format!("stages     {}\n", stages.join(", ")));
        out.push_str(&format!(
            "table      {}/{} episodes succeed on the start set (model: {}/{}); ",
            a.table.success, a.table.total, a.model.success, a.model.total
        ));
        if a.differing.is_empty() {
            out.push_str(
                "the same moves as the model in every episode (true by construction: every window they read was collected)\n",
            );
        } else {
            out.push_str(&format!(
                "{} episodes differ from the model's: {}\n",
                a.differing.len(),
                a.differing.join(", ")
            ));
        }
        if let Some(h) = &a.held_out {
            out.push_str(&format!(
                "held out   {} episodes the enumeration never ran ({}): {} differ from the model's; table {} succeed, model {}\n",
                h.episodes,
                h.what,
                h.differing.len(),
                h.table_success,
                h.model_success
            ));
            if !h.differing.is_empty() {
                let shown: Vec<&str> = h.differing.iter().take(8).map(String::as_str).collect();
                out.push_str(&format!(
                    "           differing: {}{}\n",
                    shown.join(", "),
                    if h.differing.len() > 8 { ", …" } else { "" }
                ));
            }
        }
        out.push_str(&failures(&a.table));
        if let Some(v) = &self.verification {
            out.push_str(&format!(
                "verify     every turn order from {} small starts ({} states):\n",
                v.starts.len(),
                v.states()
            ));
            for s in &v.starts {
                out.push_str(&format!(
                    "           {} {} states{}: safety {}, progress {}\n",
                    s.name,
                    s.states,
                    if s.complete { "" } else { " (incomplete)" },
                    s.safety.name(),
                    s.progress.name()
                ));
            }
        }
        out
    }

    /// The same as data.
    pub fn to_json(&self) -> String {
        let p = self.chosen();
        let e = &self.enumeration;
        let m = &self.minimised;
        let a = &self.agreement;
        let v = serde_json::json!({
            "samples": self.samples,
            "model": {
                "summary": self.model_summary.trim_end(),
                "c": p.c(), "gamma": p.gamma(), "lambda": p.lambda(),
                "select": self.select.name(),
                "loocv_errors": p.loocv_errors, "loocv_n": p.n,
            },
            "windows": e.windows.len(),
            "training_windows": e.training,
            "episodes": e.episodes,
            "states": e.states(),
            "orders": e.orders.iter().map(|o| serde_json::json!({
                "start": o.start, "states": o.report.states, "complete": o.report.complete,
            })).collect::<Vec<_>>(),
            "guard_stays": self.guard_stays,
            "guarded": self.guard_stays.is_some(),
            "rules": m.rules.len(),
            "constrained_cells": m.constrained_cells(),
            "labels": m.labels.iter().map(|l| serde_json::json!({
                "label": l.label.name(), "rules": l.cubes.len(), "on": l.on, "off": l.off,
                "candidates": l.candidates, "exact": l.exact,
            })).collect::<Vec<_>>(),
            "stages": self.stages.iter().map(|s| serde_json::json!({
                "stage": s.name, "seconds": s.time.as_secs_f64(),
            })).collect::<Vec<_>>(),
            "verify": self.verification.as_ref().map(|v| {
                serde_json::from_str::<serde_json::Value>(&v.to_json()).unwrap_or_default()
            }),
            "evaluation": {
                "table_success": a.table.success,
                "model_success": a.model.success,
                "total": a.table.total,
                "differing": a.differing,
                "held_out": a.held_out.as_ref().map(|h| serde_json::json!({
                    "what": h.what, "episodes": h.episodes, "differing": h.differing,
                    "table_success": h.table_success, "model_success": h.model_success,
                })),
                "results": serde_json::from_str::<serde_json::Value>(&a.table.to_json()).unwrap_or_default(),
            },
        });
        serde_json::to_string_pretty(&v).expect("a report serialises") + "\n"
    }
}

/// The failing episodes of the start set (not the held-out ones, which
/// have their own line): every sequential one by name, the random ones
/// counted per start. Each line says which it is, so neither reads as the
/// held-out line's.
fn failures(report: &crate::sim::EvalReport) -> String {
    use crate::sim::Scheduler;
    let mut out = String::new();
    let seq: Vec<String> = report
        .results
        .iter()
        .filter(|r| r.scheduler == Scheduler::Sequential && !r.outcome.is_success())
        .map(|r| format!("{} {}", r.world, r.outcome.name()))
        .collect();
    if !seq.is_empty() {
        out.push_str(&format!(
            "failing    on the start set, sequential: {}\n",
            seq.join(", ")
        ));
    }
    let mut random: Vec<(String, usize, usize)> = Vec::new();
    for r in report
        .results
        .iter()
        .filter(|r| r.scheduler == Scheduler::Random)
    {
        if random.last().is_none_or(|(w, _, _)| *w != r.world) {
            random.push((r.world.clone(), 0, 0));
        }
        let last = random.last_mut().expect("just pushed");
        last.2 += 1;
        if !r.outcome.is_success() {
            last.1 += 1;
        }
    }
    let failing: Vec<String> = random
        .iter()
        .filter(|(_, f, _)| *f > 0)
        .map(|(w, f, n)| format!("{w} {f}/{n}"))
        .collect();
    if !failing.is_empty() {
        out.push_str(&format!(
            "failing    on the start set, random (failed/seeds): {}\n",
            failing.join(", ")
        ));
    }
    out
}

fn param_text(p: &crate::learn::GridPoint) -> String {
    let mut parts = Vec::new();
    if let Some(c) = p.c() {
        parts.push(format!("C = {c}"));
    }
    if let Some(l) = p.lambda() {
        parts.push(format!("lambda = {l}"));
    }
    parts.push(format!("gamma = {}", p.gamma()));
    parts.join(", ")
}
