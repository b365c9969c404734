//! The committed flat-floor demonstrations (`demos/east-*.demo`): they
//! check, their replay and their training set are pinned by snapshots, and
//! the LIBSVM form reads back to the same pairs. (`demos/obstacle-4x4.demo`
//! is pinned in `courses.rs`.)

use std::fmt::Write;
use std::path::PathBuf;

use lrc::dataset::{read_libsvm, write_json, write_libsvm, TrainingSet};
use lrc::demo::{draw, DemoSet};
use lrc::lattice::{Pos, World};
use lrc::Source;

use crate::common::lrc;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The flat-floor demonstrations of `demos/`, with paths shown relative to
/// the crate (the obstacle demonstration is tested in `courses.rs`).
fn demos() -> DemoSet {
    let flat = [
        "demos/east-4x4.demo",
        "demos/east-narrow.demo",
        "demos/east-small.demo",
    ];
    let mut set = lrc::demo::load(&flat.map(|f| root().join(f))).expect("demos/ checks");
    for f in &mut set.files {
        let rel = PathBuf::from(&f.path);
        f.path = rel.strip_prefix(root()).unwrap().display().to_string();
    }
    set
}

/// The replay as text: each demonstration's start, its moves and its end.
fn replay_text(set: &DemoSet) -> String {
    let mut out = String::new();
    for f in &set.files {
        writeln!(out, "file {} sha256 {}", f.path, f.sha256).unwrap();
    }
    for d in &set.demos {
        writeln!(
            out,
            "\ndemo {} (file {}, {} checkpoints)",
            d.name, d.file, d.checkpoints
        )
        .unwrap();
        out.push_str(&draw(&d.start, &d.names));
        for (i, m) in d.moves.iter().enumerate() {
            writeln!(
                out,
                "{:>2}. {} {} {} -> {}  (line {})",
                i + 1,
                m.module,
                m.dir,
                m.from,
                m.to,
                m.location.line
            )
            .unwrap();
        }
        let last = d.moves.last().map_or(&d.start, |m| &m.after);
        out.push_str(&draw(last, &std::collections::BTreeMap::new()));
    }
    out
}

#[test]
fn each_rectangle_ends_one_whole_column_east_as_the_same_rectangle() {
    let set = demos();
    let mut sides = Vec::new();
    for d in &set.demos {
        let end = &d.moves.last().expect("the demonstration moves").after;
        let (lo, hi) = d.start.bounds().unwrap();
        let (rows, cols) = ((hi.y - lo.y + 1) as u32, (hi.x - lo.x + 1) as u32);
        assert_eq!(d.start, World::rectangle(rows, cols), "{}", d.name);
        let shifted = World::new(
            true,
            d.start.modules().iter().map(|p: &Pos| p.offset(1, 0)),
            [],
        )
        .unwrap();
        assert_eq!(end, &shifted, "{} ends one column east", d.name);
        sides.push((rows, cols));
    }
    sides.sort();
    assert_eq!(sides, [(2, 2), (2, 3), (3, 2), (3, 3), (4, 4)]);
}

#[test]
fn only_outer_modules_move_and_the_inner_ones_stay() {
    for d in &demos().demos {
        let (lo, hi) = d.start.bounds().unwrap();
        let inner = |p: Pos| lo.x < p.x && p.x < hi.x && lo.y < p.y && p.y < hi.y;
        for m in &d.moves {
            assert!(!inner(m.from), "{}: {} moves from inside", d.name, m.module);
            assert!(!inner(m.to), "{}: {} moves inside", d.name, m.module);
        }
        // The movers are named; everything drawn `o` stays where it is.
        let end = &d.moves.last().unwrap().after;
        let movers: Vec<Pos> = d.names.values().copied().collect();
        for p in d.start.modules().iter().filter(|p| !movers.contains(p)) {
            assert!(end.modules().contains(p), "{}: {p} moved", d.name);
        }
    }
}

