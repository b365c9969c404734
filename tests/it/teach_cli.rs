//! The teaching commands through the binary: `lrc demos record` writes a
//! demonstration that checks, `lrc teach` finds failures, writes stubs and
//! taught demonstrations (refusing a non-empty folder and a teacher that
//! does not load, exit 2, nothing written), proposes corrections for a
//! person to review, and `lrc compile` gives a guarded
//! table `lrc check` finds no hazard in.

use crate::common::lrc;

/// The small, fast settings every teach run here uses.
const SMALL: [&str; 8] = [
    "--rect",
    "2..3x2..3",
    "--seeds",
    "2",
    "--c",
    "1000",
    "--gamma",
    "0.05",
];

#[test]
fn a_recorded_episode_is_a_demonstration_that_checks() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("roll.demo");
    let o = out.to_str().unwrap();
    let (code, stdout, stderr) = lrc(&[
        "demos",
        "record",
        "rules/eastward.lr",
        "--rect",
        "3x3",
        "-o",
        o,
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("outcome: success"), "{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with(
            "// Recorded by `lrc demos record`: an episode of rules/eastward.lr on 3x3"
        ),
        "{text}"
    );
    assert!(
        text.contains("demo 3x3-sequential\n  start\n    ADG\n    BEH\n    CFI\n    ===\n  A NE\n"),
        "{text}"
    );
    let (code, stdout, _) = lrc(&["demos", "check", o]);
    assert_eq!(code, 0);
    // 123 moves of the hand-written gait on a 3×3 (README).
    assert!(stdout.contains("moves 123"), "{stdout}");
    // A controller that does not load: exit 2, nothing written.
    let bad = dir.path().join("bad.demo");
    let (code, _, stderr) = lrc(&[
        "demos",
        "record",
        "nope.txt",
        "--rect",
        "3x3",
        "-o",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(!bad.exists());
}

#[test]
fn stubs_are_written_once_and_never_over_a_full_folder() {
    let dir = tempfile::tempdir().unwrap();
    let stubs = dir.path().join("stubs");
    let s = stubs.to_str().unwrap();
    // The squares alone (no two-column demonstration but the 2×2): the
    // table fails on some of these starts.
    let mut args = vec!["teach", "tests/fixtures/learn/demos", "--stubs", s];
    args.extend(SMALL);
    let (code, stdout, stderr) = lrc(&args);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(stdout.contains("wrote "), "{stdout}");
    let mut names: Vec<_> = std::fs::read_dir(&stubs)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert!(!names.is_empty());
    let first = std::fs::read_to_string(stubs.join(&names[0])).unwrap();
    assert!(first.contains("// The failure: "), "{first}");
    assert!(first.contains("  // your moves here\nend\n"), "{first}");
    // Every stub is an ordinary demonstration.
    let (code, _, stderr) = lrc(&["demos", "check", s]);
    assert_eq!(code, 0, "{stderr}");
    // Again into the same folder: refused.
    let (code, _, stderr) = lrc(&args);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("the folder is not empty (give --force to overwrite)"),
        "{stderr}"
    );
    // With --force: an earlier run's stub that this run does not write is
    // removed, a person's file is kept, and the folder holds what the
    // report says.
    let stale = stubs.join("stub-999.demo");
    std::fs::copy(stubs.join(&names[0]), &stale).unwrap();
    let mine = stubs.join("mine.demo");
    std::fs::write(&mine, "demo mine\n  start\n    oo\n    ==\nend\n").unwrap();
    let mut forced = args.clone();
    forced.push("--force");
    let (code, stdout, stderr) = lrc(&forced);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(!stale.exists(), "{stdout}");
    assert!(
        stdout.contains("stub-999.demo (an earlier run's)"),
        "{stdout}"
    );
    assert!(mine.exists());
    let count = std::fs::read_dir(&stubs)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name() != "mine.demo")
        .count();
    assert!(
        stdout.contains(&format!("wrote {count} stubs")),
        "{count} stubs in the folder\n{stdout}"
    );
}

