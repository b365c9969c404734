//! Generated C (`lrc emit --c`, `lrc compile --c-file`), tested for real:
//! the host's C compiler builds it warning-free under
//! `-std=c99 -Wall -Wextra -Werror -pedantic` (and stricter flags), the
//! object defines `lrc_decide` alone, holds no data and calls nothing, and
//! its decisions equal the interpreter's (`Table::controller()`) on a probe
//! of 100,000 windows (the table's episode windows, windows drawn to match
//! each rule, uniform random valid keys) for every table in `rules/`, an
//! unguarded twin, the small tables and hostile ones (names, comments and
//! meta values holding controls, bidi controls, `*/`, `/*`, `??/` and
//! backslashes, and an input path holding a newline). The generated text
//! of `rules/eastward.lr` is pinned by snapshots; `lrc emit --c` refuses
//! bad input with exit 2 and writes nothing. `examples/c-controller` is
//! built with `make` for both gaits and its episodes' traces are lrc's
//! simulator's.
//!
//! Every check runs on every shape, the chain, the lookup, the packed
//! byte string, the automaton and the sliced shape (whose
//! `lrc_decide_many` is run on batches of several sizes and compared with
//! its `lrc_decide` and the interpreter); a prefix
//! (`--prefix`) renames what the files define, and two tables so renamed
//! link into one program that decides as both interpreters.
//!
//! Without a C compiler (`cc`, or `$CC`) or `make` the tests that need them
//! say so loudly on stderr and pass; everything else still runs.

use std::path::{Path, PathBuf};
use std::process::Command;

use lrc::emit::c::{CSettings, CShape};
use lrc::rules::Table;
use lrc::runtime::{Cell, Controller, Label, WindowKey};

use crate::common::{lrc, lrc_in};

/// Windows in each table's probe, at least.
const PROBE: usize = 100_000;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn table(path: &str) -> Table {
    let source = lrc::io::read_source(&root().join(path)).unwrap();
    lrc::rules::parse(&source).unwrap()
}

fn parse(text: &str) -> Table {
    lrc::rules::parse(&lrc::Source::new("t.lr", text)).unwrap()
}

/// The C compiler (`$CC`, else `cc`), or `None` after a loud message.
pub(crate) fn cc(test: &str) -> Option<String> {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    let works = Command::new(&cc)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if works {
        Some(cc)
    } else {
        eprintln!(
            "\n!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!\n\
             !!! {test}: SKIPPED, no C compiler (`{cc}`): the emitted C was NOT\n\
             !!! compiled nor run. Install one (Debian: apt-get install gcc).\n\
             !!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!\n"
        );
        None
    }
}

/// The flags the issue names, then stricter ones firmware builds use.
pub(crate) const STRICT: &[&str] = &[
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    "-Wconversion",
    "-Wsign-conversion",
    "-Wshadow",
    "-Wstrict-prototypes",
    "-Wmissing-prototypes",
    "-Wcast-qual",
    "-Wundef",
];

