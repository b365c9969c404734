//! Generated Rust (`lrc emit --rust`, `lrc compile --rust`): snapshots of
//! the modules for the hand-written gait and for the table compiled from
//! `demos/`, byte-identical on a second run, laid out exactly as rustfmt
//! lays them out, and bad input refused with exit 2 and nothing written;
//! and the runtime's `Motion::plan` (the label as a move to actuate) is the
//! model's local rules.
//! That the code decides as the interpreter does is the example
//! controller's test (`examples/controller/tests/agree.rs`), which links
//! it.

use std::path::Path;
use std::process::{Command, Stdio};

use lrc::emit::rust::{RustSettings, Shape};

use crate::common;
use crate::common::lrc;

fn table(path: &str) -> lrc::rules::Table {
    let source = lrc::io::read_source(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
    lrc::rules::parse(&source).unwrap()
}

/// The module of `table` (every shape these tests take fits).
fn generate(table: &lrc::rules::Table, origin: &str, settings: &RustSettings) -> String {
    lrc::emit::rust::generate(table, origin, settings).expect("the shape fits the table")
}

fn chain() -> RustSettings {
    RustSettings::builder().shape(Shape::Chain).build().unwrap()
}

fn tree() -> RustSettings {
    RustSettings::builder().shape(Shape::Tree).build().unwrap()
}

fn lookup() -> RustSettings {
    RustSettings::builder()
        .shape(Shape::Lookup)
        .build()
        .unwrap()
}

fn automaton() -> RustSettings {
    RustSettings::builder()
        .shape(Shape::Automaton)
        .build()
        .unwrap()
}

fn sliced() -> RustSettings {
    RustSettings::builder()
        .shape(Shape::Sliced)
        .build()
        .unwrap()
}

fn tree3() -> RustSettings {
    RustSettings::builder()
        .shape(Shape::Tree)
        .max_depth(3)
        .build()
        .unwrap()
}

#[test]
fn the_generated_modules_are_pinned() {
    let eastward = table("rules/eastward.lr");
    // The chain is the default shape.
    assert_eq!(RustSettings::default().shape(), Shape::Chain);
    insta::assert_snapshot!(
        "eastward_tree",
        generate(&eastward, "rules/eastward.lr", &tree())
    );
    insta::assert_snapshot!(
        "eastward_chain",
        generate(&eastward, "rules/eastward.lr", &chain())
    );
    insta::assert_snapshot!(
        "eastward_lookup",
        generate(&eastward, "rules/eastward.lr", &lookup())
    );
    insta::assert_snapshot!(
        "eastward_automaton",
        generate(&eastward, "rules/eastward.lr", &automaton())
    );
    insta::assert_snapshot!(
        "eastward_sliced",
        generate(&eastward, "rules/eastward.lr", &sliced())
    );
    let demos = table("rules/demos.lr");
    insta::assert_snapshot!("demos_chain", generate(&demos, "rules/demos.lr", &chain()));
    // The compiled table's tree is too long to read as a snapshot; pin
    // its size and its opening instead.
    let demos_tree = generate(&demos, "rules/demos.lr", &tree());
    let decide = &demos_tree[demos_tree.find("pub fn decide").unwrap()..];
    insta::assert_snapshot!(
        "demos_tree_opening",
        decide.lines().take(40).collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn generation_is_deterministic() {
    for path in ["rules/eastward.lr", "rules/demos.lr"] {
        let t = table(path);
        for settings in [tree(), tree3(), chain(), lookup(), sliced()] {
            assert_eq!(generate(&t, path, &settings), generate(&t, path, &settings));
        }
    }
    let east = table("rules/eastward.lr");
    assert_eq!(
        generate(&east, "rules/eastward.lr", &automaton()),
        generate(&east, "rules/eastward.lr", &automaton())
    );
    let args = [
        "emit",
        "rules/eastward.lr",
        "--rust",
        "--shape",
        "automaton",
    ];
    let (code, a, _) = lrc(&args);
    assert_eq!(code, 0);
    assert_eq!(a, generate(&east, "rules/eastward.lr", &automaton()));
    assert!(a.contains(
        "// Shape of `decide`: a layered decision diagram, one table load per 8-bit chunk of the key."
    ));
    let (code, a, _) = lrc(&["emit", "rules/eastward.lr", "--rust"]);
    assert_eq!(code, 0);
    let (_, b, _) = lrc(&["emit", "rules/eastward.lr", "--rust"]);
    assert_eq!(a, b);
    assert_eq!(
        a,
        generate(
            &table("rules/eastward.lr"),
            "rules/eastward.lr",
            &RustSettings::default()
        )
    );
    let (code, t, _) = lrc(&["emit", "rules/eastward.lr", "--rust", "--shape", "tree"]);
    assert_eq!(code, 0);
    assert_eq!(
        t,
        generate(&table("rules/eastward.lr"), "rules/eastward.lr", &tree())
    );
    let args = [
        "emit",
        "rules/demos.lr",
        "--rust",
        "--shape",
        "tree",
        "--max-depth",
        "3",
    ];
    let (code, t3, _) = lrc(&args);
    assert_eq!(code, 0);
    assert_eq!(
        t3,
        generate(&table("rules/demos.lr"), "rules/demos.lr", &tree3())
    );
    assert!(t3.contains(
        "// Shape of `decide`: a decision tree over the cells the rules test, at most 3 deep."
    ));
    let args = ["emit", "rules/demos.lr", "--rust", "--shape", "lookup"];
    let (code, l, _) = lrc(&args);
    assert_eq!(code, 0);
    assert_eq!(
        l,
        generate(&table("rules/demos.lr"), "rules/demos.lr", &lookup())
    );
}

/// rustfmt's layout of `code`, or `None` when rustfmt is not installed.
fn rustfmt(code: &str) -> Option<String> {
    let mut child = Command::new("rustfmt")
        .args(["--edition", "2021", "--emit", "stdout"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .ok()?;
    use std::io::Write;
    child.stdin.take()?.write_all(code.as_bytes()).ok()?;
    let out = child.wait_with_output().ok()?;
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(String::from_utf8(out.stdout).unwrap())
}

#[test]
fn the_code_is_laid_out_as_rustfmt_lays_it_out() {
    let one_rule = "lrc-rules 1\nname \"one\"\nwindow 5x5\ncombine first match wins, no match: STAY\n\nrule anything -> N\n  ? ? ? ? ?\n  ? ? ? ? ?\n  ? ? @ ? ?\n  ? ? ? ? ?\n  ? ? ? ? ?\n";
    let none = "lrc-rules 1\nname \"none\"\nwindow 5x5\ncombine first match wins, no match: STAY\n";
    let small: Vec<lrc::rules::Table> = [one_rule, none]
        .iter()
        .map(|t| lrc::rules::parse(&lrc::Source::new("t.lr", *t)).unwrap())
        .collect();
    let mut checked = 0;
    for (t, path) in [
        (table("rules/eastward.lr"), "rules/eastward.lr"),
        (table("rules/demos.lr"), "rules/demos.lr"),
        (
            table("rules/eastward-obstacles.lr"),
            "rules/eastward-obstacles.lr",
        ),
        (small[0].clone(), "one.lr"),
        (small[1].clone(), "none.lr"),
    ] {
        for settings in [tree(), tree3(), chain(), lookup(), automaton(), sliced()] {
            if settings.shape() == Shape::Automaton && path == "rules/demos.lr" {
                // Too large for the shape (tests/it/emit_c.rs: refused).
                continue;
            }
            let code = generate(&t, path, &settings);
            let Some(formatted) = rustfmt(&code) else {
                eprintln!("rustfmt is not installed; layout not checked");
                return;
            };
            let first_difference = formatted
                .lines()
                .zip(code.lines())
                .find(|(a, b)| a != b)
                .map(|(a, b)| format!("rustfmt: {a}\nlrc:     {b}"));
            assert!(
                formatted == code,
                "{path} {:?} is not rustfmt's layout\n{}",
                settings.shape(),
                first_difference.unwrap_or_default()
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 29);
}

#[test]
fn emit_writes_the_module_and_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("eastward.rs");
    let o = out.to_str().unwrap();
    let (code, stdout, stderr) = lrc(&["emit", "rules/eastward.lr", "--rust", "-o", o]);
    assert_eq!((code, stdout.as_str(), stderr.as_str()), (0, "", ""));
    assert!(std::fs::read_to_string(&out)
        .unwrap()
        .contains("pub fn decide(key: WindowKey) -> Label"));
    // A file that does not parse: located, exit 2, nothing written.
    let bad = dir.path().join("bad.rs");
    let (code, _, stderr) = lrc(&[
        "emit",
        "tests/bad_rules/unknown_action.lr",
        "--rust",
        "-o",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    let (_, _, fmt_stderr) = lrc(&["fmt", "tests/bad_rules/unknown_action.lr"]);
    assert_eq!(stderr, fmt_stderr, "the message `lrc fmt` gives");
    assert!(
        stderr.starts_with("tests/bad_rules/unknown_action.lr:"),
        "{stderr}"
    );
    assert!(!bad.exists());
    // An output folder that does not exist: exit 2, nothing written.
    let missing = dir.path().join("no-such-folder/eastward.rs");
    let (code, _, stderr) = lrc(&[
        "emit",
        "rules/eastward.lr",
        "--rust",
        "-o",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("does not exist"), "{stderr}");
    assert!(!missing.parent().unwrap().exists());
    // Without --rust the command does not know what to make.
    let (code, _, _) = lrc(&["emit", "rules/eastward.lr"]);
    assert_eq!(code, 2);
    // A depth is for a tree, and at least 1; nothing is written.
    for bad_depth in [
        &["--max-depth", "3"][..],
        &["--shape", "tree", "--max-depth", "0"],
    ] {
        let never = dir.path().join("never.rs");
        let mut args = vec![
            "emit",
            "rules/eastward.lr",
            "--rust",
            "-o",
            never.to_str().unwrap(),
        ];
        args.extend_from_slice(bad_depth);
        let (code, _, stderr) = lrc(&args);
        assert_eq!(code, 2, "{bad_depth:?}: {stderr}");
        assert!(stderr.contains("depth"), "{stderr}");
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "only eastward.rs"
    );
}

proptest::proptest! {
    /// The runtime's `Motion::plan` allows a move exactly when the model's
    /// local rules (`lattice::check_local`) do, and its helpers are the
    /// cells those rules ask for.
    #[test]
    fn motion_plan_is_the_local_rules(
        cells in proptest::collection::vec(0u8..3, 25),
        label in 0u8..9,
    ) {
        use lrc::runtime::{Cell, Label, Motion, WindowKey};
        let cell = |v: u8| match v { 0 => Cell::Empty, 1 => Cell::Module, _ => Cell::Obstacle };
        let key = WindowKey::from_fn(|c, r| cell(cells[5 * c + r]));
        let label = Label::from_index(label).unwrap();
        let at = |dx: i32, dy: i32| key.at(dx, dy).unwrap();
        let planned = Motion::plan(label, key);
        let local = lrc::lattice::check_local(at, label);
        if label == Label::Stay {
            proptest::prop_assert_eq!(planned, Ok(Motion::Stay));
        } else {
            proptest::prop_assert_eq!(planned.is_ok(), local.is_ok(), "{}\n{:?}", key, label);
        }
        let of = |l: Label| { let (dx, dy) = l.delta(); at(dx, dy) };
        match planned {
            Ok(Motion::Slide { toward, along }) => {
                let (dx, dy) = toward.delta();
                let (ex, ey) = along.delta();
                proptest::prop_assert_eq!(of(along), Cell::Module);
                proptest::prop_assert_eq!(at(dx + ex, dy + ey), Cell::Module);
            }
            Ok(Motion::Pivot { pivot, through, .. }) => {
                proptest::prop_assert_eq!(of(pivot), Cell::Module);
                proptest::prop_assert_eq!(of(through), Cell::Empty);
            }
            _ => {}
        }
    }
}

/// A table whose comments, name and meta values carry every kind of
/// character that could break a Rust comment: the bidirectional controls
/// rustc refuses (`text_direction_codepoint_in_comment`), other control
/// characters, line and paragraph separators, a byte-order mark, and text
/// that looks like code or comment delimiters.
fn hostile_table() -> String {
    let mut text = String::from("// file \u{202e}comment\u{2066} */ /* fn x() {}\n");
    text.push_str(
        "// \u{0b}\u{0c}\u{1b}[31m\u{7f}\u{85}\u{2028}\u{2029}\u{feff}\u{200e}\u{061c}\n",
    );
    text.push_str("lrc-rules 1\nname \"evil \u{202b}name\u{2069}\"\nwindow 5x5\ncombine first match wins, no match: STAY\n");
    text.push_str(
        "meta note \"tab\\there \u{202d}\u{202a}\u{202c}\u{2067}\u{2068} \\\\ \\\" end\"\n\n",
    );
    for (i, c) in [
        '\u{202a}', '\u{202b}', '\u{202c}', '\u{202d}', '\u{202e}', '\u{2066}', '\u{2067}',
        '\u{2068}', '\u{2069}',
    ]
    .iter()
    .enumerate()
    {
        text.push_str(&format!(
            "// rule {i}: {c}reversed{c} \\u{{202e}} // /// //! */\nrule r{i} -> N\n  ? ? ? ? ?\n  ? ? ? ? ?\n  ? o @ ? ?\n  ? ? ? ? ?\n  ? ? ? ? ?\n\n"
        ));
    }
    text
}

/// Every accepted table gives a module that compiles: hostile comments and
/// hostile file names (a line break followed by code, a carriage return,
/// bidirectional controls) end up escaped in comments, never as code. The
/// modules, written by `lrc emit --rust` in both shapes, are checked by
/// `cargo check` in a small crate that depends on `lrc-runtime` alone.
#[test]
fn hostile_tables_and_paths_give_modules_that_compile() {
    let dir = tempfile::tempdir().unwrap();
    let tables = dir.path().join("tables");
    std::fs::create_dir(&tables).unwrap();
    let text = hostile_table();
    let table = lrc::rules::parse(&lrc::Source::new("t.lr", text.as_str()));
    assert!(table.is_ok(), "the hostile table is accepted: {table:?}");
    let names = [
        "plain.lr",
        "new\nfn injected() {}\n.lr",
        "cr\rfn injected_too() {}\r.lr",
        "bidi\u{202e}\u{2066}.lr",
        "tab\tnul\u{1b}.lr",
    ];
    let krate = dir.path().join("krate");
    std::fs::create_dir_all(krate.join("src")).unwrap();
    let mut lib = String::new();
    let mut modules = 0;
    for name in names {
        std::fs::write(tables.join(name), &text).unwrap();
        for shape in ["chain", "tree", "lookup", "sliced"] {
            let out = krate.join("src").join(format!("m{modules}.rs"));
            let (code, stdout, stderr) = common::lrc_in(
                &tables,
                &[
                    "emit",
                    name,
                    "--rust",
                    "--shape",
                    shape,
                    "-o",
                    out.to_str().unwrap(),
                ],
            );
            assert_eq!((code, stdout.as_str()), (0, ""), "{name:?}: {stderr}");
            let module = std::fs::read_to_string(&out).unwrap();
            // Everything before the first `use` is comment.
            for line in module.lines().take_while(|l| !l.starts_with("use ")) {
                assert!(
                    line.is_empty() || line.starts_with("// ") || line == "//",
                    "{name:?}: a line of the preamble is not a comment: {line:?}"
                );
            }
            assert!(!module.contains("\r"), "{name:?}");
            assert!(
                module.contains("\\u{202e}"),
                "{name:?}: the escape is shown"
            );
            lib.push_str(&format!("pub mod m{modules};\n"));
            modules += 1;
        }
    }
    std::fs::write(krate.join("src/lib.rs"), lib).unwrap();
    let runtime = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/lrc-runtime");
    std::fs::write(
        krate.join("Cargo.toml"),
        format!(
            "[package]\nname = \"hostile\"\nversion = \"0.0.0\"\nedition = \"2021\"\n\n[dependencies]\nlrc-runtime = {{ path = {:?}, default-features = false }}\n\n[workspace]\n",
            runtime.display().to_string()
        ),
    )
    .unwrap();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let out = Command::new(cargo)
        .args(["check", "--offline", "--quiet"])
        .current_dir(&krate)
        .env("CARGO_TARGET_DIR", dir.path().join("target"))
        .env_remove("RUSTFLAGS")
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "the generated modules do not compile:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
