//! `lrc teach DEMOS…`: run the compiled table on a start set, find each
//! failing episode's first wrong decision, write stubs for a person
//! (`--stubs`) or record a teacher's answers and recompile round after
//! round (`--teacher`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use lrc::compile::CompileConfig;
use lrc::learn::{GridSettings, ModelKind, Spacing, C_RANGE, GAMMA_RANGE};
use lrc::sim::{Rects, StartDefaults, StartSet, StartSpec};
use lrc::teach::{self, TeachConfig};

mod ask;

/// Run the table compiled from the demonstrations on the start set (the
/// sequential scheduler and the random one, seeds 0..--seeds), report each
/// failing episode's first wrong decision and the hazard windows. With
/// --stubs, write one demonstration stub per distinct failure; with
/// --teacher, record the teacher's answers where the table's episodes
/// decide otherwise as demonstrations (--taught) and recompile, round after
/// round, until --target or --rounds. Exit 0 when the last table meets the
/// target (without a teacher: every episode succeeds), 1 otherwise.
#[derive(clap::Args)]
pub struct Args {
    /// `.demo` files or folders holding them: the demonstrations people
    /// wrote (and completed stubs).
    #[arg(required = true)]
    demos: Vec<PathBuf>,
    /// The examination's start set [default: 2..8x2..8, sequential and
    /// random seeds 0..10]: teach on `--seed 10 --seeds 20` and the seeds
    /// 0..10 that `lrc eval --seeds 10` counts stay unseen.
    #[command(flatten)]
    starts: crate::flags::StartArgs,
    #[command(flatten)]
    episodes: crate::flags::EpisodeArgs,
    /// A fixed C for the SVM [default: the LOOCV grid].
    #[arg(long)]
    c: Option<f64>,
    /// A fixed gamma [default: the LOOCV grid].
    #[arg(long)]
    gamma: Option<f64>,
    /// Compile with --unguarded (the tables' moves are not checked by the
    /// guard; by default they are).
    #[arg(long)]
    unguarded: bool,
    /// Write one demonstration stub per distinct failure into this folder.
    #[arg(long)]
    stubs: Option<PathBuf>,
    /// The teacher: a rule table (.lr), a model (.json) or builtin:NAME.
    #[arg(long)]
    teacher: Option<String>,
    /// Where the teacher's demonstrations go, one file per round.
    #[arg(long, default_value = "demos/taught")]
    taught: PathBuf,
    /// Rounds of teaching at most.
    #[arg(long, default_value_t = 5)]
    rounds: usize,
    /// Stop when both schedulers succeed on this share of their episodes.
    #[arg(long, default_value_t = 0.95)]
    target: f64,
    /// Lessons recorded per round at most.
    #[arg(long, default_value_t = 400)]
    max_lessons: usize,
    /// What each round examines and repairs: `table`, the table compiled
    /// from its demonstrations, or `model`, the learned model behind the
    /// guard (no enumeration and no minimiser per round, so rounds of large
    /// tables take seconds, not minutes; only the last round is compiled,
    /// and its table is examined once more at the end). The table equals
    /// the model on every window it collected, not on every window.
    #[arg(long, value_enum, default_value_t = ExamineArg::Table)]
    examine: ExamineArg,
    /// What a round that does worse than the one before does with its
    /// lessons: `halve`, try again with the first half, down to one, then
    /// stop; or `one-by-one`, try each in order with those kept so far and
    /// keep it where the round does no worse (one training and examination
    /// per lesson: meant for `--examine model`).
    #[arg(long, value_enum, default_value_t = WithdrawArg::Halve)]
    withdraw: WithdrawArg,
    /// Write the learning curve (success per round) as SVG here.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Write the teacher's answers where they contradict a label people
    /// gave by a move or decision as a `corrections` file here, for a
    /// person to review (keep what they accept), and stop: no rounds run.
    #[arg(long, requires = "teacher")]
    corrections: Option<PathBuf>,
    /// Overwrite a non-empty --stubs or --taught folder, or a --corrections file.
    #[arg(long)]
    force: bool,
    /// Also verify each round's table under every turn order (as `lrc
    /// verify`) on these small rectangles (ROWSxCOLS, ranges allowed;
    /// repeatable) and teach the configurations where it goes wrong first.
    #[arg(long, value_name = "ROWSxCOLS")]
    verify_rect: Vec<Rects>,
    /// States per start of those searches.
    #[arg(long, default_value_t = 200_000)]
    verify_max_states: usize,
    /// Before round 0, record the teacher's sequential episode on these
    /// rectangles (ROWSxCOLS, ranges allowed; repeatable) as `decisions
    /// only` demonstrations (`base-…demo` in --taught): a base consistent
    /// with the teacher.
    #[arg(long, value_name = "ROWSxCOLS")]
    base: Vec<Rects>,
    /// Before round 0, search every configuration of these small
    /// rectangles (ROWSxCOLS, ranges allowed; repeatable) with the planner
    /// (--teacher builtin:planner…, whose bounds apply) and label every
    /// window they show once, consistently across all of them (the move
    /// that brings the goal nearer wherever the window appears, else STAY,
    /// then a greedy cover so that almost every configuration keeps a
    /// module that moves; people's labels are kept). The rounds' teacher
    /// then answers a window the labels give a move by that move, lets the
    /// table's STAY stand, and judges other moves by the plan.
    #[arg(long, value_name = "ROWSxCOLS")]
    cover: Vec<Rects>,
    /// Also every start world (`.world` file, with its goal) in this folder
    /// (repeatable).
    #[arg(long, value_name = "DIR")]
    cover_worlds: Vec<PathBuf>,
    /// With --cover: also teach, every round, each cover label the table
    /// decides otherwise, not only those of the windows its episodes visit
    /// (many more labels: a slower compile, and measured worse).
    #[arg(long)]
    cover_all: bool,
    /// The goal distance of the --cover rectangles, in cells.
    #[arg(long, default_value_t = 3)]
    cover_goal: u32,
    /// With --cover: in the examination's episodes, a window the labels do
    /// not know is answered by the planner on starts of at most this many
    /// modules, and not at all on larger ones.
    #[arg(long, default_value_t = 12)]
    plan_modules: usize,
    /// Write the last round's table here (`.lr`, as `lrc compile` of the
    /// demonstrations and the taught files would).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Failures listed per round at most.
    #[arg(long, default_value_t = 8)]
    show: usize,
    /// Ask a person instead of a teacher: each failing episode's first
    /// wrong decision as a question (the world, the asked module `A`, its
    /// window, the legal answers), read an answer line from stdin (`E`,
    /// `NE`, …, `STAY`, `skip`, `quit`; end of input is `quit`), write each
    /// round's answers as people's demonstrations to
    /// DEMOS/answers/round-NN.demo and recompile, until --target or
    /// --rounds. The first DEMOS must be a folder. --c and --gamma default
    /// to 1000 and 0.05 here.
    #[arg(long, conflicts_with_all = ["teacher", "stubs", "corrections"])]
    ask: bool,
    /// With --ask: answers per round before recompiling.
    #[arg(long, default_value_t = 10, requires = "ask")]
    per_round: usize,
    /// With --ask, a simulation aid: answer every question as this table
    /// (.lr) would (its decision, STAY where that would disconnect), to
    /// measure how many answers the loop needs. Not a person.
    #[arg(long, value_name = "TABLE", requires = "ask")]
    answer_with: Option<String>,
}