pub(crate) fn run(cmd: &mut Command) -> std::process::Output {
    let out = cmd.output().expect("the command runs");
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The test's driver: keys (8 bytes little-endian each) from the file
/// `argv[1]`, one byte per decision to `argv[2]`; the name and the guard
/// flag of the header on stdout.
const DRIVER: &str = r#"#include <stdio.h>
#include <stdint.h>
#include "rules.h"

int main(int argc, char **argv)
{
    FILE *in;
    FILE *out;
    unsigned char b[8];
    if (argc != 3) {
        return 2;
    }
    in = fopen(argv[1], "rb");
    out = fopen(argv[2], "wb");
    if (in == NULL || out == NULL) {
        return 2;
    }
    while (fread(b, 1, 8, in) == 8) {
        uint64_t key = 0;
        int i;
        for (i = 7; i >= 0; i--) {
            key = (key << 8) | b[i];
        }
        fputc(lrc_decide(key), out);
    }
    fclose(in);
    if (fclose(out) != 0) {
        return 2;
    }
    fputs(LRC_RULES_NAME, stdout);
    printf("\n%d\n", LRC_RULES_GUARDED);
    return 0;
}
"#;

/// The driver of a shape with `lrc_decide_many` (the sliced one): all keys
/// of `argv[1]` read, decided by `lrc_decide_many` in batches of 1, 63, 64,
/// 65, 1000 windows and the rest, written to `argv[2]`; exit 3 when a
/// batch's label differs from `lrc_decide`'s.
const DRIVER_MANY: &str = r#"#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include "rules.h"

int main(int argc, char **argv)
{
    static const uint32_t sizes[5] = {1, 63, 64, 65, 1000};
    FILE *in;
    FILE *out;
    unsigned char b[8];
    uint64_t *keys;
    lrc_label *labels;
    uint32_t n = 0, done = 0, i, s = 0, size;
    if (argc != 3) {
        return 2;
    }
    in = fopen(argv[1], "rb");
    out = fopen(argv[2], "wb");
    keys = malloc(sizeof *keys << 20);
    labels = malloc(sizeof *labels << 20);
    if (in == NULL || out == NULL || keys == NULL || labels == NULL) {
        return 2;
    }
    while (n < (1u << 20) && fread(b, 1, 8, in) == 8) {
        uint64_t key = 0;
        int j;
        for (j = 7; j >= 0; j--) {
            key = (key << 8) | b[j];
        }
        keys[n++] = key;
    }
    while (done < n) {
        size = s < 5 ? sizes[s++] : n - done;
        if (size > n - done) {
            size = n - done;
        }
        lrc_decide_many(keys + done, labels + done, size);
        done += size;
    }
    for (i = 0; i < n; i++) {
        if (labels[i] != lrc_decide(keys[i])) {
            return 3;
        }
        fputc(labels[i], out);
    }
    fclose(in);
    if (fclose(out) != 0) {
        return 2;
    }
    free(keys);
    free(labels);
    fputs(LRC_RULES_NAME, stdout);
    printf("\n%d\n", LRC_RULES_GUARDED);
    return 0;
}
"#;

/// A small deterministic generator (splitmix64), so the probe is the same
/// on every run without a dependency.
struct Mix(u64);

impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn cell(&mut self) -> Cell {
        match self.next() % 3 {
            0 => Cell::Empty,
            1 => Cell::Module,
            _ => Cell::Obstacle,
        }
    }
}

/// The probe of `table`: the windows its episodes on 2..8 × 2..8 meet
/// (sequential and three random seeds), 1,000 windows drawn to match each
/// rule (its constrained cells as the pattern admits, the rest uniform),
/// then uniform random valid keys, at least a fifth of the probe, up to
/// [`PROBE`] windows or more.
fn probe(table: &Table) -> Vec<WindowKey> {
    let matrix = lrc::sim::RunMatrix::builder(lrc::sim::StartSet::default_rectangles())
        .sequential_and_random(3)
        .build()
        .unwrap();
    let controller = table.controller();
    let mut keys: Vec<WindowKey> =
        lrc::enumerate::episode_windows(&matrix, &[&controller], &lrc::progress::Silent)
            .into_iter()
            .collect();
    let mut mix = Mix(0x1c_2023);
    for rule in table.rules() {
        for _ in 0..1_000 {
            keys.push(WindowKey::from_fn(|c, r| {
                let drawn = mix.cell();
                match rule.pattern.get(c, r) {
                    Some(p) if !p.admits(drawn) => [Cell::Empty, Cell::Module, Cell::Obstacle]
                        .into_iter()
                        .find(|&x| p.admits(x))
                        .unwrap(),
                    _ => drawn,
                }
            }));
        }
    }
    let mut uniform = 0;
    while keys.len() < PROBE || uniform < PROBE / 5 {
        keys.push(WindowKey::from_fn(|_, _| mix.cell()));
        uniform += 1;
    }
    keys
}

/// Compiles `code` with `cc` in `dir` (strict flags, the object checked
/// with `nm` when there is one), links the driver, runs it on `table`'s
/// probe and compares every decision with the interpreter's. Returns how
/// many moves the probe decided.
fn compile_and_compare(cc: &str, dir: &Path, table: &Table, code: &lrc::emit::c::CCode) -> usize {
    std::fs::write(dir.join("rules.h"), &code.header).unwrap();
    std::fs::write(dir.join("rules.c"), &code.source).unwrap();
    std::fs::write(dir.join("driver.c"), DRIVER).unwrap();
    // The table's file alone, with every flag and at two levels.
    for opt in ["-O0", "-O2"] {
        run(Command::new(cc)
            .current_dir(dir)
            .args(STRICT)
            .args([opt, "-c", "rules.c", "-o", "rules.o"]));
    }
    let batch = code.header.contains("lrc_decide_many");
    if batch {
        defines_alone(dir, "rules.o", &["lrc_decide", "lrc_decide_many"]);
    } else {
        no_data_and_no_calls(dir);
    }
    std::fs::write(dir.join("driver_many.c"), DRIVER_MANY).unwrap();
    let driver = if batch { "driver_many.c" } else { "driver.c" };
    run(Command::new(cc).current_dir(dir).args([
        "-std=c99",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-pedantic",
        "-O2",
        "rules.c",
        driver,
        "-o",
        "probe",
    ]));
    let keys = probe(table);
    let bytes: Vec<u8> = keys.iter().flat_map(|k| k.bits().to_le_bytes()).collect();
    std::fs::write(dir.join("keys.bin"), bytes).unwrap();
    let out = run(Command::new(dir.join("probe"))
        .current_dir(dir)
        .args(["keys.bin", "labels.bin"]));
    let labels = std::fs::read(dir.join("labels.bin")).unwrap();
    assert_eq!(labels.len(), keys.len());
    let controller = table.controller();
    let mut moves = 0;
    for (key, &got) in keys.iter().zip(&labels) {
        let want = controller.decide(*key);
        assert_eq!(
            got,
            want.index(),
            "table {:?}: C decides {got}, the interpreter {want}, on\n{key}",
            table.header().name
        );
        moves += usize::from(got != 0);
    }
    // The header's name and guard flag.
    let stdout = out.stdout;
    let expected = format!(
        "{}\n{}\n",
        table.header().name,
        u8::from(table.header().guarded())
    );
    assert_eq!(String::from_utf8_lossy(&stdout), expected);
    moves
}

