//! The verifier against planted faults and a plain reference: hand-made
//! tables in `tests/verify/` each hide one known disconnection, deadlock or
//! livelock; the verifier must find it, its counterexample must be the
//! shortest (a plain breadth-first search over `tests/plain`'s model gives
//! the least depth independently), and every counterexample trace must
//! replay under the plain model to the same outcome with every move the
//! controller's own decision. Then the command line: exit codes, files
//! written, bad input.

use crate::common;
use crate::plain;

use std::collections::{BTreeSet, HashMap, VecDeque};

use crate::plain::{Plain, DELTAS, NAMES, P};
use lrc::lattice::{Pos, World};
use lrc::rules::TableController;
use lrc::runtime::{Controller, WindowKey};
use lrc::sim::Start;
use lrc::verify::{self, Counterexample, Kind, Verdict, VerifySettings};
use serde_json::Value;

pub(crate) fn table(path: &str) -> TableController {
    let source = lrc::io::read_source(std::path::Path::new(path)).expect("reads");
    lrc::rules::parse(&source).expect("parses").controller()
}

fn world(picture: &str) -> World {
    let source = lrc::Source::new("test.world", picture);
    lrc::demo::load_world(&source).expect("a world").world
}

pub(crate) fn plain_of(w: &World) -> Plain {
    Plain {
        floor: w.has_floor(),
        modules: w.modules().iter().map(|p| (p.x, p.y)).collect(),
        obstacles: w.obstacles().iter().map(|p| (p.x, p.y)).collect(),
    }
}

fn decide(c: &dyn Controller, w: &Plain, p: P) -> usize {
    c.decide(WindowKey::from_bits(w.key(p)).unwrap()).index() as usize
}

/// Per module of `w` whose decision passes the local rules, in position
/// order: the world after its move, or `None` when the move disconnects.
fn plain_turns(c: &dyn Controller, w: &Plain) -> Vec<Option<Plain>> {
    let mut out = Vec::new();
    for &p in &w.modules {
        let dir = decide(c, w, p);
        if dir == 0 || !w.legal_local(p, dir) {
            continue;
        }
        if !w.connected_without(p) {
            out.push(None);
            continue;
        }
        let mut next = w.clone();
        next.modules.remove(&p);
        next.modules
            .insert((p.0 + DELTAS[dir].0, p.1 + DELTAS[dir].1));
        out.push(Some(next));
    }
    out
}

/// The least depth, by a plain breadth-first search, of a configuration
/// with a disconnecting decision and of a deadlock (no decided move legal,
/// none disconnecting, goal not reached).
fn plain_depths(c: &dyn Controller, start: &Plain) -> (Option<usize>, Option<usize>) {
    let n = start.modules.len() as i64;
    let goal = start.sum_x() + 5 * n;
    let mut seen: HashMap<BTreeSet<P>, usize> = HashMap::from([(start.modules.clone(), 0)]);
    let mut queue = VecDeque::from([start.clone()]);
    let (mut disconnection, mut deadlock) = (None, None);
    while let Some(w) = queue.pop_front() {
        let depth = seen[&w.modules];
        if w.sum_x() >= goal {
            continue;
        }
        let turns = plain_turns(c, &w);
        for next in &turns {
            let Some(next) = next else {
                disconnection = disconnection.or(Some(depth));
                continue;
            };
            if !seen.contains_key(&next.modules) {
                seen.insert(next.modules.clone(), depth + 1);
                queue.push_back(next.clone());
            }
        }
        if turns.is_empty() {
            deadlock = deadlock.or(Some(depth));
        }
    }
    (disconnection, deadlock)
}