/// `--examine`: what each round examines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum ExamineArg {
    /// The table compiled from the round's demonstrations.
    Table,
    /// The learned model behind the guard; only the last round is compiled.
    Model,
}

/// `--withdraw`: what a round that did worse does with its lessons.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum WithdrawArg {
    /// Try again with the first half of them, down to one.
    Halve,
    /// Try them one at a time, keeping each that does no harm.
    OneByOne,
}

/// The teacher of a run: as loaded, or the planner behind the labels of
/// `--cover`.
enum Teacher {
    Any(lrc::controllers::AnyDecider),
    Covered(lrc::plan::Covered),
    Repair(teach::Repair),
}

impl Teacher {
    fn decider(&self) -> &dyn lrc::sim::Decider {
        match self {
            Teacher::Any(t) => t.decider(),
            Teacher::Covered(c) => c,
            Teacher::Repair(r) => r,
        }
    }

    fn window(&self) -> Option<&dyn lrc::runtime::Controller> {
        match self {
            Teacher::Any(t) => t.window(),
            Teacher::Covered(_) | Teacher::Repair(_) => None,
        }
    }
}

/// `--cover`: the planner's searches of the cover starts, every window they
/// show labelled consistently (people's labels kept), as the round's
/// standing labels and the teacher that answers by them.
fn cover(
    args: &Args,
    teacher: lrc::controllers::AnyDecider,
    demos: &lrc::demo::DemoSet,
) -> lrc::Result<(lrc::plan::Covered, Vec<teach::Standing>)> {
    let lrc::controllers::AnyDecider::Planner(planner) = teacher else {
        return Err(lrc::Error::usage(
            "--cover and --cover-worlds label windows with the planner: the teacher must be builtin:planner",
        ));
    };
    if args.cover_goal == 0 {
        return Err(lrc::Error::usage("--cover-goal must be at least 1"));
    }
    let mut starts = StartSet::new();
    for r in &args.cover {
        let mut rects = StartSet::new();
        rects.add_rects(*r)?;
        for start in rects.iter().cloned() {
            starts.push(start.with_goal_dx(args.cover_goal));
        }
    }
    for dir in &args.cover_worlds {
        crate::add_world_files(&mut starts, dir)?;
    }
    let starts = starts.to_vec();
    let mut plans = Vec::new();
    for start in &starts {
        let plan = planner
            .plan(&start.world, start.goal_dx)
            .map_err(|e| lrc::sim::for_start(e.into_error(planner.settings()), &start.name))?;
        plans.push(plan);
    }
    // People's labels (by a move or a decision) are kept as they are.
    let explicit = lrc::dataset::TrainingSet::explicit_keys(demos);
    let mut fixed = std::collections::BTreeMap::new();
    for s in &lrc::dataset::TrainingSet::from_demos(demos).samples {
        if explicit.contains(&s.key) {
            fixed.entry(s.key).or_insert(s.label);
        }
    }
    let refs: Vec<&lrc::plan::Plan> = plans.iter().map(|p| &**p).collect();
    let labelling = lrc::plan::consistent_labels(&refs, &fixed);
    outln!(
        "cover: {} starts, {}",
        starts.len(),
        labelling.report.text()
    );
    let standing = labelling
        .labels
        .iter()
        .filter(|(key, _)| args.cover_all && !fixed.contains_key(key))
        .map(|(&key, &(label, w))| teach::Standing {
            key,
            world: lrc::plan::cover::witness_world(&refs, w),
            at: w.at,
            label,
            source: format!(
                "{} configuration {} ({} moves from the goal)",
                starts[w.plan].name, w.state, w.distance
            ),
        })
        .collect();
    Ok((
        lrc::plan::Covered::new(&labelling, planner, args.plan_modules),
        standing,
    ))
}

