//! The training set: labelled 5×5 windows from replayed demonstrations,
//! exactly as `MODEL.md` ("Demonstrations and labels") says.
//!
//! For each move: the mover's window before the move, labelled with the
//! move's direction; then, after the move, one STAY sample for every module
//! in the 8-neighbourhood of the cell the mover left (other than the mover),
//! with its window after the move, in position order. A key design decision
//! is that nothing is merged or dropped: a window that occurs with
//! different labels is a [`Conflict`] that is reported and kept, and every
//! sample remembers its [`Origin`], so a learner's mistake can be traced back
//! to the move that taught it. This module never reads files: it takes a
//! [`DemoSet`] or a [`Source`](crate::Source) and returns values and text.

mod episodes;
mod json;
mod libsvm;

use std::collections::BTreeMap;

use crate::demo::{DemoFile, DemoSet};
use crate::lattice::{Label, Pos, WindowKey};

pub use episodes::{episode_samples, EPISODE_SIDES};
pub use json::write_json;
pub use libsvm::{libsvm_text, read_libsvm, write_libsvm};

/// Where a sample comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Origin {
    /// Index into [`TrainingSet::demos`].
    pub demo: usize,
    /// The move (0-based) that gave the sample.
    pub move_index: usize,
    /// The module whose window this is, where it was when sampled.
    pub at: Pos,
}

/// One labelled window.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sample {
    pub key: WindowKey,
    pub label: Label,
    pub origin: Origin,
}

/// A demonstration as the training set remembers it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DemoInfo {
    pub name: String,
    /// Index into [`TrainingSet::files`].
    pub file: usize,
    pub moves: usize,
}

/// A window that occurs with more than one label.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Conflict {
    pub key: WindowKey,
    /// Each label it occurs with and where, labels in numeric order.
    pub labels: BTreeMap<Label, Vec<Origin>>,
}

/// The samples of a set of demonstrations, with their provenance.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TrainingSet {
    /// Demonstration by demonstration, move by move: the move's sample
    /// first, then its STAY samples.
    pub samples: Vec<Sample>,
    pub demos: Vec<DemoInfo>,
    pub files: Vec<DemoFile>,
}

/// A STAY sample the gait-aware labelling gives the move its module makes
/// next instead (see [`TrainingSet::from_demos`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Relabel {
    pub origin: Origin,
    /// The move the module makes next.
    pub label: Label,
    /// Whether that move is the next cycle's first (the seam of a `cycle`).
    pub seam: bool,
}

impl TrainingSet {
    /// The samples of every move of every demonstration, labelled as
    /// `MODEL.md` says with one exception, the gait-aware rule: a module
    /// in the 8-neighbourhood of the vacated cell that is itself the next
    /// mover gets the label of its next move instead of STAY. Its window is
    /// exactly the window of that next move (nothing happens in between),
    /// so STAY would contradict the demonstration itself. The next move of a
    /// demonstration's last move is the next cycle's first move when the
    /// demonstration declares `cycle` (its end is its start translated, so
    /// the window is that of the first move): this is the seam of a
    /// periodic gait, where the plain rule teaches "stop" exactly where the
    /// gait goes on.
    pub fn from_demos(set: &DemoSet) -> TrainingSet {
        Self::build(set, true).0
    }

    /// The samples labelled exactly as `MODEL.md` says: every neighbour of
    /// the vacated cell STAY, cycles or not (the "before" of
    /// `lrc demos check --plain`).
    pub fn from_demos_plain(set: &DemoSet) -> TrainingSet {
        Self::build(set, false).0
    }

    /// The STAY samples that [`TrainingSet::from_demos`] relabels, in
    /// sample order.
    pub fn relabels(set: &DemoSet) -> Vec<Relabel> {
        Self::build(set, true).1
    }