/// `nm rules.o`: `lrc_decide` is the only external symbol, nothing is
/// undefined (no library call, not even `memcpy`), and no symbol is data
/// or bss (no globals; read-only data, the lookup's tables, is allowed).
/// Skipped without `nm`.
fn no_data_and_no_calls(dir: &Path) {
    defines_alone(dir, "rules.o", &["lrc_decide"]);
}

/// `nm object`: `external` are its only external symbols, nothing is
/// undefined, nothing is data or bss.
fn defines_alone(dir: &Path, object: &str, external_names: &[&str]) {
    let Ok(out) = Command::new("nm").current_dir(dir).arg(object).output() else {
        eprintln!("!!! nm not found: the object's symbols are NOT checked");
        return;
    };
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut external = Vec::new();
    for line in text.lines() {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let (kind, name) = match fields[..] {
            [_, kind, name] | [kind, name] => (kind, name),
            _ => panic!("nm line {line:?}"),
        };
        assert!(
            matches!(kind, "T" | "t" | "r" | "R" | "n" | "N"),
            "symbol {name} of kind {kind}: data, bss or undefined\n{text}"
        );
        if kind.chars().all(|c| c.is_ascii_uppercase()) && kind != "N" {
            external.push(name);
        }
    }
    external.sort();
    let mut want = external_names.to_vec();
    want.sort();
    assert_eq!(external, want, "{text}");
}

/// The shapes every table's C is checked in.
fn shapes() -> [(CShape, CSettings); 5] {
    [
        CShape::Chain,
        CShape::Lookup,
        CShape::Packed,
        CShape::Automaton,
        CShape::Sliced,
    ]
    .map(|shape| (shape, CSettings::builder().shape(shape).build().unwrap()))
}

/// The C of `table` in `settings`' shape; `None` for the automaton of a
/// table whose diagram is too large, which only `rules/demos.lr` is
/// (refused with a usage error that says so).
fn generate(
    name: &str,
    table: &Table,
    settings: &CSettings,
    header: &str,
) -> Option<lrc::emit::c::CCode> {
    match lrc::emit::c::generate_with(table, name, header, settings) {
        Ok(code) => Some(code),
        Err(e) => {
            assert_eq!(settings.shape(), CShape::Automaton, "{name}: {e}");
            assert!(name.starts_with("rules/demos.lr"), "{name}: {e}");
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().contains("use --shape lookup"), "{e}");
            None
        }
    }
}

/// Whether some rule of `table` must pass the guard: a guarded table's
/// move rule whose pattern does not prove it (`Table::self_guarded`).
fn calls_the_guard(table: &Table) -> bool {
    table.header().guarded()
        && table
            .self_guarded()
            .iter()
            .zip(table.rules())
            .any(|(&proved, rule)| !proved && rule.action != Label::Stay)
}

/// The header line `meta unguarded "..."` added to a table's text.
fn unguarded(text: &str) -> String {
    text.replacen(
        "combine first match wins, no match: STAY\n",
        "combine first match wins, no match: STAY\nmeta unguarded \"a test twin\"\n",
        1,
    )
}

/// Characters C must never see raw in a comment or a string.
const HOSTILE: &str = "*/ /* ??/ ??= \u{202A}\u{202B}\u{202C}\u{202D}\u{202E} \u{2066}\u{2067}\u{2068}\u{2069} \u{7}\u{1b}\u{7f}\u{85}\u{2028}\u{2029}\u{feff} \u{d7}";

