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
//! [`DemoSet`] or a [`Source`](crate::Source) and returns values; what
//! `lrc demos check` prints of them is drawn by [`crate::render::demos`].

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

/// A STAY sample the labelling convention infers for a bystander that
/// yields to an explicit label of the same window (see
/// [`TrainingSet::from_demos`]): it is left out of the training set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Yield {
    /// The inferred STAY sample's origin.
    pub origin: Origin,
    pub key: WindowKey,
    /// The explicit label it yields to, and where that label is written
    /// (the first such sample).
    pub label: Label,
    pub to: Origin,
}

/// A sample that a person's correction (a `corrections` demonstration)
/// supersedes: it is left out of the training set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Correction {
    /// The superseded sample's origin and label.
    pub origin: Origin,
    pub key: WindowKey,
    pub was: Label,
    /// The correction's label and where it is written (the first
    /// correction of the window).
    pub label: Label,
    pub to: Origin,
}

/// What a sample is, for the precedence rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// The STAY the convention infers for a neighbour of a vacated cell.
    InferredStay,
    /// A move a person wrote (or the gait-aware rule's next move).
    Move,
    /// A decision: `A decides L`, or a move of a `decisions only`
    /// demonstration (each of its labels is the mover's own decision).
    Decision,
    /// A label of a `corrections` demonstration.
    Correction,
}

/// A demonstration set labelled once, by the rules of
/// [`TrainingSet::from_demos`]: the training set and what the labelling
/// did on the way (the STAY samples the gait-aware rule relabelled, the
/// inferred STAY samples that yield, the samples a correction
/// supersedes), so that every question about it is answered from one
/// labelling.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LabelledSet {
    set: TrainingSet,
    /// Per sample of `set`: whether it is an inferred STAY.
    inferred: Vec<bool>,
    /// Per demonstration: whether people wrote it ([`DemoSet::by_people`]).
    by_people: Vec<bool>,
    relabels: Vec<Relabel>,
    yields: Vec<Yield>,
    corrections: Vec<Correction>,
}

impl LabelledSet {
    /// Labels `demos` (see [`TrainingSet::from_demos`]).
    pub fn new(demos: &DemoSet) -> LabelledSet {
        TrainingSet::build(demos, true)
    }

    /// The samples.
    pub fn training_set(&self) -> &TrainingSet {
        &self.set
    }

    pub fn into_training_set(self) -> TrainingSet {
        self.set
    }

    /// The STAY samples the gait-aware rule relabels, in sample order.
    pub fn relabels(&self) -> &[Relabel] {
        &self.relabels
    }

    /// The inferred STAY samples left out because an explicit label of
    /// the same window says otherwise, in sample order.
    pub fn yields(&self) -> &[Yield] {
        &self.yields
    }

    /// The samples left out because a `corrections` demonstration labels
    /// their window, in sample order.
    pub fn corrections(&self) -> &[Correction] {
        &self.corrections
    }

    /// The windows people label at all, explicitly or by an inferred STAY
    /// (the rest of the set's windows only a teacher labels).
    pub fn people_keys(&self) -> std::collections::BTreeSet<WindowKey> {
        self.set
            .samples
            .iter()
            .filter(|s| self.by_people[s.origin.demo])
            .map(|s| s.key)
            .collect()
    }

    /// The windows people label explicitly: by a move made in them (or
    /// the gait-aware rule's next move) or a decision, not only by an
    /// inferred STAY.
    pub fn explicit_keys(&self) -> std::collections::BTreeSet<WindowKey> {
        self.set
            .samples
            .iter()
            .zip(&self.inferred)
            .filter(|(s, &inf)| !inf && self.by_people[s.origin.demo])
            .map(|(s, _)| s.key)
            .collect()
    }
}