    fn build(set: &DemoSet, gait_aware: bool) -> (TrainingSet, Vec<Relabel>) {
        let mut samples = Vec::new();
        let mut relabels = Vec::new();
        for (d, demo) in set.demos.iter().enumerate() {
            let mut decisions = demo.decisions.iter().peekable();
            for (i, mv) in demo.moves.iter().enumerate() {
                // Decisions written before this move.
                while let Some(st) = decisions.next_if(|st| st.after_moves <= i) {
                    samples.push(decision_sample(d, st));
                }
                samples.push(Sample {
                    key: mv.before.window(mv.from),
                    label: mv.dir,
                    origin: Origin {
                        demo: d,
                        move_index: i,
                        at: mv.from,
                    },
                });
                let next = if gait_aware { demo.next_move(i) } else { None };
                let around = Label::DIRECTIONS.map(|l| mv.from.step(l));
                let mut stayers: Vec<Pos> = around
                    .into_iter()
                    .filter(|&p| p != mv.to && mv.after.modules().contains(&p))
                    .collect();
                stayers.sort();
                for p in stayers {
                    let origin = Origin {
                        demo: d,
                        move_index: i,
                        at: p,
                    };
                    let label = match next {
                        Some((at, dir)) if at == p => {
                            relabels.push(Relabel {
                                origin,
                                label: dir,
                                seam: i + 1 == demo.moves.len(),
                            });
                            dir
                        }
                        _ => Label::Stay,
                    };
                    samples.push(Sample {
                        key: mv.after.window(p),
                        label,
                        origin,
                    });
                }
            }
            samples.extend(decisions.map(|st| decision_sample(d, st)));
        }
        let ts = TrainingSet {
            samples,
            demos: set
                .demos
                .iter()
                .map(|d| DemoInfo {
                    name: d.name.clone(),
                    file: d.file,
                    moves: d.moves.len(),
                })
                .collect(),
            files: set.files.clone(),
        };
        (ts, relabels)
    }

    /// Samples per class, indexed by label number.
    pub fn counts(&self) -> [usize; 9] {
        counts(self.samples.iter())
    }

    /// Samples per class of one demonstration.
    pub fn counts_of(&self, demo: usize) -> [usize; 9] {
        counts(self.samples.iter().filter(|s| s.origin.demo == demo))
    }

    /// The windows that occur with different labels, by key.
    pub fn conflicts(&self) -> Vec<Conflict> {
        conflicts(self.samples.iter())
    }

    /// The conflicts within one demonstration.
    pub fn conflicts_of(&self, demo: usize) -> Vec<Conflict> {
        conflicts(self.samples.iter().filter(|s| s.origin.demo == demo))
    }

