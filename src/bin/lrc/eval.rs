//! `lrc eval`: a controller on every rectangle of a matrix (and on world
//! files), under one or both schedulers.

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::sim::{self, Rects, RunMatrix, Scheduler, Span, StartSet};

/// Run every configuration and print a rows × cols table of outcomes and
/// the totals (exit 0 when all succeed, 1 otherwise).
#[derive(clap::Args)]
pub struct Args {
    /// The controller: a trained model (.json), a rule table (.lr) or
    /// builtin:NAME (stay, east, roll, caterpillar, planner).
    pub controller: String,
    /// The rows of the rectangles, an inclusive range.
    #[arg(long, default_value = "2..8")]
    pub rows: Span,
    /// The columns of the rectangles, an inclusive range.
    #[arg(long, default_value = "2..8")]
    pub cols: Span,
    /// Also every start world (`.world` file) in this folder.
    #[arg(long)]
    pub worlds: Option<PathBuf>,
    /// The schedulers (comma-separated or repeated): sequential, random.
    #[arg(long, value_delimiter = ',', default_value = "sequential")]
    pub scheduler: Vec<Scheduler>,
    /// How many seeds the random scheduler runs (first-seed..first-seed + N).
    #[arg(long, default_value_t = 1)]
    pub seeds: u64,
    /// The random scheduler's first seed (measure on seeds a teaching
    /// loop or an enumeration never ran).
    #[arg(long, default_value_t = 0)]
    pub first_seed: u64,
    /// The move budget of each episode [default: max(1000, 100 × modules)].
    #[arg(long)]
    pub max_moves: Option<u64>,
    /// Print the results as JSON.
    #[arg(long)]
    pub json: bool,
    /// Also N random obstacle courses (half with a floor, half standing on
    /// a strip of obstacles with none), drawn from --generated-seed.
    #[arg(long, default_value_t = 0)]
    pub generated: u64,
    /// The seed of the random obstacle courses.
    #[arg(long, default_value_t = 0)]
    pub generated_seed: u64,
    /// Write the outcome matrix as SVG here.
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let loaded = lrc::controllers::load_decider(&args.controller)?;
    if let Some(warning) = &loaded.warning {
        eprintln!("{warning}");
    }
    let decider = loaded.decider;
    let mut starts = StartSet::rectangles(Rects::new(args.rows, args.cols))?;
    if let Some(dir) = &args.worlds {
        crate::add_world_files(&mut starts, dir)?;
    }
    if args.generated > 0 {
        if args.generated > 10_000 {
            return Err(lrc::Error::usage(format!(
                "--generated {}: at most 10000 courses",
                args.generated
            )));
        }
        for start in lrc::sim::generated_courses(args.generated_seed, args.generated) {
            starts.push(start);
        }
    }
    let mut b = RunMatrix::builder(starts)
        .schedulers(&args.scheduler)
        .seeds(args.seeds)
        .first_seed(args.first_seed);
    if let Some(m) = args.max_moves {
        b = b.max_moves(m);
    }
    let matrix = b.build()?;
    let report = sim::eval_decided(&matrix, decider.decider(), &crate::bars::Bars::from_env())?;
    if let Some(path) = &args.svg {
        lrc::io::write_atomic(path, sim::matrix_svg(&report).as_bytes())?;
    }
    if args.json {
        outln!("{}", report.to_json());
    } else {
        out!("{}", report.table());
    }
    Ok(if report.success == report.total {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