#[test]
fn a_teacher_is_asked_round_after_round() {
    let dir = tempfile::tempdir().unwrap();
    let taught = dir.path().join("taught");
    let t = taught.to_str().unwrap();
    let curve = dir.path().join("curve.svg");
    let mut args = vec![
        "teach",
        "tests/fixtures/learn/demos",
        "--teacher",
        "rules/eastward.lr",
        "--taught",
        t,
        "--rounds",
        "1",
        "--svg",
        curve.to_str().unwrap(),
    ];
    args.extend(SMALL);
    let (code, stdout, stderr) = lrc(&args);
    assert!(code == 0 || code == 1, "{stderr}");
    assert!(
        stdout.contains("teacher rules/eastward.lr: contradicts "),
        "{stdout}"
    );
    assert!(
        stdout.contains("\n    0  "),
        "round 0 is reported: {stdout}"
    );
    let svg = std::fs::read_to_string(&curve).unwrap();
    assert!(svg.starts_with("<svg"), "{svg}");
    if taught.join("round-01.demo").exists() {
        let (code, stdout, stderr) = lrc(&["demos", "check", t]);
        assert_eq!(code, 0, "{stderr}");
        assert!(stdout.contains("taught-1-1"), "{stdout}");
        // The file says who taught it, in which round and by which
        // command, and its labels are counted as the teacher's.
        let text = std::fs::read_to_string(taught.join("round-01.demo")).unwrap();
        assert!(
            text.contains("\ntaught by rules/eastward.lr\n  round 1\n  command lrc teach tests/fixtures/learn/demos --teacher rules/eastward.lr "),
            "{text}"
        );
        assert!(
            stdout.contains("labels by author: rules/eastward.lr (round 1) "),
            "{stdout}"
        );
        // Taught again with --force and no round: the earlier run's round
        // file is removed, not left beside the new ones.
        let mut again = args.clone();
        again.extend(["--force", "--target", "0"]);
        let (code, stdout, stderr) = lrc(&again);
        assert!(code == 0 || code == 1, "{stderr}");
        assert!(!taught.join("round-01.demo").exists(), "{stdout}");
    }
    // A teacher that does not load: exit 2, nothing written.
    let other = dir.path().join("other");
    let mut bad = vec![
        "teach",
        "tests/fixtures/learn/demos",
        "--teacher",
        "builtin:nope",
        "--taught",
        other.to_str().unwrap(),
    ];
    bad.extend(SMALL);
    let (code, _, stderr) = lrc(&bad);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("unknown built-in controller `nope`"),
        "{stderr}"
    );
    assert!(!other.exists());
}

#[test]
fn a_compiled_table_is_guarded_unless_it_opts_out() {
    let dir = tempfile::tempdir().unwrap();
    let compile = |name: &str, extra: &[&str]| -> (String, String) {
        let out = dir.path().join(name);
        let o = out.to_str().unwrap().to_string();
        let mut args = vec![
            "compile",
            "demos/",
            "--rect",
            "2..4x2..4",
            "--seeds",
            "2",
            "--c",
            "1000",
            "--gamma",
            "0.05",
            "-o",
            &o,
        ];
        args.extend_from_slice(extra);
        let (code, stdout, stderr) = lrc(&args);
        assert_eq!(code, 0, "{stderr}");
        (o, stdout)
    };
    // Guarded by default: no opt-out line, and check proves every rule.
    let (guarded, stdout) = compile("guarded.lr", &[]);
    assert!(stdout.contains("\nguard      "), "{stdout}");
    let table = std::fs::read_to_string(&guarded).unwrap();
    assert!(!table.contains("meta unguarded"), "{table}");
    let (code, stdout, _) = lrc(&["check", &guarded, "--rect", "2..4x2..4", "--seeds", "2"]);
    assert!(
        stdout.contains("guard: every rule proved guarded"),
        "{stdout}"
    );
    assert!(stdout.contains("hazard windows: 0 "), "{stdout}");
    assert_eq!(code, 0, "{stdout}");
    // Unguarded: the header says so, and check and eval warn.
    let (unguarded, stdout) = compile("unguarded.lr", &["--unguarded"]);
    assert!(stdout.contains("the table is unguarded"), "{stdout}");
    let table = std::fs::read_to_string(&unguarded).unwrap();
    assert!(table.contains("\nmeta unguarded \""), "{table}");
    let (code, stdout, _) = lrc(&["check", &unguarded, "--rect", "2..4x2..4"]);
    assert!(
        stdout.starts_with("warning: the table is unguarded"),
        "{stdout}"
    );
    let can_cut = !stdout.contains(", 0 can disconnect the robot");
    assert_eq!(code, if can_cut { 1 } else { 0 }, "{stdout}");
    let (code, _, stderr) = lrc(&["eval", &unguarded, "--rect", "2x2"]);
    assert!(stderr.contains("is unguarded (meta unguarded)"), "{stderr}");
    assert!(code == 0 || code == 1, "{stderr}");
}