/// A hostile table: its name, file comment, meta values and rule comments
/// carry [`HOSTILE`], comments end in a backslash (a line splice in C) and
/// in `??/` (a trigraph backslash), a name in a quote and a tab; three
/// move rules and a catch-all, so that every uniform window moves north
/// unless an earlier rule or the guard says otherwise.
fn hostile_text() -> String {
    let rule = |name: &str, action: &str, rows: [&str; 5]| {
        format!(
            "\n// {name}: {HOSTILE} end\\\n// ends in a trigraph ??/\nrule {name} -> {action}\n{}",
            rows.iter().map(|r| format!("  {r}\n")).collect::<String>()
        )
    };
    let mut text = format!(
        "// {HOSTILE}\n// the comment ends in a splice \\\n// */ int injected = 1; /*\n\nlrc-rules 1\nname \"evil \\\"name\\\"\\t{HOSTILE} ??/\"\nwindow 5x5\ncombine first match wins, no match: STAY\nmeta evil \"{HOSTILE} \\\\\"\n"
    );
    text += &rule(
        "east",
        "E",
        [
            "? ? ? ? ?",
            "? ? ? ? ?",
            "? ? @ . ?",
            "? ? o o ?",
            "? ? ? ? ?",
        ],
    );
    text += &rule(
        "swing",
        "NE",
        [
            "? ? ? ? ?",
            "? ? . . ?",
            "? ? @ o ?",
            "? ? ? ? ?",
            "? ? ? ? ?",
        ],
    );
    text += &rule(
        "fall",
        "S",
        [
            "? ? ? ? ?",
            "? ? ? ? ?",
            "? x @ x ?",
            "? ? . ? ?",
            "? ? ? ? ?",
        ],
    );
    text += &rule(
        "anything",
        "N",
        [
            "? ? ? ? ?",
            "? ? ? ? ?",
            "? ? @ ? ?",
            "? ? ? ? ?",
            "? ? ? ? ?",
        ],
    );
    text
}

/// Every table the compiled C is compared on: name, table.
fn tables() -> Vec<(String, Table)> {
    let mut out = Vec::new();
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("rules"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "lr"))
        .collect();
    files.sort();
    assert!(files.len() >= 3, "{files:?}");
    for path in files {
        let shown = path.strip_prefix(root()).unwrap().display().to_string();
        out.push((shown.clone(), table(&shown)));
    }
    let eastward = std::fs::read_to_string(root().join("rules/eastward.lr")).unwrap();
    out.push(("eastward, unguarded".into(), parse(&unguarded(&eastward))));
    for small in ["no_rules", "one_rule", "overlapping"] {
        let path = format!("examples/controller/tests/tables/{small}.lr");
        out.push((path.clone(), table(&path)));
    }
    out.push(("hostile".into(), parse(&hostile_text())));
    out.push((
        "hostile, unguarded".into(),
        parse(&unguarded(&hostile_text())),
    ));
    out
}

#[test]
fn the_c_decides_as_the_interpreter_on_every_probe() {
    let Some(cc) = cc("the_c_decides_as_the_interpreter_on_every_probe") else {
        return;
    };
    let mut checked = 0;
    for (name, table) in tables() {
        for (shape, settings) in shapes() {
            let dir = tempfile::tempdir().unwrap();
            let Some(code) = generate(&name, &table, &settings, "rules.h") else {
                continue;
            };
            let moves = compile_and_compare(&cc, dir.path(), &table, &code);
            if !name.contains("no_rules") {
                assert!(moves > 0, "{name} {shape:?}: the probe never moves");
            }
            checked += 1;
        }
    }
    // Nine tables in five shapes, but the automaton of rules/demos.lr.
    assert_eq!(checked, 44);
}

