//! The obstacle courses (`courses/*.world`) and the hand-written rules that
//! cross them (`rules/eastward-obstacles.lr`): the files parse and are
//! pinned, the goal distance decides success, every course is crossed
//! under the sequential scheduler and its trace replays under the plain
//! model of MODEL.md with its goal, and demonstrations (the obstacle one
//! among them, pinned here) never lean on an obstacle.

use crate::plain;

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::PathBuf;

use lrc::sim::{run_episode, Outcome, SimConfig, Start};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every obstacle course (the files at the top of `courses/`; its
/// folders hold the tunnels, the platforms and the planner's small
/// worlds), named by its path relative to the crate, in sorted order.
fn courses() -> Vec<Start> {
    let files = lrc::io::collect_files(&[root().join("courses")], "world").unwrap();
    files
        .iter()
        .filter(|path| path.parent() == Some(root().join("courses").as_path()))
        .map(|path| {
            let source = lrc::io::read_source(path).unwrap();
            let file = lrc::demo::load_world(&source).unwrap();
            assert!(file.goal_dx.is_some(), "every course sets its goal");
            let name = path.strip_prefix(root()).unwrap().display().to_string();
            file.into_start(name).unwrap()
        })
        .collect()
}

fn hand_rules() -> Box<dyn lrc::runtime::Controller + Send + Sync> {
    lrc::controllers::load(root().join("rules/eastward-obstacles.lr").to_str().unwrap()).unwrap()
}

#[test]
fn the_courses_parse_and_are_pinned() {
    let courses = courses();
    assert!(courses.len() >= 15, "{}", courses.len());
    let mut text = String::new();
    for c in &courses {
        let w = &c.world;
        let _ = writeln!(
            text,
            "{}: goal {}, {} modules, {} obstacle cells",
            c.name,
            c.goal_dx,
            w.modules().len(),
            w.obstacles().len()
        );
        let _ = writeln!(text, "{}\n", lrc::demo::draw(w, &BTreeMap::new()));
        // A course is crossed only past its last obstacle: the goal takes
        // the robot's west end beyond the obstacles' east end (a step up
        // runs on under the robot, so there it is the step's start).
        let west = w.modules().iter().map(|p| p.x).min().unwrap();
        let xs = w.obstacles().iter().map(|p| p.x);
        let past = if c.name.contains("step-up") {
            xs.min().unwrap()
        } else {
            xs.max().unwrap()
        };
        assert!(
            west + c.goal_dx as i32 > past,
            "{}: goal {} leaves the robot before x = {past}",
            c.name,
            c.goal_dx
        );
    }
    insta::assert_snapshot!(text);
}

#[test]
fn the_hand_rules_cross_every_course_and_the_traces_replay_with_their_goal() {
    let rules = hand_rules();
    for c in courses() {
        let cfg = c
            .sim_config(SimConfig::builder().record_trace(true))
            .unwrap();
        let r = run_episode(&c.world, rules.as_ref(), &cfg);
        assert_eq!(r.outcome, Outcome::Success, "{}", c.name);
        assert!(r.com_dx >= c.goal_dx as f64, "{}", c.name);
        let text = r.trace.unwrap().to_jsonl();
        let head = text.lines().next().unwrap();
        assert!(
            head.ends_with(&format!(",\"goal_dx\":{}}}", c.goal_dx)),
            "{}: {head}",
            c.name
        );
        assert_eq!(
            plain::replay(&text),
            Ok("success".to_string()),
            "{}",
            c.name
        );
    }
}

#[test]
fn five_cells_on_a_course_with_goal_12_is_not_a_success() {
    let rules = hand_rules();
    let course = courses()
        .into_iter()
        .find(|c| c.name.ends_with("one-8x8.world"))
        .unwrap()
        .with_goal_dx(12);
    let cfg = course
        .sim_config(SimConfig::builder().record_trace(true))
        .unwrap();
    let r = run_episode(&course.world, rules.as_ref(), &cfg);
    assert_eq!(r.outcome, Outcome::Success);
    assert!(r.com_dx >= 12.0);
    // Replay the trace: the robot had advanced 5 cells long before the
    // end, and the episode went on.
    let n = course.world.modules().len() as i64;
    let start: i64 = course.world.modules().iter().map(|p| p.x as i64).sum();
    let mut sum = start;
    let mut five_at = None;
    let trace = r.trace.unwrap();
    for m in trace.executed() {
        sum += (m.to.x - m.from.x) as i64;
        if five_at.is_none() && sum - start >= 5 * n {
            five_at = Some(m.step);
        }
    }
    let five_at = five_at.unwrap();
    assert!(five_at < r.moves, "{five_at} of {}", r.moves);
    // Cut off at that move, the same episode is a timeout, not a success.
    let short = course
        .sim_config(SimConfig::builder().max_moves(five_at))
        .unwrap();
    let cut = run_episode(&course.world, rules.as_ref(), &short);
    assert_eq!((cut.outcome, cut.moves), (Outcome::Timeout, five_at));
    assert!(cut.com_dx >= 5.0 && cut.com_dx < 12.0, "{}", cut.com_dx);
    // With the default goal the same start succeeds at that very move.
    let five = Start::named("five", course.world.clone()).unwrap();
    let r5 = run_episode(
        &five.world,
        rules.as_ref(),
        &five.sim_config(SimConfig::builder()).unwrap(),
    );
    assert_eq!((r5.outcome, r5.moves), (Outcome::Success, five_at));
}

/// Checks one demonstration text.
fn check(text: &str) -> Result<usize, String> {
    let source = lrc::Source::new("t.demo", text);
    lrc::demo::check_source(&source, 0)
        .map(|d| d[0].moves.len())
        .map_err(|e| e.to_string())
}

#[test]
fn an_obstacle_is_never_substrate_nor_pivot_in_a_replay() {
    // Each pair: the move leaning on an obstacle (refused), and the same
    // move leaning on a module in its place (legal), so the test fails if
    // obstacles were taken for modules, or if the move were illegal anyway.
    let cases = [
        // Slide N along an obstacle column.
        ("A N", ".#\nA#\no#\n==", ".o\nAo\noo\n==", "no substrate"),
        // Slide E along the top of an obstacle row.
        ("A E", "A..\n##.\n===", "A..\noo.\n===", "no substrate"),
        // Swing NE over an obstacle's corner.
        ("A NE", "..\nA#\n==", "..\nAo\n==", "no pivot"),
        // Swing SE off an obstacle's east edge.
        ("A SE", "A.\n#.\n==", "A.\no.\n==", "no pivot"),
        // Swing SW round an obstacle to the west.
        ("A SW", "#A\n..\n==", "oA\n..\n==", "no pivot"),
        // Swing NW out of a corner round an obstacle above.
        ("A NW", ".#\n.A\n==", ".o\n.A\n==", "no pivot"),
    ];
    for (mv, with_obstacle, with_module, why) in cases {
        let mut held = String::new();
        let mut refused = String::new();
        for (out, pic) in [(&mut refused, with_obstacle), (&mut held, with_module)] {
            let rows: Vec<String> = pic.lines().map(|r| format!("  {r}")).collect();
            *out = format!("demo t\nstart\n{}\n{mv}\nend\n", rows.join("\n"));
        }
        let err = check(&refused).unwrap_err();
        assert!(err.contains(why), "{mv} over {with_obstacle:?}: {err}");
        assert_eq!(check(&held), Ok(1), "{mv} over {with_module:?}");
    }
}

#[test]
fn the_obstacle_demonstration_moves_next_to_obstacles_only_with_module_help() {
    // In the committed demonstration, every move that sees an obstacle in
    // its window is legal with the obstacles and the floor taken away (so
    // no obstacle made it legal), and the NW and SW moves are among them.
    let set = lrc::demo::load(&[root().join("demos/obstacle-4x4.demo")]).unwrap();
    let demo = &set.demos[0];
    let mut beside = Vec::new();
    for m in &demo.moves {
        // An obstacle in the mover's 5×5 window.
        let near = (-2..=2)
            .any(|dx| (-2..=2).any(|dy| m.before.obstacles().contains(&m.from.offset(dx, dy))));
        if !near {
            continue;
        }
        let bare = lrc::lattice::World::new(false, m.before.modules().iter().copied(), []).unwrap();
        assert!(
            lrc::lattice::check_move(&bare, m.from, m.dir).is_ok(),
            "move {} {} at {} leans on an obstacle",
            m.module,
            m.dir,
            m.location.line
        );
        beside.push(m.dir.name());
    }
    assert!(
        beside.contains(&"NW") && beside.contains(&"SW"),
        "{beside:?}"
    );
    assert!(beside.len() > 20, "{}", beside.len());
}

#[test]
fn the_obstacle_demonstration_is_pinned() {
    // What `lrc demos check demos/obstacle-4x4.demo` reports, and where each
    // module went.
    let mut set = lrc::demo::load(&[root().join("demos/obstacle-4x4.demo")]).unwrap();
    set.files[0].path = "demos/obstacle-4x4.demo".into();
    let labelled = lrc::dataset::LabelledSet::new(&set);
    let (ts, relabels) = (labelled.training_set(), labelled.relabels());
    let report = lrc::render::demos::check_report(&set, ts, relabels);
    let demo = &set.demos[0];
    let mut text = format!(
        "{}\nstart:\n{}\n",
        report.lines().take(2).collect::<Vec<_>>().join("\n"),
        lrc::demo::draw(&demo.start, &demo.names)
    );
    let end = &demo.moves.last().unwrap().after;
    let mut names = demo.names.clone();
    for m in &demo.moves {
        names.insert(m.module, m.to);
    }
    let _ = write!(text, "end:\n{}", lrc::demo::draw(end, &names));
    insta::assert_snapshot!(text);
    assert_eq!(demo.moves.len(), 184);
    // It ends as the same 4×4 square, past the obstacle.
    let west = end.modules().iter().map(|p| p.x).min().unwrap();
    assert_eq!(west, 7);
    let square = lrc::lattice::World::rectangle(4, 4);
    let shifted: Vec<_> = square.modules().iter().map(|p| p.offset(7, 0)).collect();
    assert!(end.modules().iter().eq(shifted.iter()));
}

/// The main job's `demos/` and the terrain gait's `terrain/` learn from
/// people and the planners only: every file is people's (no header, at the
/// top of its folder) or taught by `builtin:repair` or `builtin:planner`
/// (under `FOLDER/taught/`); no hand-written table teaches either, and the
/// taught files hold labels.
#[test]
fn demos_and_terrain_are_written_by_people_or_taught_by_the_planners() {
    use lrc::demo::Author;
    for folder in ["demos", "terrain"] {
        let set = lrc::demo::load(&[root().join(folder)]).unwrap();
        let (mut people, mut taught) = (0, 0);
        for f in &set.files {
            let rel = std::path::Path::new(&f.path)
                .strip_prefix(root())
                .map(|p| p.display().to_string())
                .unwrap_or_else(|_| f.path.clone());
            match &f.author {
                Author::People => {
                    people += 1;
                    assert_eq!(
                        std::path::Path::new(&rel).parent(),
                        Some(std::path::Path::new(folder)),
                        "{rel}: people's files sit at the top of {folder}/"
                    );
                }
                Author::Taught(t) => {
                    taught += 1;
                    assert!(
                        t.teacher.starts_with("builtin:planner") || t.teacher == "builtin:repair",
                        "{rel} is taught by {}",
                        t.teacher
                    );
                    assert!(rel.starts_with(&format!("{folder}/taught/")), "{rel}");
                }
            }
        }
        assert!(
            people >= 2 && taught >= 1,
            "{folder}: {people} people's, {taught} taught"
        );
        let samples = lrc::dataset::TrainingSet::from_demos(&set).samples;
        assert!(samples.iter().any(|s| !set.by_people(s.origin.demo)));
    }
}

/// Every start in a folder of world files, with its goal.
fn worlds_in(folder: &str) -> Vec<Start> {
    let files = lrc::io::collect_files(&[root().join(folder)], "world").unwrap();
    files
        .iter()
        .map(|path| {
            let file = lrc::demo::load_world(&lrc::io::read_source(path).unwrap()).unwrap();
            let name = path.strip_prefix(root()).unwrap().display().to_string();
            file.into_start(name).unwrap()
        })
        .collect()
}

/// Every table lrc ships (`rules/*.lr`: the hand rules and the main job's
/// output), guarded, on worlds none of them was written, taught or
/// enumerated on as well as on `courses/` and `shapes/`: 40 generated
/// obstacle courses, half without a floor, under the sequential scheduler
/// and three random seeds. No episode ends `disconnected`.
#[test]
fn no_shipped_table_disconnects_the_robot_on_courses_shapes_or_generated_worlds() {
    use lrc::sim::{RunMatrix, Scheduler, StartSet};
    let mut starts = StartSet::new();
    for start in worlds_in("courses")
        .into_iter()
        .chain(worlds_in("shapes"))
        .chain(lrc::sim::generated_courses(2026, 40))
    {
        starts.push(start);
    }
    let matrix = RunMatrix::builder(starts)
        .schedulers(&[Scheduler::Sequential, Scheduler::Random])
        .seeds(3)
        .build()
        .unwrap();
    let tables = lrc::io::collect_files(&[root().join("rules")], "lr").unwrap();
    assert!(tables.len() >= 3, "{tables:?}");
    for path in tables {
        let table = lrc::rules::parse(&lrc::io::read_source(&path).unwrap()).unwrap();
        assert!(
            table.header().guarded(),
            "{} opts out of the guard",
            path.display()
        );
        let report = lrc::sim::eval(&matrix, &table.controller(), &lrc::progress::Silent);
        let cut: Vec<String> = report
            .results
            .iter()
            .filter(|r| matches!(r.outcome, Outcome::Disconnected { .. }))
            .map(|r| format!("{} {} seed {}", r.world, r.scheduler, r.seed))
            .collect();
        assert!(cut.is_empty(), "{}: {cut:?}", path.display());
        assert_eq!(report.total, matrix.runs().len());
    }
}