    /// A conflict drawn as its window repeated side by side, one copy per
    /// label, each headed by the label and the first place it comes from.
    pub fn render_conflict(&self, conflict: &Conflict) -> String {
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
                    self.demos[o.demo].name,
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
}

/// The sample of a decision line (`A decides NE`).
fn decision_sample(demo: usize, st: &crate::demo::Decision) -> Sample {
    Sample {
        key: st.key,
        label: st.label,
        origin: Origin {
            demo,
            move_index: st.after_moves,
            at: st.at,
        },
    }
}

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
        out.push_str(&format!(
            "{} ({}): moves {}, checkpoints {}{cycle}, labels {}, conflicts {}\n  {}\n",
            d.name,
            set.file_of(d).path,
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
    for c in &conflicts {
        out.push_str("\nconflict:\n");
        out.push_str(&ts.render_conflict(c));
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

fn counts<'a>(samples: impl Iterator<Item = &'a Sample>) -> [usize; 9] {
    let mut out = [0; 9];
    for s in samples {
        out[s.label.index() as usize] += 1;
    }
    out
}

fn conflicts<'a>(samples: impl Iterator<Item = &'a Sample>) -> Vec<Conflict> {
    let mut by_key: BTreeMap<WindowKey, BTreeMap<Label, Vec<Origin>>> = BTreeMap::new();
    for s in samples {
        by_key
            .entry(s.key)
            .or_default()
            .entry(s.label)
            .or_default()
            .push(s.origin);
    }
    by_key
        .into_iter()
        .filter(|(_, labels)| labels.len() > 1)
        .map(|(key, labels)| Conflict { key, labels })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demo::check_source;
    use crate::Source;

    fn set(text: &str) -> TrainingSet {
        let demos = check_source(&Source::new("t.demo", text), 0).unwrap();
        TrainingSet::from_demos(&DemoSet {
            files: vec![],
            demos,
        })
    }

    #[test]
    fn a_move_gives_its_window_and_stay_for_the_neighbours_of_the_vacated_cell() {
        // A (0,1) moves NE to (1,2); the vacated cell's 8-neighbourhood holds
        // B (0,0), C (1,1), D (1,0); A itself (now at (1,2)) is left out.
        let ts = set("demo sq\nstart\n AC\n BD\n ==\nA NE\nend\n");
        let got: Vec<_> = ts.samples.iter().map(|s| (s.label, s.origin.at)).collect();
        assert_eq!(
            got,
            [
                (Label::NE, Pos::new(0, 1)),
                (Label::Stay, Pos::new(0, 0)),
                (Label::Stay, Pos::new(1, 0)),
                (Label::Stay, Pos::new(1, 1)),
            ]
        );
        assert_eq!(
            ts.samples[0].key.to_string(),
            ".....\n.....\n..@o.\n..oo.\n#####"
        );
        // C's window after the move: A is now north of it.
        assert_eq!(
            ts.samples[3].key.to_string(),
            ".....\n..o..\n..@..\n.oo..\n#####"
        );
        assert_eq!(ts.counts()[0], 3);
        assert_eq!(ts.counts()[Label::NE.index() as usize], 1);
    }

    const CYCLE_2X2: &str =
        "demo sq\nstart\n AC\n BD\n ==\nA NE\nA SE\nA S\nB N\nB NE\nB SE\ncycle\nend\n";

    #[test]
    fn the_seam_of_a_cycle_is_labelled_from_the_next_cycle() {
        let ts = set(CYCLE_2X2);
        let demos = check_source(&Source::new("t.demo", CYCLE_2X2), 0).unwrap();
        let set_ = DemoSet {
            files: vec![],
            demos,
        };
        // C at (1, 1) starts the next cycle as A started this one: after
        // the last move its window is the first move's, and it moves NE.
        let relabels = TrainingSet::relabels(&set_);
        assert_eq!(relabels.len(), 1);
        let r = relabels[0];
        assert_eq!((r.origin.move_index, r.origin.at), (5, Pos::new(1, 1)));
        assert_eq!((r.label, r.seam), (Label::NE, true));
        let seam = ts.samples.iter().find(|s| s.origin == r.origin).unwrap();
        assert_eq!(seam.label, Label::NE);
        assert_eq!(seam.key, ts.samples[0].key, "the first move's window");
        assert!(ts.conflicts().is_empty());
        // The plain labelling keeps STAY there, which is the conflict.
        let plain = TrainingSet::from_demos_plain(&set_);
        assert_eq!(plain.conflicts().len(), 1);
        assert_eq!(plain.samples.len(), ts.samples.len());
        // Without `cycle` nothing is relabelled.
        let no_cycle = CYCLE_2X2.replace("cycle\n", "");
        assert_eq!(set(&no_cycle).conflicts().len(), 1);
    }

    #[test]
    fn a_stay_sample_of_the_next_mover_takes_its_move() {
        // A slides N along the east column; B below it is a neighbour of
        // the vacated cell and moves N next, in the window it was sampled
        // in, so STAY there would contradict the demonstration.
        let ts = set("demo col\nstart\n .o\n Ao\n Bo\n oo\n ==\nA N\nB N\nend\n");
        let b = ts
            .samples
            .iter()
            .find(|s| s.origin.move_index == 0 && s.origin.at == Pos::new(0, 2))
            .unwrap();
        assert_eq!(b.label, Label::N);
        assert!(ts.conflicts().is_empty());
    }

    #[test]
    fn conflicts_are_reported_and_kept() {
        // Back and forth: the same windows recur with the same labels, which
        // is no conflict; a sample relabelled by hand makes one.
        let ts = set("demo sq\nstart\n AC\n BD\n ==\nA NE\nA SW\nA NE\nend\n");
        let c = ts.conflicts();
        assert!(c.is_empty(), "{c:?}");
        let mut ts = ts;
        let mut s = ts.samples[1];
        s.label = Label::E;
        ts.samples.push(s);
        let c = ts.conflicts();
        assert_eq!(c.len(), 1);
        assert_eq!(
            c[0].labels.keys().copied().collect::<Vec<_>>(),
            [Label::Stay, Label::E]
        );
        assert_eq!(ts.samples.len(), 11, "kept");
        let drawn = ts.render_conflict(&c[0]);
        assert!(
            drawn.starts_with("STAY: sq move 1 +1   E: sq move 1\n...o.                ...o.\n"),
            "{drawn:?}"
        );
        assert_eq!(drawn.lines().count(), 6);
    }
}