#[test]
fn the_replay_is_pinned() {
    insta::assert_snapshot!(replay_text(&demos()));
}

#[test]
fn the_training_set_is_pinned() {
    let set = demos();
    let labelled = lrc::dataset::LabelledSet::new(&set);
    let (ts, relabels) = (labelled.training_set(), labelled.relabels());
    insta::assert_snapshot!(
        "report",
        lrc::render::demos::check_report(&set, ts, relabels)
    );
    insta::assert_snapshot!("libsvm", write_libsvm(ts));
    // JSON of the smallest demonstration only: the schema, readable.
    let small = DemoSet {
        files: set.files.clone(),
        demos: set
            .demos
            .iter()
            .filter(|d| d.name == "east-2x2")
            .cloned()
            .collect(),
    };
    insta::assert_snapshot!("json_2x2", write_json(&TrainingSet::from_demos(&small)));
}

#[test]
fn libsvm_reads_back_to_the_same_pairs() {
    let ts = TrainingSet::from_demos(&demos());
    let text = write_libsvm(&ts);
    let back = read_libsvm(&Source::new("samples.libsvm", text)).unwrap();
    let pairs: Vec<_> = ts.samples.iter().map(|s| (s.label, s.key)).collect();
    assert_eq!(back, pairs);
}

#[test]
fn demos_check_exits_0_and_prints_the_report() {
    let (code, out, err) = lrc(&["demos", "check", "demos/"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("east-2x2 (demos/east-small.demo): moves 6"),
        "{out}"
    );
    assert!(
        out.contains("obstacle-4x4 (demos/obstacle-4x4.demo): moves 184"),
        "{out}"
    );
    // The repair teacher's lessons (`demos/taught/flat/`).
    assert!(
        out.contains("taught-1-1 (demos/taught/flat/round-01.demo): moves 0, "),
        "{out}"
    );
    // Labels counted by who wrote them, told by the files' headers.
    assert!(
        out.contains("\nlabels by author: people 864, builtin:repair (round 1) 11, builtin:repair (round 2) 6\n"),
        "{out}"
    );
    assert!(out.contains("\ntotal: demonstrations "), "{out}");
    assert!(out.contains("\nprecedence: "), "{out}");
}

#[test]
fn samples_to_stdout_and_to_a_file_are_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    for format in ["libsvm", "json"] {
        let (code, stdout, err) = lrc(&["samples", "demos/", "--format", format]);
        assert_eq!(code, 0, "{err}");
        let file = dir.path().join(format!("s.{format}"));
        let file_arg = file.display().to_string();
        let (code, printed, err) = lrc(&["samples", "demos/", "--format", format, "-o", &file_arg]);
        assert_eq!(code, 0, "{err}");
        assert!(printed.is_empty(), "-o writes the file, not stdout");
        assert_eq!(
            std::fs::read(&file).unwrap(),
            stdout.as_bytes(),
            "{format}: the file holds exactly what stdout shows"
        );
    }
    let (_, stdout, _) = lrc(&["samples", "demos/"]);
    let (_, again, _) = lrc(&[
        "samples",
        "demos/east-4x4.demo",
        "demos/east-narrow.demo",
        "demos/east-small.demo",
        "demos/obstacle-4x4.demo",
        "demos/taught",
    ]);
    assert_eq!(again, stdout, "files given one by one in the same order");
}

#[test]
fn the_parsed_demonstrations_are_pinned() {
    // The syntax layer's view of the 2×2 demonstration: words with offsets.
    let path = root().join("demos/east-small.demo");
    let source = Source::new(
        "demos/east-small.demo",
        std::fs::read_to_string(path).unwrap(),
    );
    let asts = lrc::syntax::demo::parse_demo_file(&source).unwrap().demos;
    let names: Vec<_> = asts.iter().map(|d| d.name.text.as_str()).collect();
    assert_eq!(names, ["east-2x2", "east-3x3"]);
    insta::assert_debug_snapshot!(asts[0]);
}
