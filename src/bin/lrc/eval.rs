//! `lrc eval`: a controller on every start of a start set (rectangles,
//! world files, generated courses), under one or both schedulers.

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::sim::{self, StartDefaults};

/// Run every configuration and print a rows × cols table of outcomes and
/// the totals (exit 0 when all succeed, 1 otherwise).
#[derive(clap::Args)]
pub struct Args {
    /// The controller: a trained model (.json), a rule table (.lr) or
    /// builtin:NAME (stay, east, roll, caterpillar, planner).
    pub controller: String,
    #[command(flatten)]
    pub starts: crate::flags::StartArgs,
    #[command(flatten)]
    pub episodes: crate::flags::EpisodeArgs,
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
    let loaded = lrc::controllers::load_decider(&args.controller)?;
    if let Some(warning) = &loaded.warning {
        eprintln!("{warning}");
    }
    let decider = loaded.decider;
    let matrix = crate::flags::run_matrix(
        &args.starts,
        &args.episodes,
        args.max_moves,
        &StartDefaults::EVAL,
    )?;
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
