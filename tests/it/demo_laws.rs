//! Laws of the demonstration layer, checked on random input: the checker
//! and the readers never panic, a drawn world reads back as itself, and the LIBSVM form of
//! any window reads back as that window.

use lrc::dataset::{read_libsvm, write_libsvm, Origin, Sample, TrainingSet};
use lrc::demo::{check_source, draw};
use lrc::lattice::{Cell, Label, Pos, WindowKey, World};
use lrc::Source;
use proptest::prelude::*;

/// Text made of the language's own pieces, so that random input gets deep
/// into the grammar and the checker instead of failing on the first byte.
fn demo_text() -> impl Strategy<Value = String> {
    let piece = prop_oneof![
        Just("demo d\n"),
        Just("start\n"),
        Just("check\n"),
        Just("end\n"),
        Just("  "),
        Just("\n"),
        Just("// c\n"),
        Just("o"),
        Just("A"),
        Just("B"),
        Just("."),
        Just("#"),
        Just("="),
        Just("==\n"),
        Just("A NE\n"),
        Just("B S\n"),
        Just("A X\n"),
        Just("é"),
    ];
    proptest::collection::vec(piece, 0..40).prop_map(|v| v.concat())
}

fn world() -> impl Strategy<Value = World> {
    proptest::collection::vec(0u8..4, 20).prop_map(|cells| {
        let mut modules = Vec::new();
        let mut obstacles = Vec::new();
        for (i, c) in cells.into_iter().enumerate() {
            let p = Pos::new((i % 5) as i32, (i / 5) as i32);
            match c {
                0 | 1 => modules.push(p),
                2 => obstacles.push(p),
                _ => {}
            }
        }
        World::new(true, modules, obstacles).expect("disjoint by construction")
    })
}

proptest! {
    #[test]
    fn the_checker_never_panics(text in demo_text()) {
        // Ok or a located error; a panic fails the test.
        if let Err(e) = check_source(&Source::new("r.demo", text), 0) {
            prop_assert!(e.to_string().starts_with("r.demo:"), "{e}");
        }
    }

    #[test]
    fn world_files_and_libsvm_never_panic(text in demo_text(), libsvm in "[0-9 :#\n.-]{0,60}") {
        if let Err(e) = lrc::demo::load_world(&Source::new("r.world", text)) {
            prop_assert!(e.to_string().starts_with("r.world:"), "{e}");
        }
        if let Err(e) = read_libsvm(&Source::new("r.libsvm", libsvm)) {
            prop_assert!(e.to_string().starts_with("r.libsvm:"), "{e}");
        }
    }

    #[test]
    fn a_drawn_world_reads_back_as_itself(w in world()) {
        let picture = draw(&w, &Default::default());
        let indented: String = picture.lines().map(|l| format!("    {l}\n")).collect();
        let text = format!("demo w\n  start\n{indented}end\n");
        match check_source(&Source::new("w.demo", text), 0) {
            Ok(demos) => {
                // The picture starts at x = 0 and at the row above the floor,
                // which the generated worlds may leave empty: compare shifted.
                let (lo, _) = w.bounds().unwrap();
                let shift = |p: &Pos| p.offset(-lo.x.min(0), 0);
                let want: Vec<Pos> = w.modules().iter().map(shift).collect();
                let got: Vec<Pos> = demos[0].start.modules().iter().copied().collect();
                prop_assert_eq!(got, want);
                prop_assert_eq!(demos[0].start.obstacles(), w.obstacles());
            }
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(
                    !w.is_connected() || w.modules().is_empty(),
                    "a connected world was refused: {}", msg
                );
            }
        }
    }

    #[test]
    fn libsvm_round_trips_every_window(
        cells in proptest::collection::vec(0u8..3, 25),
        label in 0u8..9,
    ) {
        let key = WindowKey::from_fn(|c, r| match cells[5 * c + r] {
            0 => Cell::Empty,
            1 => Cell::Module,
            _ => Cell::Obstacle,
        });
        let label = Label::from_index(label).unwrap();
        let set = TrainingSet {
            samples: vec![Sample { key, label, origin: Origin { demo: 0, move_index: 0, at: Pos::new(0, 0) } }],
            demos: vec![],
            files: vec![],
        };
        let back = read_libsvm(&Source::new("s", write_libsvm(&set))).unwrap();
        prop_assert_eq!(back, vec![(label, key)]);
    }
}