/// Refuses a folder that exists and holds files, unless `force`.
fn check_empty(dir: &Path, flag: &str, force: bool) -> lrc::Result<()> {
    if !force && lrc::io::folder_has_entries(dir)? {
        return Err(lrc::Error::usage(format!(
            "{flag} {}: the folder is not empty (give --force to overwrite)",
            dir.display()
        )));
    }
    Ok(())
}

/// With `--force`, the files an earlier run wrote into `dir` that this run
/// does not write again are removed (`written` are this run's names), so a
/// folder never mixes two runs: `lrc`'s own files only, told by `ours`.
fn remove_stale(
    dir: &Path,
    written: &[String],
    ours: impl Fn(&str, &lrc::Source) -> bool,
) -> lrc::Result<()> {
    let removed = lrc::io::remove_stale_demos(dir, |name, source| {
        !written.iter().any(|w| w == name) && ours(name, source)
    })?;
    for path in removed {
        outln!("removed {} (an earlier run's)", path.display());
    }
    Ok(())
}

/// A stub's file name as `teach::stubs` writes it: `stub-NNN.demo`.
fn is_stub_name(name: &str) -> bool {
    name.strip_prefix("stub-")
        .and_then(|n| n.strip_suffix(".demo"))
        .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
}

fn create_dir(dir: &Path) -> lrc::Result<()> {
    lrc::io::create_folder(dir)
}

