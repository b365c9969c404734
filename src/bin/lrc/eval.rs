//! `lrc eval`: a controller on every rectangle of a matrix (and on world
//! files), under one or both schedulers.

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::sim::{self, EvalConfig, Scheduler, StartWorld};

/// Run every configuration and print a rows × cols table of outcomes and
/// the totals (exit 0 when all succeed, 1 otherwise).
#[derive(clap::Args)]
pub struct Args {
    /// The controller: a trained model (.json), a rule table (.lr) or
    /// builtin:NAME (stay, east, roll, caterpillar).
    pub controller: String,
    /// The rows of the rectangles, an inclusive range.
    #[arg(long, value_parser = sim::parse_range, default_value = "2..8")]
    pub rows: (u32, u32),
    /// The columns of the rectangles, an inclusive range.
    #[arg(long, value_parser = sim::parse_range, default_value = "2..8")]
    pub cols: (u32, u32),
    /// Also every start world (`.world` file) in this folder.
    #[arg(long)]
    pub worlds: Option<PathBuf>,
    /// The schedulers (comma-separated or repeated): sequential, random.
    #[arg(long, value_delimiter = ',', default_value = "sequential")]
    pub scheduler: Vec<Scheduler>,
    /// How many seeds (0..N) the random scheduler runs.
    #[arg(long, default_value_t = 1)]
    pub seeds: u64,
    /// The move budget of each episode [default: max(1000, 100 × modules)].
    #[arg(long)]
    pub max_moves: Option<u64>,
    /// Print the results as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the outcome matrix as SVG here.
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let controller = lrc::controllers::load(&args.controller)?;
    let total: u64 = (args.rows.0..=args.rows.1)
        .map(|r| {
            (args.cols.0..=args.cols.1)
                .map(|c| r as u64 * c as u64)
                .sum::<u64>()
        })
        .sum();
    if total > sim::MAX_MODULES * 10 {
        return Err(lrc::Error::usage(format!(
            "the rectangles of --rows {}..{} --cols {}..{} hold {total} modules in all; at most {}",
            args.rows.0,
            args.rows.1,
            args.cols.0,
            args.cols.1,
            sim::MAX_MODULES * 10
        )));
    }
    let mut worlds: Vec<StartWorld> = Vec::new();
    for rows in args.rows.0..=args.rows.1 {
        for cols in args.cols.0..=args.cols.1 {
            worlds.push(StartWorld::rectangle(rows, cols));
        }
    }
    if let Some(dir) = &args.worlds {
        worlds.extend(crate::world_files(dir)?);
    }
    let mut b = EvalConfig::builder()
        .schedulers(&args.scheduler)
        .seeds(args.seeds);
    if let Some(m) = args.max_moves {
        b = b.max_moves(m);
    }
    let cfg = b.build()?;
    let report = sim::eval(&worlds, &controller, &cfg);
    if let Some(path) = &args.svg {
        lrc::io::write_atomic(path, sim::matrix_svg(&report).as_bytes())?;
    }
    if args.json {
        println!("{}", report.to_json());
    } else {
        print!("{}", report.table());
    }
    Ok(if report.success == report.total {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