#[test]
fn a_decisions_recording_labels_every_turn_by_the_controllers_own_decision() {
    use lrc::lattice::{check_local, Cell, Label};
    use lrc::runtime::Controller;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("base.demo");
    let o = out.to_str().unwrap();
    let (code, _, stderr) = lrc(&[
        "demos",
        "record",
        "rules/eastward.lr",
        "--rect",
        "3x3",
        "--decisions",
        "-o",
        o,
    ]);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("demo 3x3-sequential\n  decisions only\n  start\n"),
        "{text}"
    );
    assert!(text.contains(" decides STAY\n"), "{text}");
    // Every label is the teacher's own (effective) decision in that window:
    // no STAY is inferred for a neighbour the teacher would move.
    let set = lrc::demo::load(std::slice::from_ref(&out)).unwrap();
    let samples = lrc::dataset::TrainingSet::from_demos(&set).samples;
    let teacher = lrc::controllers::load("rules/eastward.lr").unwrap();
    let effective = |key: lrc::lattice::WindowKey, l: Label| {
        if l != Label::Stay
            && check_local(|dx, dy| key.at(dx, dy).unwrap_or(Cell::Empty), l).is_ok()
        {
            l
        } else {
            Label::Stay
        }
    };
    assert!(samples.len() > 100);
    for s in &samples {
        assert_eq!(
            s.label,
            effective(s.key, teacher.decide(s.key)),
            "{}",
            s.key
        );
    }
    // The convention's labelling of the same moves disagrees with the
    // teacher somewhere (which is why the recording says `decisions only`).
    let plain = lrc::dataset::TrainingSet::from_demos_plain(&set).samples;
    assert!(plain
        .iter()
        .any(|s| s.label != effective(s.key, teacher.decide(s.key))));
}

#[test]
fn teaching_records_a_base_verifies_small_starts_and_writes_the_last_table() {
    let dir = tempfile::tempdir().unwrap();
    let taught = dir.path().join("taught");
    let t = taught.to_str().unwrap();
    let table = dir.path().join("rules.lr");
    let mut args = vec![
        "teach",
        "tests/fixtures/learn/demos",
        "--teacher",
        "rules/eastward.lr",
        "--taught",
        t,
        "--rounds",
        "1",
        "--base",
        "2x2",
        "--verify-rect",
        "2x2..3",
        "-o",
        table.to_str().unwrap(),
    ];
    args.extend(SMALL);
    let (code, stdout, stderr) = lrc(&args);
    assert!(code == 0 || code == 1, "{stderr}");
    assert!(stdout.contains("verified  yielded"), "{stdout}");
    assert!(stdout.contains(" clean "), "{stdout}");
    assert!(stdout.contains("(the last kept round's table)"), "{stdout}");
    let base = std::fs::read_to_string(taught.join("base-2x2-sequential.demo")).unwrap();
    assert!(base.contains("  decisions only\n"), "{base}");
    // The table names the taught files it learned from, where they are.
    let text = std::fs::read_to_string(&table).unwrap();
    assert!(
        text.contains(&format!("{t}/base-2x2-sequential.demo sha256:")),
        "{text}"
    );
    assert!(lrc::rules::parse(&lrc::Source::new("t.lr", text)).is_ok());
    // Everything written is an ordinary demonstration.
    let (code, _, stderr) = lrc(&["demos", "check", t]);
    assert_eq!(code, 0, "{stderr}");
    // A start the verifier cannot take: exit 2, nothing written.
    let other = dir.path().join("other");
    let mut bad = vec![
        "teach",
        "tests/fixtures/learn/demos",
        "--teacher",
        "rules/eastward.lr",
        "--taught",
        other.to_str().unwrap(),
        "--verify-rect",
        "12x12",
    ];
    bad.extend(SMALL);
    let (code, _, stderr) = lrc(&bad);
    assert_eq!(code, 2, "{stderr}");
    assert!(!other.exists());
}