/// Replays a counterexample under the plain model: the outcome
/// `tests/plain`'s replay finds, every move the controller's decision, and
/// what the kind claims about the last configuration.
fn replays(c: &dyn Controller, ce: &Counterexample) {
    let text = ce.trace_text();
    let outcome = plain::replay(&text).unwrap_or_else(|e| panic!("{}: {e}\n{text}", ce.stem()));
    let want = match ce.kind {
        Kind::Disconnection => "disconnected",
        Kind::Deadlock => "stuck",
        Kind::Livelock | Kind::UnfairCycle => "timeout",
    };
    assert_eq!(outcome, want, "{}", ce.stem());
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let mut w = plain::header_world(&lines[0]).unwrap();
    let mut history = vec![w.modules.clone()];
    for m in &lines[1..lines.len() - 1] {
        let from = (
            m["from"][0].as_i64().unwrap() as i32,
            m["from"][1].as_i64().unwrap() as i32,
        );
        let dir = NAMES.iter().position(|&s| s == m["dir"]).unwrap();
        assert_eq!(
            decide(c, &w, from),
            dir,
            "{}: not the controller's move",
            ce.stem()
        );
        if m.get("disconnects").is_some() {
            break;
        }
        w.modules.remove(&from);
        w.modules
            .insert((from.0 + DELTAS[dir].0, from.1 + DELTAS[dir].1));
        history.push(w.modules.clone());
    }
    match ce.kind {
        Kind::Deadlock => {
            for &p in &w.modules {
                let dir = decide(c, &w, p);
                assert!(
                    dir == 0 || !w.legal_local(p, dir),
                    "{}: {p:?} can move",
                    ce.stem()
                );
            }
        }
        Kind::Livelock | Kind::UnfairCycle => {
            assert!(ce.cycle > 0);
            assert_eq!(
                history[ce.depth],
                w.modules,
                "{}: the cycle returns to where it began",
                ce.stem()
            );
        }
        Kind::Disconnection => {}
    }
    // The configuration drawn is the one the path reaches.
    let at: BTreeSet<P> = ce.at.modules().iter().map(|p| (p.x, p.y)).collect();
    assert_eq!(at, history[ce.depth], "{}", ce.stem());
}

fn run(c: &dyn Controller, starts: &[Start]) -> verify::Report {
    verify::verify(
        c,
        starts,
        &VerifySettings::default(),
        &lrc::progress::Silent,
    )
    .expect("verifies")
}

/// The complete search of `start` (asserted complete).
fn explore_all(c: &dyn Controller, start: &Start) -> verify::Explored {
    let ex = verify::explore(
        &start.world,
        &verify::Decisions::new(c),
        5,
        usize::MAX,
        |_| {},
    )
    .unwrap();
    assert!(ex.complete(), "{}", start.name);
    ex
}

fn first(report: &verify::Report, kind: Kind) -> &Counterexample {
    report
        .counterexamples()
        .find(|ce| ce.kind == kind && ce.rank == 1)
        .unwrap_or_else(|| panic!("no {kind:?} found"))
}

#[test]
fn a_planted_disconnection_is_found_at_the_least_depth() {
    let c = table("tests/verify/disconnection.lr");
    let start = Start::rectangle(1, 4);
    let report = run(&c, std::slice::from_ref(&start));
    let s = &report.starts[0];
    assert!(s.complete);
    assert_eq!(s.safety, Verdict::Fails);
    let ce = first(&report, Kind::Disconnection);
    let (plain_depth, _) = plain_depths(&c, &plain_of(&start.world));
    assert_eq!(Some(ce.depth), plain_depth);
    assert_eq!(ce.depth, 1, "the climb, then the swing between");
    // A is the mover, B the module it would cut off.
    assert_eq!(ce.marks[0].1, 'A');
    assert_eq!(ce.marks.len(), 2);
    replays(&c, ce);
    for ce in report.counterexamples() {
        replays(&c, ce);
    }
}