impl TrainingSet {
    /// The samples of every move of every demonstration, labelled as
    /// `MODEL.md` says with three exceptions.
    ///
    /// - The gait-aware rule: a module in the 8-neighbourhood of the
    ///   vacated cell that is itself the next mover gets the label of its
    ///   next move instead of STAY. Its window is exactly the window of that
    ///   next move (nothing happens in between), so STAY would contradict
    ///   the demonstration itself. The next move of a demonstration's last
    ///   move is the next cycle's first move when the demonstration declares
    ///   `cycle` (its end is its start translated, so the window is that of
    ///   the first move): this is the seam of a periodic gait, where the
    ///   plain rule teaches "stop" exactly where the gait goes on.
    /// - `decisions only` demonstrations infer no STAY at all: every label
    ///   they give is written out (a move labels its mover, a decision its
    ///   module).
    /// - Precedence: an inferred STAY (the convention's guess that a
    ///   bystander stays) yields to a decision about the same window
    ///   anywhere in the set (`A decides L`, or a move of a `decisions
    ///   only` demonstration) when that decision is not STAY and no
    ///   decision of that window says STAY; the STAY sample is left out. A
    ///   move a person wrote is never overridden, and does not override a
    ///   person's inferred STAY either (measured: letting the narrow
    ///   rectangles' moves override the squares' STAYs takes the gait from
    ///   49 to 23 of 49 rectangles): explicit disagreements stay conflicts.
    /// - Corrections: a label of a `corrections` demonstration (a person's
    ///   reviewed correction, such as accepting a teacher's answer where
    ///   their own demonstration said otherwise) supersedes every other
    ///   label of its window, moves included; the superseded samples are
    ///   left out. Corrections that disagree with each other stay
    ///   conflicts.
    pub fn from_demos(set: &DemoSet) -> TrainingSet {
        LabelledSet::new(set).into_training_set()
    }

    /// The samples labelled exactly as `MODEL.md` says: every neighbour of
    /// the vacated cell STAY, cycles or not, `decisions only` or not, and
    /// no precedence (the "before" of `lrc demos check --plain`).
    pub fn from_demos_plain(set: &DemoSet) -> TrainingSet {
        Self::build(set, false).set
    }

    /// [`LabelledSet::yields`] of `set`, for a caller with that one
    /// question (several questions: build one [`LabelledSet`]).
    pub fn yields(set: &DemoSet) -> Vec<Yield> {
        LabelledSet::new(set).yields
    }

    /// [`LabelledSet::explicit_keys`] of `set`, for a caller with that one
    /// question (several questions: build one [`LabelledSet`]).
    pub fn explicit_keys(set: &DemoSet) -> std::collections::BTreeSet<WindowKey> {
        LabelledSet::new(set).explicit_keys()
    }

    /// How many samples each author gave ([`DemoSet::author_name`]), people
    /// first, then the teachers in name order.
    pub fn by_author(&self, set: &DemoSet) -> Vec<(String, usize)> {
        let mut counts: BTreeMap<(bool, String), usize> = BTreeMap::new();
        for s in &self.samples {
            let name = set.author_name(s.origin.demo);
            *counts.entry((name != "people", name)).or_default() += 1;
        }
        counts.into_iter().map(|((_, n), c)| (n, c)).collect()
    }