#[test]
fn corrections_are_proposed_for_a_person_and_supersede_people_once_kept() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("corrections.demo");
    let f = file.to_str().unwrap();
    let people = ["demos/east-small.demo", "demos/east-narrow.demo"];
    let teach = |extra: &[&str]| {
        let mut args = vec!["teach"];
        args.extend(people);
        args.extend(["--teacher", "rules/eastward.lr", "--corrections", f]);
        args.extend(extra);
        lrc(&args)
    };
    let (code, stdout, stderr) = teach(&[]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("proposed corrections to"), "{stdout}");
    assert!(!stdout.contains("round  labels"), "no round runs: {stdout}");
    let text = std::fs::read_to_string(&file).unwrap();
    let proposed = text.matches("\n  corrections\n").count();
    assert!(proposed >= 1, "{text}");
    assert!(text.contains("the teacher decides"), "{text}");
    // The proposals are demonstrations, and once kept they supersede
    // people's labels of their windows.
    let mut args = vec!["demos", "check"];
    args.extend(people);
    args.push(f);
    let (code, stdout, stderr) = lrc(&args);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("corrections: "), "{stdout}");
    assert!(stdout.contains("labelled otherwise"), "{stdout}");
    // Never over an existing file without --force.
    let (code, _, stderr) = teach(&[]);
    assert_eq!(code, 2);
    assert!(stderr.contains("exists"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), text);
    let (code, _, stderr) = teach(&["--force"]);
    assert_eq!(code, 0, "{stderr}");
    // A teacher that does not load is refused first, nothing written.
    let other = dir.path().join("other.demo");
    let (code, _, stderr) = lrc(&[
        "teach",
        "demos/east-small.demo",
        "--teacher",
        "no-such.lr",
        "--corrections",
        other.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(!other.exists());
    // Corrections need a teacher.
    let (code, _, _) = lrc(&["teach", "demos/east-small.demo", "--corrections", f]);
    assert_eq!(code, 2);
}

/// `teach --seeds 0` is refused as `eval --seeds 0` is, with the same
/// message: the examination reports a random share, so it needs a seed.
#[test]
fn zero_seeds_are_refused_as_eval_refuses_them() {
    let dir = tempfile::tempdir().unwrap();
    let stubs = dir.path().join("stubs");
    let (code, stdout, teach_err) = lrc(&[
        "teach",
        "demos/east-small.demo",
        "--rect",
        "2x2",
        "--seeds",
        "0",
        "--stubs",
        stubs.to_str().unwrap(),
    ]);
    assert_eq!((code, stdout.as_str()), (2, ""), "{teach_err}");
    let (code, _, eval_err) = lrc(&["eval", "builtin:roll", "--seeds", "0"]);
    assert_eq!(code, 2);
    assert_eq!(teach_err, eval_err);
    assert!(!stubs.exists(), "nothing written");
}

/// The random successes of each printed round (`12/20 (60.0%)` in the
/// random column), in order.
fn random_column(stdout: &str) -> Vec<usize> {
    stdout
        .lines()
        .filter(|l| l.len() > 5 && l[..5].trim().parse::<usize>().is_ok())
        .filter_map(|l| {
            let fields: Vec<&str> = l.split_whitespace().collect();
            let random = fields.iter().filter(|f| f.contains('/')).nth(1)?;
            random.split('/').next()?.parse().ok()
        })
        .collect()
}

#[test]
fn the_repair_teacher_mends_random_failures_from_people_alone() {
    let dir = tempfile::tempdir().unwrap();
    let taught = dir.path().join("taught");
    let t = taught.to_str().unwrap();
    let (code, stdout, stderr) = lrc(&[
        "teach",
        "demos/east-small.demo",
        "demos/east-4x4.demo",
        "--teacher",
        "builtin:repair",
        "--rect",
        "2..5x2..5",
        "--seeds",
        "3",
        "--rounds",
        "1",
        "--c",
        "1000",
        "--gamma",
        "0.01",
        "--taught",
        t,
    ]);
    assert!(code == 0 || code == 1, "{stderr}");
    let random = random_column(&stdout);
    assert_eq!(random.len(), 2, "rounds 0 and 1: {stdout}");
    // Round 0 fails somewhere under the random scheduler, and the
    // repairs make round 1 succeed more (a worse round is withdrawn).
    assert!(random[0] < 48, "{stdout}");
    assert!(random[1] > random[0], "{stdout}");
    let text = std::fs::read_to_string(taught.join("round-01.demo")).unwrap();
    assert!(
        text.contains("\ntaught by builtin:repair\n  round 1\n"),
        "{text}"
    );
    assert!(text.contains("episodes succeed, "), "{text}");
    let (code, stdout, stderr) = lrc(&["demos", "check", "demos/east-small.demo", t]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("labels by author: people ")
            && stdout.contains("builtin:repair (round 1) "),
        "{stdout}"
    );
    // The repair teacher plans over the table being taught: it is no
    // controller of its own, and it labels no --cover.
    let (code, _, stderr) = lrc(&["eval", "builtin:repair", "--rect", "2x2"]);
    assert_eq!(code, 2, "{stderr}");
    let (code, _, stderr) = lrc(&[
        "teach",
        "demos/east-small.demo",
        "--teacher",
        "builtin:repair",
        "--cover",
        "2x2",
        "--taught",
        dir.path().join("other").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("not builtin:repair"), "{stderr}");
}

#[test]
fn rounds_that_examine_the_model_compile_only_the_last_table() {
    let dir = tempfile::tempdir().unwrap();
    let taught = dir.path().join("taught");
    let t = taught.to_str().unwrap();
    let table = dir.path().join("rules.lr");
    let common = ["--rect", "2..5x2..5", "--c", "1000", "--gamma", "0.01"];
    let mut args = vec![
        "teach",
        "demos/east-small.demo",
        "demos/east-4x4.demo",
        "--teacher",
        "builtin:repair",
        "--seeds",
        "3",
        "--rounds",
        "1",
        "--examine",
        "model",
        "--taught",
        t,
        "-o",
        table.to_str().unwrap(),
    ];
    args.extend(common);
    let (code, stdout, stderr) = lrc(&args);
    assert!(code == 0 || code == 1, "{stderr}");
    let random = random_column(&stdout);
    assert_eq!(random.len(), 2, "rounds 0 and 1: {stdout}");
    assert!(
        random[1] > random[0],
        "the repairs mend the model's episodes: {stdout}"
    );
    // The table written is examined once more, and the exit code is its.
    let line = stdout
        .lines()
        .find(|l| l.starts_with("the last kept round's table: sequential "))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(line.contains("(its model: "), "{line}");
    let table_part = line.split("(its model").next().unwrap();
    let shares: Vec<(f64, f64)> = table_part
        .split_whitespace()
        .filter_map(|f| {
            let (a, b) = f.split_once('/')?;
            Some((a.parse().ok()?, b.trim_end_matches(',').parse().ok()?))
        })
        .collect();
    assert_eq!(shares.len(), 2, "the table's sequential and random: {line}");
    let met = shares.iter().all(|&(a, b)| a >= 0.95 * b);
    assert_eq!(code == 0, met, "{stdout}");
    // It is the table `lrc compile` makes of the same demonstrations (the
    // taught file listed under its own name, not the teaching's).
    let compiled = dir.path().join("compiled.lr");
    let mut args = vec![
        "compile",
        "demos/east-small.demo",
        "demos/east-4x4.demo",
        t,
        "-o",
        compiled.to_str().unwrap(),
    ];
    args.extend(common);
    let (code, _, stderr) = lrc(&args);
    assert_eq!(code, 0, "{stderr}");
    let rules = |p: &std::path::Path| -> Vec<String> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with("meta demo"))
            .map(String::from)
            .collect()
    };
    assert_eq!(rules(&table), rules(&compiled));
    // A word that is no examination is a usage error naming the flag.
    let (code, _, stderr) = lrc(&["teach", "demos/east-small.demo", "--examine", "rules"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--examine"), "{stderr}");
}

#[test]
fn a_worse_round_tries_its_lessons_one_by_one_and_keeps_those_that_do_no_harm() {
    let dir = tempfile::tempdir().unwrap();
    let taught = dir.path().join("taught");
    let t = taught.to_str().unwrap();
    // The caterpillar's six lessons on people's flat table do worse
    // together than the table alone does.
    let (code, stdout, stderr) = lrc(&[
        "teach",
        "demos/east-small.demo",
        "demos/east-4x4.demo",
        "--teacher",
        "builtin:caterpillar",
        "--rect",
        "2..4x2..4",
        "--seeds",
        "2",
        "--rounds",
        "1",
        "--max-lessons",
        "6",
        "--c",
        "1000",
        "--gamma",
        "0.01",
        "--examine",
        "model",
        "--withdraw",
        "one-by-one",
        "--taught",
        t,
    ]);
    assert!(code == 0 || code == 1, "{stderr}");
    assert!(
        stdout.contains("its lessons withdrawn, tried one at a time"),
        "{stdout}"
    );
    // The successes of a line: (sequential, random).
    let successes = |line: &str| -> (usize, usize) {
        let n: Vec<usize> = line
            .split_whitespace()
            .filter_map(|f| f.split_once('/')?.0.parse().ok())
            .collect();
        (n[0], n[1])
    };
    let steps: Vec<&str> = stdout.lines().filter(|l| l.contains(" lesson ")).collect();
    assert_eq!(steps.len(), 6, "{stdout}");
    let mut kept = 0;
    for (i, step) in steps.iter().enumerate() {
        assert!(
            step.contains(&format!("lesson {} of 6 with the {kept} kept", i + 1)),
            "{step}"
        );
        kept += usize::from(step.ends_with(": kept"));
    }
    assert!((1..6).contains(&kept), "some, not all: {stdout}");
    // The round file holds exactly the kept lessons, and the round they
    // make does no worse than round 0.
    let text = std::fs::read_to_string(taught.join("round-01.demo")).unwrap();
    assert_eq!(text.matches("\ndemo ").count(), kept, "{text}");
    let rounds: Vec<&str> = stdout
        .lines()
        .filter(|l| l.contains(" + ") && l.trim_start().starts_with(['0', '1']))
        .collect();
    assert_eq!(rounds.len(), 2, "{stdout}");
    assert!(rounds[1].contains(&format!(" + {kept} ")), "{}", rounds[1]);
    // (The loop's score: the sum of both schedulers' shares, 9 sequential
    // episodes and 18 random ones.)
    let score = |(s, r): (usize, usize)| s as f64 / 9.0 + r as f64 / 18.0;
    assert!(
        score(successes(rounds[1])) >= score(successes(rounds[0])),
        "{stdout}"
    );
}