#[test]
fn a_planted_deadlock_is_found_at_the_least_depth() {
    let c = table("tests/verify/deadlock.lr");
    let start = Start::rectangle(2, 2);
    let report = run(&c, std::slice::from_ref(&start));
    let s = &report.starts[0];
    assert!(s.complete);
    assert_eq!(s.safety, Verdict::Holds);
    assert_eq!(s.progress, Verdict::Fails);
    assert_eq!((s.deadlocks, s.livelocks, s.states), (1, 0, 2));
    let ce = first(&report, Kind::Deadlock);
    let (_, plain_depth) = plain_depths(&c, &plain_of(&start.world));
    assert_eq!(Some(ce.depth), plain_depth);
    assert_eq!(ce.depth, 1);
    replays(&c, ce);
}

#[test]
fn a_planted_livelock_is_found_with_its_cycle() {
    let c = table("tests/verify/livelock.lr");
    let w = world(".oo\nooo\n===\n");
    let start = Start::named("steps", w).unwrap();
    let report = run(&c, std::slice::from_ref(&start));
    let s = &report.starts[0];
    assert!(s.complete);
    assert_eq!(s.safety, Verdict::Holds);
    assert_eq!(s.progress, Verdict::Fails);
    assert_eq!((s.deadlocks, s.livelocks, s.livelock_states), (0, 1, 2));
    assert_eq!(s.unfair_cycles, 0, "no schedule leaves the oscillation");
    let ce = first(&report, Kind::Livelock);
    assert_eq!((ce.depth, ce.cycle), (0, 2), "up, then down again");
    assert_eq!(
        ce.marks.iter().map(|m| m.0).collect::<Vec<_>>(),
        [Pos::new(0, 0)]
    );
    replays(&c, ce);
}

#[test]
fn a_clean_gait_is_proved_and_an_incomplete_search_proves_nothing() {
    let roll = lrc::controllers::builtin("roll").unwrap();
    let starts = [Start::rectangle(1, 2)];
    let report = run(&roll, &starts);
    assert!(report.is_clean(), "{}", report.to_text(3));
    assert_eq!(report.starts[0].states, 11);
    let tiny = VerifySettings::builder().max_states(3).build().unwrap();
    let capped = verify::verify(&roll, &starts, &tiny, &lrc::progress::Silent).unwrap();
    let s = &capped.starts[0];
    assert!(!s.complete);
    assert_eq!((s.safety, s.progress), (Verdict::Unknown, Verdict::Unknown));
    assert!(!capped.is_clean());
}

#[test]
fn eastward_counterexamples_replay_and_are_the_shortest() {
    let c = table("rules/eastward.lr");
    let starts: Vec<Start> = [(2, 4), (3, 3), (4, 2)]
        .iter()
        .map(|&(r, k)| Start::rectangle(r, k))
        .collect();
    let report = run(&c, &starts);
    for (s, start) in report.starts.iter().zip(&starts) {
        assert!(s.complete, "{}", s.name);
        assert_eq!(s.safety, Verdict::Holds, "{}", s.name);
        let (disconnection, deadlock) = plain_depths(&c, &plain_of(&start.world));
        assert_eq!(disconnection, None);
        assert_eq!(
            deadlock,
            s.counterexamples
                .iter()
                .find(|ce| ce.kind == Kind::Deadlock)
                .map(|ce| ce.depth)
        );
    }
    assert!(report.counterexamples().any(|ce| ce.kind == Kind::Livelock));
    for ce in report.counterexamples() {
        replays(&c, ce);
    }
    // The same input gives the same report, byte for byte.
    assert_eq!(report.to_json(), run(&c, &starts).to_json());
}

#[test]
fn the_demo_stub_is_a_valid_demonstration() {
    let c = table("tests/verify/disconnection.lr");
    let report = run(&c, &[Start::rectangle(1, 4)]);
    let ce = first(&report, Kind::Disconnection);
    let stub = ce.demo_stub();
    let source = lrc::Source::new("stub.demo", stub.clone());
    let demos = lrc::demo::check_source(&source, 0).unwrap_or_else(|e| panic!("{e}\n{stub}"));
    // Its start is the failing configuration (up to the shift of the
    // picture), with the mover lettered.
    let drawn: Vec<Pos> = demos[0].start.modules().iter().copied().collect();
    let at: Vec<Pos> = ce.at.modules().iter().copied().collect();
    let dx = at[0].x - drawn[0].x;
    assert!(drawn.iter().zip(&at).all(|(d, a)| d.offset(dx, 0) == *a));
    assert!(stub.contains("would") || stub.contains("decides"), "{stub}");
}

