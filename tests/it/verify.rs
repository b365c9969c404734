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

fn table(path: &str) -> TableController {
    let source = lrc::io::read_source(std::path::Path::new(path)).expect("reads");
    lrc::rules::parse(&source).expect("parses").controller()
}

fn world(picture: &str) -> World {
    let source = lrc::Source::new("test.world", picture);
    lrc::demo::load_world(&source).expect("a world").world
}

fn plain_of(w: &World) -> Plain {
    Plain {
        floor: w.has_floor(),
        modules: w.modules().iter().map(|p| (p.x, p.y)).collect(),
        obstacles: w.obstacles().iter().map(|p| (p.x, p.y)).collect(),
    }
}

fn decide(c: &dyn Controller, w: &Plain, p: P) -> usize {
    c.decide(WindowKey::from_bits(w.key(p)).unwrap()).index() as usize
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
        let mut moved = false;
        for &p in &w.modules {
            let dir = decide(c, &w, p);
            if dir == 0 || !w.legal_local(p, dir) {
                continue;
            }
            moved = true;
            if !w.connected_without(p) {
                disconnection = disconnection.or(Some(depth));
                continue;
            }
            let mut next = w.clone();
            next.modules.remove(&p);
            next.modules
                .insert((p.0 + DELTAS[dir].0, p.1 + DELTAS[dir].1));
            if !seen.contains_key(&next.modules) {
                seen.insert(next.modules.clone(), depth + 1);
                queue.push_back(next);
            }
        }
        if !moved {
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
    let cases: [(&[&str], &str); 7] = [
        (&["verify", "builtin:roll", "--rect", "4x5"], "20 modules"),
        // A bound no machine holds is refused before any search grows
        // memory: above the 32-bit state numbers, or above the memory
        // available (2^31 states of 200 bytes is 400 GiB).
        (
            &["verify", "builtin:roll", "--max-states", "1000000000000"],
            "--max-states must be from 1 to 2147483648 states per start, not 1000000000000",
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
        let ex = verify::explore(
            &start.world,
            &verify::Decisions::new(&c),
            5,
            usize::MAX,
            |_| {},
        )
        .unwrap();
        assert!(ex.complete());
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