fn share(t: (usize, usize)) -> String {
    format!(
        "{}/{} ({:.1}%)",
        t.0,
        t.1,
        if t.1 == 0 {
            0.0
        } else {
            100.0 * t.0 as f64 / t.1 as f64
        }
    )
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    if !(0.0..=1.0).contains(&args.target) {
        return Err(lrc::Error::usage("--target must be between 0 and 1"));
    }
    let mut grid = GridSettings::builder(ModelKind::Svm);
    if let Some(g) = crate::compile::fixed(args.c, Spacing::Geometric, "c", &C_RANGE)? {
        grid = grid.c(g);
    }
    if let Some(g) = crate::compile::fixed(args.gamma, Spacing::Linear, "gamma", &GAMMA_RANGE)? {
        grid = grid.gamma(g);
    }
    let exam = crate::flags::run_matrix(&args.starts, &args.episodes, None, &StartDefaults::TEACH)?;
    // The examination reports both schedulers' shares, and the target is
    // met on both.
    if exam.schedulers().len() != 2 {
        return Err(lrc::Error::usage(
            "--scheduler: lrc teach examines both schedulers (sequential,random)",
        ));
    }
    let starts = exam.starts().clone();
    if let Some(dir) = &args.stubs {
        check_empty(dir, "--stubs", args.force)?;
    }
    let teacher = match &args.teacher {
        Some(t) => {
            // A teacher that does not load is the first thing to say.
            let teacher = if t == teach::REPAIR_TEACHER {
                None
            } else {
                Some(lrc::controllers::load_decider(t)?.decider)
            };
            match &args.corrections {
                // Only the proposals are written: no round runs.
                Some(file) => {
                    lrc::io::check_output_folder(file)?;
                    if lrc::io::exists(file) && !args.force {
                        return Err(lrc::Error::usage(format!(
                            "--corrections {}: the file exists (give --force to overwrite)",
                            file.display()
                        )));
                    }
                }
                None => check_empty(&args.taught, "--taught", args.force)?,
            }
            Some(teacher)
        }
        None => None,
    };
    if let Some(svg) = &args.svg {
        lrc::io::check_output_folder(svg)?;
    }
    if let Some(out) = &args.output {
        lrc::io::check_output_folder(out)?;
    }
    let mut verify = StartSet::new();
    for r in &args.verify_rect {
        verify.add_rects(*r)?;
    }
    if !verify.is_empty() {
        lrc::teach::check_verify_starts(&verify)?;
    }
    if args.verify_max_states == 0 {
        return Err(lrc::Error::usage("--verify-max-states must be at least 1"));
    }
    if !verify.is_empty() {
        crate::check_state_bound("--verify-max-states", args.verify_max_states)?;
    }
    if args.ask {
        return ask::run(&args, exam);
    }
    let demos = lrc::demo::load(&args.demos)?;
    lrc::controllers::check_teachers(&demos)?;
    let (teacher, standing) = match teacher {
        Some(None) if !args.cover.is_empty() || !args.cover_worlds.is_empty() => {
            return Err(lrc::Error::usage(
                "--cover and --cover-worlds label windows with the planner: the teacher must be builtin:planner, not builtin:repair",
            ))
        }
        Some(None) => (Some(Teacher::Repair(teach::Repair)), Vec::new()),
        Some(Some(t)) if !args.cover.is_empty() || !args.cover_worlds.is_empty() => {
            let (covered, standing) = cover(&args, t, &demos)?;
            (Some(Teacher::Covered(covered)), standing)
        }
        Some(Some(t)) => (Some(Teacher::Any(t)), Vec::new()),
        None if !args.cover.is_empty() || !args.cover_worlds.is_empty() => {
            return Err(lrc::Error::usage(
                "--cover and --cover-worlds label windows with the planner: give --teacher builtin:planner",
            ))
        }
        None => (None, Vec::new()),
    };
    let compile = CompileConfig::builder(ModelKind::Svm)
        .grid(grid.build())
        .matrix(
            StartSpec {
                worlds: starts.to_vec(),
                ..StartSpec::default()
            }
            .run_matrix(&StartDefaults::COMPILE)?,
        )
        .guarded(!args.unguarded)
        // Nothing in teaching reads the comparison on episodes the
        // enumeration did not run, and it is a tenth of a compile.
        .held_out(false)
        .build()?;
    let mut base = StartSet::new();
    for r in &args.base {
        base.add_rects(*r)?;
    }
    let cfg = TeachConfig::builder(compile)
        .command(crate::command_line())
        .exam(exam)
        .rounds(args.rounds)
        .target(args.target)
        .max_lessons(args.max_lessons)
        .verify(verify.to_vec())
        .base(base.to_vec())
        .standing(standing)
        .verify_max_states(args.verify_max_states)
        .taught_dir(args.taught.display().to_string())
        .repair(matches!(teacher, Some(Teacher::Repair(_))))
        .examine(match args.examine {
            ExamineArg::Table => teach::Examine::Table,
            ExamineArg::Model => teach::Examine::Model,
        })
        .withdraw(match args.withdraw {
            WithdrawArg::Halve => teach::Withdraw::Halve,
            WithdrawArg::OneByOne => teach::Withdraw::OneByOne,
        })
        .build()?;
    let bars = crate::bars::Bars::from_env();

    let Some(teacher) = teacher else {
        // One examination, and stubs for a person.
        let compiled = lrc::compile::compile(&demos, cfg.compile(), &bars)?;
        let exam = teach::examine(
            cfg.exam(),
            &compiled.table,
            None,
            &Default::default(),
            &bars,
        )?;
        outln!(
            "table: sequential {}, random {}, hazard windows {}",
            share(exam.sequential),
            share(exam.random),
            exam.hazards
        );
        for f in exam.failures.iter().take(args.show) {
            outln!("  {}", f.describe());
        }
        if exam.failures.len() > args.show {
            outln!("  … {} failing episodes in all", exam.failures.len());
        }
        if let Some(out) = &args.output {
            lrc::io::write_atomic(out, compiled.text.as_bytes())?;
            outln!("wrote {}", out.display());
        }
        if let Some(dir) = &args.stubs {
            let stubs = teach::stubs(&exam.failures, &args.demos[0].display().to_string())?;
            create_dir(dir)?;
            for (name, text) in &stubs {
                lrc::io::write_atomic(&dir.join(name), text.as_bytes())?;
            }
            if args.force {
                let names: Vec<String> = stubs.iter().map(|(n, _)| n.clone()).collect();
                remove_stale(dir, &names, |name, _| is_stub_name(name))?;
            }
            outln!(
                "wrote {} stubs (one per distinct failure) to {}",
                stubs.len(),
                dir.display()
            );
        }
        return Ok(if exam.failures.is_empty() {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        });
    };

    let teacher_name = args.teacher.clone().unwrap_or_default();
    let labelled = lrc::dataset::LabelledSet::new(&demos);
    let explicit = labelled.explicit_keys();
    let people_windows = labelled.people_keys().len();
    let human = labelled.into_training_set();
    // A window controller is asked about every window people labelled; the
    // planner needs a start world and a goal, which a demonstration's
    // window does not give, so it is not.
    let contra = match teacher.window() {
        Some(window) => teach::contradictions(&human, window),
        None if args.corrections.is_some() => {
            return Err(lrc::Error::usage(format!(
                "--corrections asks the teacher about the windows people labelled, alone; {teacher_name} needs a start world and a goal"
            )))
        }
        None => Vec::new(),
    };
    // The contradictions of labels people gave by a move or decision: never
    // taught, listed, and what `--corrections` proposes.
    let explicit_contra: Vec<_> = contra
        .iter()
        .copied()
        .filter(|(k, _, _)| explicit.contains(k))
        .collect();
    let by_move = explicit_contra.len();
    outln!(
        "teacher {teacher_name}: contradicts {} of {} labelled windows, {people_windows} of them labelled by people ({by_move} labelled by people by a move or decision, never taught; {} only by an inferred STAY or a teacher, which the teacher's decision may override)",
        contra.len(),
        human
            .samples
            .iter()
            .map(|s| s.key)
            .collect::<std::collections::BTreeSet<_>>()
            .len(),
        contra.len() - by_move
    );
    // The explicit contradictions per demonstration (they are never taught:
    // where they matter, the mixture walks neither gait).
    let mut per_demo: std::collections::BTreeMap<&str, usize> = Default::default();
    for (key, _, _) in &explicit_contra {
        if let Some(s) = human.samples.iter().find(|s| s.key == *key) {
            *per_demo
                .entry(human.demos[s.origin.demo].name.as_str())
                .or_default() += 1;
        }
    }
    if !per_demo.is_empty() {
        let list: Vec<String> = per_demo.iter().map(|(d, n)| format!("{d} {n}")).collect();
        outln!(
            "  labelled by a move or decision, per demonstration: {}",
            list.join(", ")
        );
    }
    for (key, h, t) in explicit_contra.iter().take(3) {
        outln!("  conflict: people say {h}, the teacher {t}:");
        for line in key.to_string().lines() {
            outln!("    {line}");
        }
    }
    if let Some(file) = &args.corrections {
        return match teach::corrections_text(
            &demos,
            &human,
            &explicit_contra,
            &teacher_name,
            Some(&crate::command_line()),
        )? {
            Some((text, n)) => {
                lrc::io::write_atomic(file, text.as_bytes())?;
                outln!(
                    "wrote {n} proposed corrections to {}: review them, keep those you accept, add the file to the demonstrations",
                    file.display()
                );
                Ok(ExitCode::SUCCESS)
            }
            None => {
                outln!("no corrections to propose: the teacher agrees with every label people gave by a move or decision");
                Ok(ExitCode::SUCCESS)
            }
        };
    }
    outln!("round  labels (people + teacher)  added  sequential        random            hazards  failing  verified  yielded");
    create_dir(&args.taught)?;
    let covering = args.cover_all;
    let (rounds, compiled) = teach::teach(
        &demos,
        teacher.decider(),
        &teacher_name,
        &cfg,
        &bars,
        |r| {
            if let Some(step) = r.one_by_one {
                outln!(
                    "{:>5}  lesson {} of {} with the {} kept: {} sequential, {} random: {}",
                    r.round,
                    step.lesson,
                    step.of,
                    step.with,
                    share(r.exam.sequential),
                    share(r.exam.random),
                    if step.kept { "kept" } else { "withdrawn" },
                );
                return;
            }
            if r.rejected {
                let then = if r.retried_one_by_one {
                    "tried one at a time".to_string()
                } else if r.retried > 0 {
                    format!("tried again with the first {} of them", r.retried)
                } else {
                    format!("round {}'s table kept", r.round - 1)
                };
                outln!(
                    "{:>5}  did worse than round {} ({} sequential, {} random): its lessons withdrawn, {then}",
                    r.round,
                    r.round - 1,
                    share(r.exam.sequential),
                    share(r.exam.random),
                );
                return;
            }
            let verified = match &r.verified {
                Some(v) => format!("{}/{} clean", v.clean, v.starts),
                None => "-".to_string(),
            };
            outln!(
                "{:>5}  {:>6} + {:<19} {:>5}  {:<17} {:<17} {:>7}  {:>7}  {:<9} {}",
                r.round,
                r.human_labels,
                r.taught_labels,
                r.added,
                share(r.exam.sequential),
                share(r.exam.random),
                r.exam.hazards,
                r.exam.failures.len(),
                verified,
                r.yielded
            );
            if covering {
                outln!(
                    "       the cover's labels: {} decided otherwise by this round's table",
                    r.standing_missed
                );
            }
        },
    )?;
    // Written when the loop is done: a round that did worse withdraws the
    // lessons of the round before.
    for (name, text) in rounds.iter().flat_map(|r| &r.taught) {
        lrc::io::write_atomic(&args.taught.join(name), text.as_bytes())?;
    }
    if args.force {
        let names: Vec<String> = rounds
            .iter()
            .flat_map(|r| r.taught.iter().map(|(n, _)| n.clone()))
            .collect();
        remove_stale(&args.taught, &names, |_, source| {
            lrc::demo::is_taught(source)
        })?;
    }
    let last = rounds
        .iter()
        .rev()
        .find(|r| !r.rejected)
        .expect("round 0 is never rejected");
    if let Some(out) = &args.output {
        lrc::io::write_atomic(out, compiled.text.as_bytes())?;
        outln!("wrote {} (the last kept round's table)", out.display());
    }
    let cuts: usize = rounds
        .iter()
        .map(|r| r.exam.teacher_cuts + r.verified.as_ref().map_or(0, |v| v.teacher_cuts))
        .sum();
    if cuts > 0 {
        outln!("{cuts} visited decisions where the teacher's own move would disconnect the robot were not taught");
    }
    if let Some(svg) = &args.svg {
        lrc::io::write_atomic(svg, teach::curve_svg(&rounds).as_bytes())?;
    }
    // The rounds examined the model: the table that is written is examined
    // now, and the exit code is its.
    let table_exam = match cfg.examined() {
        teach::Examine::Table => None,
        teach::Examine::Model => {
            let exam = teach::examine(
                cfg.exam(),
                &compiled.table,
                None,
                &Default::default(),
                &bars,
            )?;
            outln!(
                "the last kept round's table: sequential {}, random {} (its model: {}, {})",
                share(exam.sequential),
                share(exam.random),
                share(last.exam.sequential),
                share(last.exam.random),
            );
            Some(exam)
        }
    };
    let exam = table_exam.as_ref().unwrap_or(&last.exam);
    let met = |t: (usize, usize)| t.1 == 0 || t.0 as f64 >= args.target * t.1 as f64;
    Ok(if met(exam.sequential) && met(exam.random) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