    fn build(set: &DemoSet, gait_aware: bool) -> LabelledSet {
        let mut samples = Vec::new();
        // What each sample is: an inferred STAY (a bystander's), a move or
        // another inferred label, or a decision.
        let mut kinds = Vec::new();
        let mut relabels = Vec::new();
        for (d, demo) in set.demos.iter().enumerate() {
            let mut decisions = demo.decisions.iter().peekable();
            for (i, mv) in demo.moves.iter().enumerate() {
                // Decisions written before this move.
                while let Some(st) = decisions.next_if(|st| st.after_moves <= i) {
                    samples.push(decision_sample(d, st));
                    kinds.push(decision_kind(demo));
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
                if gait_aware && demo.decisions_only {
                    kinds.push(decision_kind(demo));
                    continue;
                }
                kinds.push(Kind::Move);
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
                    kinds.push(if label == Label::Stay {
                        Kind::InferredStay
                    } else {
                        Kind::Move
                    });
                }
            }
            for st in decisions {
                samples.push(decision_sample(d, st));
                kinds.push(decision_kind(demo));
            }
        }
        let mut corrections = Vec::new();
        if gait_aware {
            // The first correction of each corrected window.
            let mut corrected: BTreeMap<WindowKey, (Label, Origin)> = BTreeMap::new();
            for (s, &kind) in samples.iter().zip(&kinds) {
                if kind == Kind::Correction {
                    corrected.entry(s.key).or_insert((s.label, s.origin));
                }
            }
            corrections = leave_out(&mut samples, &mut kinds, |s, kind| {
                match corrected.get(&s.key) {
                    Some(&(label, to)) if kind != Kind::Correction => Some(Correction {
                        origin: s.origin,
                        key: s.key,
                        was: s.label,
                        label,
                        to,
                    }),
                    _ => None,
                }
            });
        }
        let mut yields = Vec::new();
        if gait_aware {
            // Per window decided anywhere: whether a decision says STAY,
            // and the first decision that does not.
            let mut decided: BTreeMap<WindowKey, (bool, Option<(Label, Origin)>)> = BTreeMap::new();
            for (s, &kind) in samples.iter().zip(&kinds) {
                if !matches!(kind, Kind::Decision | Kind::Correction) {
                    continue;
                }
                let e = decided.entry(s.key).or_insert((false, None));
                if s.label == Label::Stay {
                    e.0 = true;
                } else if e.1.is_none() {
                    e.1 = Some((s.label, s.origin));
                }
            }
            yields = leave_out(&mut samples, &mut kinds, |s, kind| {
                match decided.get(&s.key) {
                    Some(&(false, Some((label, to)))) if kind == Kind::InferredStay => Some(Yield {
                        origin: s.origin,
                        key: s.key,
                        label,
                        to,
                    }),
                    _ => None,
                }
            });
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
        LabelledSet {
            set: ts,
            inferred: kinds.iter().map(|&k| k == Kind::InferredStay).collect(),
            by_people: (0..set.demos.len()).map(|d| set.by_people(d)).collect(),
            relabels,
            yields,
            corrections,
        }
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
}

/// Leaves out the samples (and their kinds) for which `why` says why, in
/// order, and returns those reasons.
fn leave_out<T>(
    samples: &mut Vec<Sample>,
    kinds: &mut Vec<Kind>,
    mut why: impl FnMut(&Sample, Kind) -> Option<T>,
) -> Vec<T> {
    let mut reasons = Vec::new();
    let mut kept = Vec::with_capacity(samples.len());
    let mut kept_kinds = Vec::with_capacity(kinds.len());
    for (s, kind) in samples.drain(..).zip(kinds.drain(..)) {
        match why(&s, kind) {
            Some(r) => reasons.push(r),
            None => {
                kept.push(s);
                kept_kinds.push(kind);
            }
        }
    }
    *samples = kept;
    *kinds = kept_kinds;
    reasons
}

/// The kind of a demonstration's decisions (and of its moves when it is
/// `decisions only`).
fn decision_kind(demo: &crate::demo::Demonstration) -> Kind {
    if demo.corrections {
        Kind::Correction
    } else {
        Kind::Decision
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
        let relabels = LabelledSet::new(&set_).relabels().to_vec();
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
    fn a_decisions_only_demonstration_labels_its_movers_and_decisions_alone() {
        let text = "demo sq\ndecisions only\nstart\n AC\n BD\n ==\nB decides STAY\nA NE\nend\n";
        let ts = set(text);
        let got: Vec<_> = ts.samples.iter().map(|s| (s.label, s.origin.at)).collect();
        assert_eq!(
            got,
            [(Label::Stay, Pos::new(0, 0)), (Label::NE, Pos::new(0, 1))]
        );
        // The same moves without the line: the convention's three STAYs.
        let plain = set(&text.replace("decisions only\n", ""));
        assert_eq!(plain.samples.len(), 5);
    }

    #[test]
    fn a_correction_supersedes_every_other_label_of_its_window() {
        let people = "demo p\nstart\n AEF\n BCD\n ===\nA NE\nend\n";
        let correct = |dir: &str| format!("demo c\ncorrections\nstart\n AEF\n BCD\n ===\nA decides {dir}\nend\n");
        let load = |texts: &[String]| {
            let mut demos = Vec::new();
            for (i, t) in texts.iter().enumerate() {
                demos.extend(check_source(&Source::new(format!("{i}.demo"), t.as_str()), i).unwrap());
            }
            DemoSet { files: vec![], demos }
        };
        let plain = set(people);
        let both = load(&[people.to_string(), correct("STAY")]);
        let labelled = LabelledSet::new(&both);
        let ts = labelled.training_set().clone();
        let corrections = labelled.corrections().to_vec();
        // The person's NE move is superseded, nothing else.
        assert_eq!(corrections.len(), 1, "{corrections:?}");
        let c = corrections[0];
        assert_eq!((c.was, c.label, c.origin.demo, c.to.demo), (Label::NE, Label::Stay, 0, 1));
        assert_eq!(c.key, plain.samples[0].key);
        assert_eq!(ts.samples.len(), plain.samples.len());
        assert!(ts.samples.iter().all(|s| s.key != c.key || s.origin.demo == 1));
        assert!(ts.conflicts().is_empty());
        // Still a window people label explicitly: never taught.
        assert!(labelled.explicit_keys().contains(&c.key));
        let report = crate::render::demos::corrections_report(&ts, &corrections, 5);
        assert!(report.contains("1 samples superseded") && report.contains("NE for the module"), "{report}");
        // Without the precedence rules the two labels are a conflict.
        assert_eq!(TrainingSet::from_demos_plain(&both).conflicts().len(), 1);
        // Two corrections that disagree stay a conflict; the move is gone.
        let three = load(&[people.to_string(), correct("STAY"), correct("NE")]);
        let ts = TrainingSet::from_demos(&three);
        assert_eq!(ts.conflicts().len(), 1);
        assert!(ts.samples.iter().all(|s| s.key != c.key || s.origin.demo > 0));
    }

    #[test]
    fn an_inferred_stay_yields_to_a_decision_and_a_move_never_does() {
        // A 3-wide top row: A at the west end of the top row moves NE; its
        // neighbours get the convention's STAY. A second demonstration
        // starts in the world after that move and decides, for one of them,
        // a legal move in that very window.
        let people = "demo p\nstart\n AEF\n BCD\n ===\nA NE\nend\n";
        let p = check_source(&Source::new("p.demo", people), 0).unwrap();
        let after = p[0].moves[0].after.clone();
        let stayers: Vec<Sample> = set(people)
            .samples
            .into_iter()
            .filter(|s| s.label == Label::Stay)
            .collect();
        let (who, dir) = stayers
            .iter()
            .find_map(|s| {
                Label::DIRECTIONS
                    .into_iter()
                    .find(|&d| crate::lattice::check_move(&after, s.origin.at, d).is_ok())
                    .map(|d| (s.origin.at, d))
            })
            .expect("a neighbour of the vacated cell can move");
        let names = BTreeMap::from([('X', who)]);
        let picture: String = crate::demo::draw(&after, &names)
            .lines()
            .map(|l| format!(" {l}\n"))
            .collect();
        let decided = format!("demo d\nstart\n{picture}X decides {dir}\nend\n");
        let load = |second: &str| {
            let mut demos = p.clone();
            demos.extend(check_source(&Source::new("d.demo", second), 1).unwrap());
            DemoSet {
                files: vec![],
                demos,
            }
        };
        let both = load(&decided);
        let labelled = LabelledSet::new(&both);
        let ts = labelled.training_set();
        let yields = labelled.yields();
        assert_eq!(yields.len(), 1, "{yields:?}");
        assert_eq!((yields[0].origin.at, yields[0].label), (who, dir));
        assert_eq!(yields[0].to.demo, 1);
        assert!(ts.conflicts().is_empty());
        assert_eq!(ts.samples.len(), set(people).samples.len());
        // The plain labelling keeps the STAY: a conflict.
        assert_eq!(TrainingSet::from_demos_plain(&both).conflicts().len(), 1);
        // A person's move in that window does not override the STAY.
        let moved = decided.replace(" decides ", " ");
        let both = load(&moved);
        assert!(TrainingSet::yields(&both).is_empty());
        assert_eq!(TrainingSet::from_demos(&both).conflicts().len(), 1);
        assert!(TrainingSet::explicit_keys(&both).contains(&yields[0].key));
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
        let drawn = crate::render::demos::conflict(&ts, &c[0]);
        assert!(
            drawn.starts_with("STAY: sq move 1 +1   E: sq move 1\n...o.                ...o.\n"),
            "{drawn:?}"
        );
        assert_eq!(drawn.lines().count(), 6);
    }
}