#[test]
fn verify_on_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ce");
    let out_s = out.to_str().unwrap();
    let (code, stdout, stderr) = common::lrc(&[
        "verify",
        "tests/verify/livelock.lr",
        "--rect",
        "2x2",
        "--worlds",
        "tests/verify",
        "--counterexamples",
        out_s,
    ]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stdout.contains("livelock"), "{stdout}");
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    let traces: Vec<&String> = names.iter().filter(|n| n.ends_with(".jsonl")).collect();
    assert!(!traces.is_empty(), "{names:?}");
    for t in traces {
        let text = std::fs::read_to_string(out.join(t)).unwrap();
        let want = if t.contains("deadlock") {
            "stuck"
        } else {
            "timeout"
        };
        assert_eq!(plain::replay(&text).as_deref(), Ok(want), "{t}");
        for ext in ["demo", "svg"] {
            assert!(names.contains(&t.replace("jsonl", ext)), "{t} {ext}");
        }
    }
    let (code, stdout, _) = common::lrc(&["verify", "builtin:roll", "--rect", "1x2", "--json"]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["starts"][0]["safety"], "holds");
    assert_eq!(v["starts"][0]["progress"], "holds");
    let (code, stdout, _) = common::lrc(&[
        "verify",
        "rules/eastward.lr",
        "--rect",
        "2x2",
        "--max-states",
        "3",
    ]);
    assert_eq!(code, 1, "an incomplete search is not a clean one");
    assert!(stdout.contains("incomplete"), "{stdout}");
}

#[test]
fn bad_input_exits_2() {
    let cases: [(&[&str], &str); 10] = [
        (
            &["verify", "builtin:roll", "--rect", "5x6"],
            "30 modules: lrc verify handles at most 28",
        ),
        // A bound no machine holds is refused before any search grows
        // memory, naming the memory it would need (10^12 states of 120
        // bytes is 109 TiB; 2^31 states 240 GiB).
        (
            &["verify", "builtin:roll", "--max-states", "1000000000000"],
            "--max-states 1000000000000: a search of that many states may need 109.1 TiB (120 bytes per state), more than the",
        ),
        (
            &["verify", "builtin:roll", "--max-states", "2147483648"],
            "--max-states 2147483648: a search of that many states may need",
        ),
        (&["verify", "missing.lr"], "missing.lr"),
        (
            &["verify", "builtin:roll", "--worlds", "tests/bad_worlds"],
            "tests/bad_worlds/",
        ),
        (
            &["verify", "builtin:roll", "--max-states", "0"],
            "--max-states",
        ),
        (&["verify", "builtin:roll", "--rect", "2..x"], "rectangle"),
        (
            &["verify", "builtin:roll", "--max-memory", "1000T"],
            "--max-memory 1000.0 TiB: more than the",
        ),
        (&["verify", "builtin:roll", "--max-memory", "8X"], "unknown unit"),
        (&["verify", "builtin:roll", "--threads", "0"], "--threads"),
    ];
    for (args, want) in cases {
        let (code, stdout, stderr) = common::lrc(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?}");
        assert!(stderr.contains(want), "{args:?}: {stderr}");
    }
}

