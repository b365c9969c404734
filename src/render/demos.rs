//! What `lrc demos check` prints of a training set: per demonstration its
//! counts and relabels, the totals, the conflicts drawn, and what the
//! precedence rule and the corrections left out. The training set
//! ([`crate::dataset`]) holds the data; this draws it.

use crate::dataset::{Conflict, Correction, Relabel, TrainingSet, Yield};
use crate::demo::DemoSet;
use crate::lattice::Label;

/// What `lrc demos check` prints: per demonstration its file, moves,
/// checkpoints, whether it is a cycle, labels per class and conflicts, and
/// the STAY samples relabelled by the gait-aware rule (`relabels`; empty
/// for the plain labelling); then the totals and every conflict of the
/// whole set drawn.
pub fn check_report(set: &DemoSet, ts: &TrainingSet, relabels: &[Relabel]) -> String {
    let mut out = String::new();
    for (i, d) in set.demos.iter().enumerate() {
        let counts = ts.counts_of(i);
        let cycle = match d.cycle {
            Some(s) => format!(", cycle ({}, {})", s.dx, s.dy),
            None => String::new(),
        };
        let file = set.file_of(d);
        let asked = match &file.asked {
            Some(a) => format!(", {}", a.describe()),
            None => String::new(),
        };
        out.push_str(&format!(
            "{} ({}{asked}): moves {}, checkpoints {}{cycle}, labels {}, conflicts {}\n  {}\n",
            d.name,
            file.path,
            d.moves.len(),
            d.checkpoints,
            counts.iter().sum::<usize>(),
            ts.conflicts_of(i).len(),
            format_counts(&counts)
        ));
        for r in relabels.iter().filter(|r| r.origin.demo == i) {
            let why = if r.seam {
                "the next cycle's first move"
            } else {
                "its next move"
            };
            out.push_str(&format!(
                "  move {}: the module at {} is labelled {} ({why}), not STAY\n",
                r.origin.move_index + 1,
                r.origin.at,
                r.label
            ));
        }
    }
    let counts = ts.counts();
    let conflicts = ts.conflicts();
    out.push_str(&format!(
        "total: demonstrations {}, files {}, moves {}, labels {}, relabelled {}, conflicts {}\n  {}\n",
        set.demos.len(),
        set.files.len(),
        set.demos.iter().map(|d| d.moves.len()).sum::<usize>(),
        counts.iter().sum::<usize>(),
        relabels.len(),
        conflicts.len(),
        format_counts(&counts)
    ));
    let authors: Vec<String> = ts
        .by_author(set)
        .into_iter()
        .map(|(name, n)| format!("{name} {n}"))
        .collect();
    out.push_str(&format!("labels by author: {}\n", authors.join(", ")));
    for c in &conflicts {
        out.push_str("\nconflict:\n");
        out.push_str(&conflict(ts, c));
    }
    out
}

/// The precedence rule's effect for `lrc demos check`: how many inferred
/// STAY samples yield to an explicit label of their window, the first
/// `show` of them listed (nothing when none yield).
pub fn yields_report(ts: &TrainingSet, yields: &[Yield], show: usize) -> String {
    if yields.is_empty() {
        return String::new();
    }
    let mut out = format!(
        "precedence: {} inferred STAY samples yield to an explicit label of the same window (left out)\n",
        yields.len()
    );
    for y in yields.iter().take(show) {
        out.push_str(&format!(
            "  {} move {}: STAY inferred for the module at {} yields to {} ({} move {})\n",
            ts.demos[y.origin.demo].name,
            y.origin.move_index + 1,
            y.origin.at,
            y.label,
            ts.demos[y.to.demo].name,
            y.to.move_index + 1
        ));
    }
    if yields.len() > show {
        out.push_str(&format!("  … {} more\n", yields.len() - show));
    }
    out
}

/// The corrections' effect for `lrc demos check`: how many samples a
/// `corrections` demonstration supersedes, the first `show` listed
/// (nothing when none).
pub fn corrections_report(ts: &TrainingSet, corrections: &[Correction], show: usize) -> String {
    if corrections.is_empty() {
        return String::new();
    }
    let otherwise: Vec<&Correction> = corrections.iter().filter(|c| c.was != c.label).collect();
    let mut out = format!(
        "corrections: {} samples superseded by a person's correction of their window (left out), {} of them labelled otherwise\n",
        corrections.len(),
        otherwise.len()
    );
    for c in otherwise.iter().take(show) {
        out.push_str(&format!(
            "  {} move {}: {} for the module at {} is corrected to {} ({})\n",
            ts.demos[c.origin.demo].name,
            c.origin.move_index + 1,
            c.was,
            c.origin.at,
            c.label,
            ts.demos[c.to.demo].name,
        ));
    }
    if otherwise.len() > show {
        out.push_str(&format!("  … {} more\n", otherwise.len() - show));
    }
    out
}

/// Counts per class as `STAY 14  N 1  NE 2 …`, every class shown.
pub fn format_counts(counts: &[usize; 9]) -> String {
    Label::ALL
        .iter()
        .map(|l| format!("{l} {}", counts[l.index() as usize]))
        .collect::<Vec<_>>()
        .join("  ")
}

/// A conflict drawn as its window repeated side by side, one copy per
/// label, each headed by the label and the first place it comes from.
pub fn conflict(ts: &TrainingSet, conflict: &Conflict) -> String {
    let heads: Vec<String> = conflict
        .labels
        .iter()
        .map(|(label, origins)| {
            let o = origins[0];
            let more = if origins.len() > 1 {
                format!(" +{}", origins.len() - 1)
            } else {
                String::new()
            };
            format!(
                "{label}: {} move {}{more}",
                ts.demos[o.demo].name,
                o.move_index + 1
            )
        })
        .collect();
    let width = heads
        .iter()
        .map(|h| h.chars().count())
        .max()
        .unwrap_or(0)
        .max(5)
        + 3;
    let window: Vec<String> = conflict.key.to_string().lines().map(String::from).collect();
    let mut out = String::new();
    let line = |cells: Vec<&str>| -> String {
        let mut s = String::new();
        for (i, c) in cells.iter().enumerate() {
            s.push_str(c);
            if i + 1 < cells.len() {
                s.push_str(&" ".repeat(width - c.chars().count()));
            }
        }
        s.push('\n');
        s
    };
    out.push_str(&line(heads.iter().map(String::as_str).collect()));
    for row in &window {
        out.push_str(&line(heads.iter().map(|_| row.as_str()).collect()));
    }
    out
}