#[test]
fn the_text_is_printable_ascii_and_includes_stdint_alone() {
    for ((name, table), (shape, settings)) in tables()
        .into_iter()
        .flat_map(|t| shapes().map(|s| (t.clone(), s)))
    {
        let name = format!("{name} {shape:?}");
        let Some(code) = generate(&name, &table, &settings, "rules.h") else {
            continue;
        };
        for (file, text) in [("rules.h", &code.header), ("rules.c", &code.source)] {
            for (n, line) in text.lines().enumerate() {
                assert!(
                    line.bytes().all(|b| (b' '..=b'~').contains(&b)),
                    "{name} {file}:{}: not printable ASCII: {line:?}",
                    n + 1
                );
                assert!(!line.contains("??"), "{name} {file}:{}: {line}", n + 1);
                assert!(!line.ends_with('\\'), "{name} {file}:{}: {line}", n + 1);
                if let Some(comment) = line.strip_prefix("//") {
                    assert!(
                        !comment.contains("*/") && !comment.contains("/*"),
                        "{name} {file}:{}: {line}",
                        n + 1
                    );
                }
            }
            let includes: Vec<&str> = text.lines().filter(|l| l.starts_with("#include")).collect();
            let want = if file == "rules.h" {
                ["#include <stdint.h>"]
            } else {
                ["#include \"rules.h\""]
            };
            assert_eq!(includes, want, "{name} {file}");
            // No variable at file scope: every `static` is a function or
            // a `const` table.
            for line in text.lines().filter(|l| l.starts_with("static")) {
                assert!(
                    line.ends_with(')') || line.starts_with("static const "),
                    "{name} {file}: {line}"
                );
            }
        }
        // The guard is there when a rule needs it, and only then (the
        // compiler would refuse an unused static function).
        // The automaton folds it into its tables when that is smaller.
        let folded = shape == CShape::Automaton && !code.source.contains("answer >= 128u");
        assert_eq!(
            code.source.contains("lrc_proves_connected"),
            calls_the_guard(&table) && !folded,
            "{name}"
        );
    }
    // The hand tables prove their moves in their patterns; the compiled
    // one does not always.
    assert!(!calls_the_guard(&table("rules/eastward.lr")));
    assert!(calls_the_guard(&table("rules/demos.lr")));
    // The hostile text survives, escaped, in the comments.
    let code = lrc::emit::c::generate(&parse(&hostile_text()), "hostile.lr", "rules.h");
    assert!(code
        .source
        .contains("// // *<U+002F> /<U+002A> ?<U+003F>/ ?<U+003F>= <U+202A><U+202B>"));
    assert!(code.source.contains("splice <U+005C>\n"));
    assert!(code
        .header
        .contains("#define LRC_RULES_NAME \"evil \\\"name\\\"\\011*/ /* \\?\\?/"));
}

#[test]
fn the_c_of_eastward_is_pinned() {
    let code = lrc::emit::c::generate(&table("rules/eastward.lr"), "rules/eastward.lr", "rules.h");
    insta::assert_snapshot!("eastward_c", code.source);
    insta::assert_snapshot!("eastward_h", code.header);
    let packed = CSettings::builder().shape(CShape::Packed).build().unwrap();
    let packed_code = lrc::emit::c::generate_with(
        &table("rules/eastward.lr"),
        "rules/eastward.lr",
        "rules.h",
        &packed,
    );
    insta::assert_snapshot!("eastward_packed_c", packed_code.unwrap().source);
    let automaton = CSettings::builder()
        .shape(CShape::Automaton)
        .build()
        .unwrap();
    let automaton_code = lrc::emit::c::generate_with(
        &table("rules/eastward.lr"),
        "rules/eastward.lr",
        "rules.h",
        &automaton,
    );
    insta::assert_snapshot!("eastward_automaton_c", automaton_code.unwrap().source);
    // Deterministic, and what `lrc emit --c` writes.
    let again = lrc::emit::c::generate(&table("rules/eastward.lr"), "rules/eastward.lr", "rules.h");
    assert_eq!(code, again);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rules.c");
    let (status, stdout, stderr) = lrc(&[
        "emit",
        "rules/eastward.lr",
        "--c",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!((status, stdout.as_str(), stderr.as_str()), (0, "", ""));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), code.source);
    assert_eq!(
        std::fs::read_to_string(dir.path().join("rules.h")).unwrap(),
        code.header
    );
}

#[test]
fn a_hostile_input_path_still_gives_c_that_compiles() {
    // A folder whose name holds a newline, a comment's end and start, a
    // trigraph, bidi controls and a backslash: it is in the generated
    // comments, escaped.
    let dir = tempfile::tempdir().unwrap();
    let evil = "in\nside */ /* ??/ \u{202E}gnp.exe\u{2066} back\\";
    // (Its slashes make it nested folders.)
    std::fs::create_dir_all(dir.path().join(evil)).unwrap();
    let input = Path::new(evil).join("t.lr");
    std::fs::write(dir.path().join(&input), hostile_text()).unwrap();
    let (code, _, stderr) = lrc_in(
        dir.path(),
        &["emit", input.to_str().unwrap(), "--c", "-o", "rules.c"],
    );
    assert_eq!(code, 0, "{stderr}");
    let source = std::fs::read_to_string(dir.path().join("rules.c")).unwrap();
    assert!(
        source.contains("// in<U+000A>side *<U+002F> /<U+002A> ?<U+003F>/ <U+202E>gnp.exe<U+2066> back<U+005C>/t.lr\n"),
        "{source}"
    );
    let Some(cc) = cc("a_hostile_input_path_still_gives_c_that_compiles") else {
        return;
    };
    run(Command::new(&cc)
        .current_dir(dir.path())
        .args(STRICT)
        .args(["-c", "rules.c", "-o", "rules.o"]));
}