/// The compiled table of the default `lrc compile demos/` run (pinned in
/// `tests/fixtures/compile/`): every disconnection its random-scheduler
/// episodes end in is one the verifier found, and the verifier's own
/// counterexamples replay to `disconnected`.
#[test]
fn the_compiled_tables_disconnections_include_every_episodes() {
    use lrc::sim::{run_episode, Outcome, Scheduler, SimConfig};
    let c = table("tests/fixtures/compile/baseline-rules.lr");
    let mut seen_in_episodes = 0;
    for (rows, cols) in [(2, 4), (3, 4), (4, 3)] {
        let start = Start::rectangle(rows, cols);
        let ex = explore_all(&c, &start);
        let found: BTreeSet<(Vec<Pos>, Pos, lrc::runtime::Label)> = ex
            .disconnections
            .iter()
            .map(|d| {
                (
                    ex.world(d.state).modules().iter().copied().collect(),
                    d.from,
                    d.dir,
                )
            })
            .collect();
        for seed in 0..8 {
            let cfg = SimConfig::builder()
                .scheduler(Scheduler::Random)
                .seed(seed)
                .record_trace(true)
                .build()
                .unwrap();
            let report = run_episode(&start.world, &c, &cfg);
            let Outcome::Disconnected { from, dir } = report.outcome else {
                continue;
            };
            seen_in_episodes += 1;
            let mut w = start.world.clone();
            for m in report.trace.as_ref().unwrap().executed() {
                w.make_move(m.from, m.dir).unwrap();
            }
            let at: Vec<Pos> = w.modules().iter().copied().collect();
            assert!(
                found.contains(&(at, from, dir)),
                "{rows}x{cols} seed {seed}: the episode's disconnection is not among the verifier's"
            );
        }
        let report = run(&c, std::slice::from_ref(&start));
        assert_eq!(report.starts[0].safety, Verdict::Fails);
        for ce in report.counterexamples() {
            replays(&c, ce);
        }
    }
    assert!(seen_in_episodes > 0, "some random episode disconnects");
}

/// Overlapping rectangle ranges verify each start once: `3x3` is in
/// `2..3x2..3` already, so its counterexample files are written once and
/// the report lists it once.
#[test]
fn overlapping_rectangles_are_verified_once() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ce");
    let (code, stdout, stderr) = common::lrc(&[
        "verify",
        "tests/verify/deadlock.lr",
        "--rect",
        "2..3x2..3",
        "--rect",
        "3x3",
        "--rect",
        "2..3x3",
        "--json",
        "--counterexamples",
        out.to_str().unwrap(),
    ]);
    assert!(code == 0 || code == 1, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    let names: Vec<&str> = v["starts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["start"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["2x2", "2x3", "3x2", "3x3"]);
    let kept: usize = v["starts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["counterexamples"].as_array().unwrap().len())
        .sum();
    let files = std::fs::read_dir(&out).map_or(0, |d| d.count());
    assert_eq!(
        files,
        3 * kept,
        "one trace, stub and picture per counterexample"
    );
}

/// Below a robot without a floor the coordinates run out: a module that
/// would step past y = -32768 cannot be encoded. That move is reported as
/// what it is (its own reason, not the state bound), the state's other
/// moves are still followed, and the state is no deadlock.
#[test]
fn a_move_past_the_coordinate_limit_is_its_own_reason_and_keeps_the_other_moves() {
    use lrc::runtime::{Cell, FnController, Label};
    // A pair that rolls east as `builtin:roll` does, except that the
    // eastern module of a pair side by side swings down SW instead of
    // waiting: at the bottom of the coordinates that swing leaves them.
    fn walker(k: WindowKey) -> Label {
        if k.at(0, -1) == Some(Cell::Module) {
            Label::SE
        } else if k.at(-1, 0) == Some(Cell::Module) {
            Label::SW
        } else if k.at(1, 0) == Some(Cell::Module) {
            Label::NE
        } else {
            Label::Stay
        }
    }
    let c = FnController(walker);
    let edge = World::new(false, [Pos::new(0, -32768), Pos::new(1, -32768)], []).unwrap();
    let d = verify::Decisions::new(&c);
    let ex = verify::explore(&edge, &d, 5, 1000, |_| {}).unwrap();
    // State 0: the west module's NE is an edge, the east module's SW
    // passes the limit; both are kept.
    assert_eq!(
        ex.beyond_limit[0],
        verify::BeyondLimit {
            state: 0,
            from: Pos::new(1, -32768),
            dir: Label::SW
        }
    );
    assert_eq!(ex.edges(0).len(), 1, "the other module's move is kept");
    assert!(!ex.bound_hit() && !ex.complete());
    let props = verify::properties(&ex);
    assert!(props.traps.is_empty(), "{:?}", props.traps);
    assert_eq!(props.doomed(), 0);
    let start = Start::named("edge", edge).unwrap();
    let report = run(&c, &[start]);
    let s = &report.starts[0];
    assert!(!s.complete && !s.bound_hit, "the bound was not reached");
    assert_eq!(s.beyond_limit, ex.beyond_limit.len());
    assert_eq!(s.deadlocks, 0);
    assert_eq!((s.safety, s.progress), (Verdict::Unknown, Verdict::Unknown));
    let text = report.to_text(3);
    assert!(text.contains("incomplete (coordinate limit"), "{text}");
    assert!(!text.contains("state bound hit"), "{text}");
    let moves = match s.beyond_limit {
        1 => "1 move".to_string(),
        n => format!("{n} moves"),
    };
    assert!(text.contains(&format!("edge ({moves})")), "{text}");
}

/// The configurations a plain breadth-first search over `tests/plain`'s
/// model reaches from `start`, per depth (success a sink, as the verifier
/// has it), at most `levels` levels.
pub(crate) fn plain_levels(c: &dyn Controller, start: &Plain, levels: usize) -> Vec<usize> {
    let n = start.modules.len() as i64;
    let goal = start.sum_x() + 5 * n;
    let mut seen: BTreeSet<BTreeSet<P>> = BTreeSet::from([start.modules.clone()]);
    let mut level = vec![start.clone()];
    let mut counts = Vec::new();
    while !level.is_empty() && counts.len() < levels {
        counts.push(level.len());
        let mut next_level = Vec::new();
        for w in &level {
            if w.sum_x() >= goal {
                continue;
            }
            for next in plain_turns(c, w).into_iter().flatten() {
                if seen.insert(next.modules.clone()) {
                    next_level.push(next);
                }
            }
        }
        level = next_level;
    }
    counts
}

/// The compact store (16-byte keys, a table of state numbers) finds the
/// very states of the plain model, level by level, and the counts of
/// `rules/eastward.lr` stay what they were before it (README's table).
#[test]
fn the_compact_store_counts_what_a_plain_search_counts() {
    let c = table("rules/eastward.lr");
    for (rows, cols, states) in [
        (2, 2, 55),
        (2, 3, 407),
        (3, 2, 421),
        (2, 4, 3016),
        (3, 3, 8827),
    ] {
        let start = Start::rectangle(rows, cols);
        let ex = explore_all(&c, &start);
        assert_eq!(ex.states.len(), states, "{rows}x{cols}");
        let plain = plain_levels(&c, &plain_of(&start.world), usize::MAX);
        let ours: Vec<usize> = ex
            .levels
            .iter()
            .zip(
                ex.levels
                    .iter()
                    .skip(1)
                    .map(|&l| l as usize)
                    .chain([ex.states.len()]),
            )
            .map(|(&a, b)| b - a as usize)
            .collect();
        assert_eq!(ours, plain, "{rows}x{cols}: states per depth");
        for i in 0..ex.states.len() as u32 {
            assert_eq!(
                verify::Config::from_key(ex.states[i as usize]),
                ex.config(i)
            );
        }
    }
    let report = run(&c, &[Start::rectangle(3, 4)]);
    assert_eq!(report.starts[0].states, 171_329);
    let s = &report.starts[0];
    assert!(
        s.bytes_per_state() < 100.0,
        "{} bytes per state",
        s.bytes_per_state()
    );
}

/// A search stopped by its bound says how deep it proved: every level up
/// to that depth expanded, which a plain search's level sizes confirm.
#[test]
fn an_incomplete_search_reports_the_depth_it_proved() {
    let c = table("rules/eastward.lr");
    let start = Start::rectangle(3, 4);
    let d = verify::Decisions::new(&c);
    let ex = verify::explore(&start.world, &d, 5, 5000, |_| {}).unwrap();
    assert_eq!(ex.stop, Some(verify::Stop::States));
    let proved = ex.proved_depth().expect("the start was expanded");
    let plain = plain_levels(&c, &plain_of(&start.world), proved + 2);
    let within = |k: usize| plain[..=k].iter().sum::<usize>();
    assert!(within(proved) <= ex.expanded, "depth {proved} expanded");
    assert!(within(proved + 1) > ex.expanded, "depth {} not", proved + 1);
    let tiny = VerifySettings::builder().max_states(5000).build().unwrap();
    let report = verify::verify(&c, &[start], &tiny, &lrc::progress::Silent).unwrap();
    let s = &report.starts[0];
    assert_eq!(s.proved_depth, Some(proved));
    assert_eq!((s.safety, s.progress), (Verdict::Unknown, Verdict::Unknown));
    let text = report.to_text(0);
    assert!(
        text.contains(&format!("3x4 (proved to depth {proved})")),
        "{text}"
    );
    // Stopped after the start's one move (to the planted deadlock, not yet
    // expanded): the start alone is proved.
    let c = table("tests/verify/deadlock.lr");
    let ex = verify::explore(
        &World::rectangle(2, 2),
        &verify::Decisions::new(&c),
        5,
        2,
        |_| {},
    )
    .unwrap();
    assert_eq!((ex.expanded, ex.proved_depth()), (1, Some(0)));
}

/// The memory bound stops a search before its store and analysis could
/// pass it, and the report says which bound it was.
#[test]
fn the_memory_bound_stops_the_search_and_says_so() {
    let c = table("rules/eastward.lr");
    let bound = 4 << 20;
    let settings = VerifySettings::builder().max_memory(bound).build().unwrap();
    let report = verify::verify(
        &c,
        &[Start::rectangle(3, 4)],
        &settings,
        &lrc::progress::Silent,
    )
    .unwrap();
    let s = &report.starts[0];
    assert!(s.memory_hit && s.bound_hit && !s.complete);
    assert!(s.states > 1000 && s.states < 171_329, "{}", s.states);
    assert!(s.peak_bytes <= bound, "{} > {bound}", s.peak_bytes);
    assert!(
        report.to_text(0).contains("incomplete (memory bound hit"),
        "{}",
        report.to_text(0)
    );
    let args = [
        "verify",
        "rules/eastward.lr",
        "--rect",
        "3x4",
        "--max-memory",
        "4M",
    ];
    let (code, stdout, stderr) = common::lrc(&args);
    assert_eq!(code, 1, "{stderr}");
    assert!(stdout.contains("memory bound hit"), "{stdout}");
}

/// The search runs on every core, and the report, counterexamples
/// included, is the same byte for byte on one thread and on two.
#[test]
fn the_report_does_not_depend_on_the_thread_count() {
    let cases = [
        (
            "rules/eastward.lr",
            vec![Start::rectangle(3, 3), Start::rectangle(2, 4)],
        ),
        (
            "tests/fixtures/compile/baseline-rules.lr",
            vec![Start::rectangle(3, 3)],
        ),
        ("tests/verify/livelock.lr", vec![Start::rectangle(2, 3)]),
    ];
    for (path, starts) in cases {
        let c = table(path);
        let on = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| run(&c, &starts).to_json())
        };
        assert_eq!(on(1), on(2), "{path}");
    }
    let args = |threads: &'static str| {
        common::lrc(&[
            "verify",
            "rules/eastward.lr",
            "--rect",
            "3x3",
            "--json",
            "--threads",
            threads,
        ])
    };
    let (one, two) = (args("1"), args("2"));
    assert_eq!(one.0, 1);
    assert_eq!(one, two);
}