#[test]
fn emit_c_refuses_bad_input_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let in_dir = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let (code, _, stderr) = lrc(&[
        "emit",
        "tests/bad_rules/unknown_action.lr",
        "--c",
        "-o",
        &in_dir("bad.c"),
    ]);
    assert_eq!(code, 2);
    let (_, _, fmt_stderr) = lrc(&["fmt", "tests/bad_rules/unknown_action.lr"]);
    assert_eq!(stderr, fmt_stderr, "the message `lrc fmt` gives");
    // A missing folder, a name that is not NAME.c, a name #include cannot
    // carry, no -o, a Rust shape.
    let missing = dir.path().join("no-such-folder/rules.c");
    let cases: [(Vec<String>, &str); 9] = [
        (
            vec!["-o".into(), missing.to_str().unwrap().into()],
            "does not exist",
        ),
        (
            vec!["-o".into(), in_dir("rules.txt")],
            "must be named NAME.c",
        ),
        (
            vec!["-o".into(), in_dir("my rules.c")],
            "not one `#include` carries",
        ),
        (
            vec!["-o".into(), in_dir("a\"b.c")],
            "not one `#include` carries",
        ),
        (vec![], "--output"),
        (
            vec![
                "-o".into(),
                in_dir("rules.c"),
                "--shape".into(),
                "tree".into(),
            ],
            "--shape tree and --max-depth are for --rust",
        ),
        (
            vec![
                "-o".into(),
                in_dir("rules.c"),
                "--prefix".into(),
                "9lives".into(),
            ],
            "--prefix",
        ),
        (
            vec![
                "-o".into(),
                in_dir("rules.c"),
                "--prefix".into(),
                "a-b".into(),
            ],
            "--prefix",
        ),
        (
            vec![
                "-o".into(),
                in_dir("rules.c"),
                "--prefix".into(),
                "a".repeat(25),
            ],
            "at most 24 characters",
        ),
    ];
    for (extra, message) in cases {
        let mut args: Vec<&str> = vec!["emit", "rules/eastward.lr", "--c"];
        args.extend(extra.iter().map(String::as_str));
        let (code, _, stderr) = lrc(&args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
    // The automaton of a table too large for it, in C and in Rust: what
    // it needs is said, and the lookup named.
    for target in ["--c", "--rust"] {
        let out = in_dir("demos.c");
        let (code, stdout, stderr) = lrc(&[
            "emit",
            "rules/demos.lr",
            target,
            "--shape",
            "automaton",
            "-o",
            &out,
        ]);
        assert_eq!((code, stdout.as_str()), (2, ""), "{stderr}");
        assert!(
            stderr.contains("more than the 512 states") && stderr.contains("--shape lookup"),
            "{stderr}"
        );
    }
    // A prefix is for C, and so is the packed shape.
    let (code, _, stderr) = lrc(&["emit", "rules/eastward.lr", "--rust", "--prefix", "x"]);
    assert_eq!(code, 2, "{stderr}");
    let (code, stdout, stderr) = lrc(&["emit", "rules/eastward.lr", "--rust", "--shape", "packed"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--shape packed is for --c"), "{stderr}");
    assert!(stdout.is_empty());
    // --rust and --c together: one target at a time.
    let (code, _, _) = lrc(&[
        "emit",
        "rules/eastward.lr",
        "--c",
        "--rust",
        "-o",
        &in_dir("x.c"),
    ]);
    assert_eq!(code, 2);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing written"
    );
}

/// `examples/c-controller`, built with `make` from each gait's table (the
/// C generated by this `lrc`), walks as lrc's simulator does: the same
/// trace, move for move, and the same outcome, moves and rounds.
#[test]
fn the_c_controller_example_builds_with_make_and_walks_as_the_simulator() {
    let name = "the_c_controller_example_builds_with_make_and_walks_as_the_simulator";
    let Some(cc) = cc(name) else {
        return;
    };
    if !Command::new("make")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
    {
        eprintln!("\n!!! {name}: SKIPPED, no `make`: examples/c-controller was NOT built\n");
        return;
    }
    let example = root().join("examples/c-controller");
    for rules in ["rules/eastward.lr", "rules/demos.lr"] {
        let out = tempfile::tempdir().unwrap();
        let rules_path = root().join(rules);
        run(Command::new("make")
            .current_dir(&example)
            .arg(format!("CC={cc}"))
            .arg(format!("LRC={}", env!("CARGO_BIN_EXE_lrc")))
            .arg(format!("RULES={}", rules_path.display()))
            .arg(format!("OUT={}", out.path().display())));
        for (rows, cols) in [(2, 2), (3, 3), (2, 5), (4, 3), (3, 6)] {
            let c_trace = run(Command::new(out.path().join("c-controller"))
                .args([rows.to_string(), cols.to_string()]))
            .stdout;
            let c_trace = String::from_utf8(c_trace).unwrap();
            let trace_file = out.path().join("trace.jsonl");
            let rect = format!("{rows}x{cols}");
            let (code, _, stderr) = lrc(&[
                "sim",
                rules,
                "--rect",
                &rect,
                "--trace",
                trace_file.to_str().unwrap(),
            ]);
            assert!(code == 0 || code == 1, "{stderr}");
            let sim = std::fs::read_to_string(&trace_file).unwrap();
            let sim_lines: Vec<&str> = sim.lines().collect();
            let c_lines: Vec<&str> = c_trace.lines().collect();
            let (c_end, c_moves) = c_lines.split_last().unwrap();
            let (sim_end, sim_moves) = sim_lines[1..].split_last().unwrap();
            assert_eq!(c_moves, sim_moves, "{rules} {rect}: the traces differ");
            let c_end: serde_json::Value = serde_json::from_str(c_end).unwrap();
            let sim_end: serde_json::Value = serde_json::from_str(sim_end).unwrap();
            for field in ["outcome", "moves", "rounds"] {
                assert_eq!(c_end[field], sim_end[field], "{rules} {rect}: {field}");
            }
            assert!(!c_moves.is_empty(), "{rules} {rect}: no move");
        }
    }
}

/// A driver that decides every key (8 bytes little-endian each) of
/// `argv[1]` with both tables, one byte each per decision to `argv[2]`.
const TWO_TABLES: &str = r#"#include <stdio.h>
#include <stdint.h>
#include "east.h"
#include "demos.h"

int main(int argc, char **argv)
{
    FILE *in;
    FILE *out;
    unsigned char b[8];
    east_label e;
    demos_label d;
    if (argc != 3) {
        return 2;
    }
    in = fopen(argv[1], "rb");
    out = fopen(argv[2], "wb");
    if (in == NULL || out == NULL) {
        return 2;
    }
    while (fread(b, 1, 8, in) == 8) {
        uint64_t key = 0;
        int i;
        for (i = 7; i >= 0; i--) {
            key = (key << 8) | b[i];
        }
        e = east_decide(key);
        d = demos_decide(key);
        fputc(e, out);
        fputc(d, out);
    }
    fclose(in);
    if (fclose(out) != 0) {
        return 2;
    }
    printf("%s %d %s %d %d %d\n", EAST_RULES_NAME, EAST_RULES_GUARDED, DEMOS_RULES_NAME,
        DEMOS_RULES_GUARDED, EAST_NE, DEMOS_STAY);
    return 0;
}
"#;

/// `lrc emit --c --prefix`: two tables, one a chain and one a lookup, each
/// with its own prefix, compile into one program (both headers included in
/// one file, both objects linked), and each decides as its interpreter on
/// the other's probe and its own.
#[test]
fn two_prefixed_tables_link_into_one_program() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let east = path("east.c");
    let demos = path("demos.c");
    for args in [
        vec![
            "emit",
            "rules/eastward.lr",
            "--c",
            "--prefix",
            "east",
            "-o",
            &east,
        ],
        vec![
            "emit",
            "rules/demos.lr",
            "--c",
            "--shape",
            "lookup",
            "--prefix",
            "demos",
            "-o",
            &demos,
        ],
    ] {
        let (code, _, stderr) = lrc(&args);
        assert_eq!(code, 0, "{stderr}");
    }
    let header = std::fs::read_to_string(dir.path().join("demos.h")).unwrap();
    for name in [
        "#ifndef DEMOS_RULES_H",
        "typedef uint8_t demos_label;",
        "#define DEMOS_STAY ((demos_label)0)",
        "#define DEMOS_RULES_NAME \"compiled\"",
        "demos_label demos_decide(uint64_t window);",
    ] {
        assert!(header.contains(name), "{name}\n{header}");
    }
    assert!(
        !header.contains("lrc_") && !header.contains("LRC_"),
        "{header}"
    );
    let source = std::fs::read_to_string(&demos).unwrap();
    assert!(!source.contains("lrc_") && !source.contains("LRC_"));
    let Some(cc) = cc("two_prefixed_tables_link_into_one_program") else {
        return;
    };
    std::fs::write(dir.path().join("driver.c"), TWO_TABLES).unwrap();
    for file in ["east", "demos"] {
        run(Command::new(&cc)
            .current_dir(dir.path())
            .args(STRICT)
            .args([
                "-O2",
                "-c",
                &format!("{file}.c"),
                "-o",
                &format!("{file}.o"),
            ]));
        defines_alone(
            dir.path(),
            &format!("{file}.o"),
            &[&format!("{file}_decide")],
        );
    }
    run(Command::new(&cc).current_dir(dir.path()).args([
        "-std=c99",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-pedantic",
        "-O2",
        "driver.c",
        "east.o",
        "demos.o",
        "-o",
        "both",
    ]));
    let (east_table, demos_table) = (table("rules/eastward.lr"), table("rules/demos.lr"));
    let mut keys = probe(&east_table);
    keys.extend(probe(&demos_table));
    let bytes: Vec<u8> = keys.iter().flat_map(|k| k.bits().to_le_bytes()).collect();
    std::fs::write(dir.path().join("keys.bin"), bytes).unwrap();
    let out = run(Command::new(dir.path().join("both"))
        .current_dir(dir.path())
        .args(["keys.bin", "labels.bin"]));
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        "eastward 1 compiled 1 2 0\n"
    );
    let labels = std::fs::read(dir.path().join("labels.bin")).unwrap();
    assert_eq!(labels.len(), 2 * keys.len());
    let (east_c, demos_c) = (east_table.controller(), demos_table.controller());
    let mut moves = [0, 0];
    for (key, got) in keys.iter().zip(labels.chunks(2)) {
        assert_eq!(got[0], east_c.decide(*key).index(), "eastward on\n{key}");
        assert_eq!(got[1], demos_c.decide(*key).index(), "demos on\n{key}");
        moves[0] += usize::from(got[0] != 0);
        moves[1] += usize::from(got[1] != 0);
    }
    assert!(moves[0] > 0 && moves[1] > 0, "{moves:?}");
}

/// Line breaks: a table can never hold one in its name, a rule's name or
/// a comment (the model refuses it, so neither a `.lr` file nor a program
/// can make one; a line break in the input path is
/// `a_hostile_input_path_still_gives_c_that_compiles`). The line and
/// paragraph separators and NEL it does accept, with bidi controls, `*/`,
/// `??/` and a final backslash, in a name and a comment made through the
/// API, give printable ASCII C that compiles, in every shape and with a
/// prefix.
#[test]
fn line_breaks_are_refused_and_line_separators_give_c_that_compiles() {
    use lrc::rules::{Header, Pattern, Rule};
    let pattern = Pattern::from_picture([
        "? ? ? ? ?",
        "? ? ? ? ?",
        "? ? @ . ?",
        "? ? o o ?",
        "? ? ? ? ?",
    ])
    .unwrap();
    let east = |comment: &str| Rule::new("east", pattern, Label::E).with_comment([comment]);
    for broken in ["line\nbreak", "carriage\rreturn"] {
        assert!(Table::new(Header::new(broken), vec![east("fine")]).is_err());
        assert!(Table::new(Header::new("fine"), vec![east(broken)]).is_err());
        let named = Rule::new(broken, pattern, Label::E);
        assert!(Table::new(Header::new("fine"), vec![named]).is_err());
    }
    let evil = "line\u{2028}sep\u{85}nel\u{2029} */ /* ??/ \u{202e}\u{2066} end\\";
    let built = Table::new(Header::new(evil), vec![east(evil)]).unwrap();
    let cc = cc("line_breaks_are_refused_and_line_separators_give_c_that_compiles");
    for (shape, _) in shapes() {
        let settings = CSettings::builder()
            .shape(shape)
            .prefix("evil")
            .build()
            .unwrap();
        let code = lrc::emit::c::generate_with(&built, evil, "evil.h", &settings).unwrap();
        for text in [&code.header, &code.source] {
            for line in text.lines() {
                assert!(line.bytes().all(|b| (b' '..=b'~').contains(&b)), "{line:?}");
                assert!(!line.ends_with('\\') && !line.contains("??"), "{line:?}");
            }
        }
        assert!(code
            .source
            .contains("// // line<U+2028>sep<U+0085>nel<U+2029> *<U+002F>"));
        assert!(code
            .header
            .contains("#define EVIL_RULES_NAME \"line\\342\\200\\250sep"));
        let Some(cc) = &cc else { continue };
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("evil.h"), &code.header).unwrap();
        std::fs::write(dir.path().join("evil.c"), &code.source).unwrap();
        run(Command::new(cc)
            .current_dir(dir.path())
            .args(STRICT)
            .args(["-c", "evil.c", "-o", "evil.o"]));
        if shape == CShape::Sliced {
            defines_alone(dir.path(), "evil.o", &["evil_decide", "evil_decide_many"]);
        } else {
            defines_alone(dir.path(), "evil.o", &["evil_decide"]);
        }
    }
}
