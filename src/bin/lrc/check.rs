//! `lrc check RULES.lr`: dead rules, overlapping rules with other actions,
//! and disconnection hazards over the windows the table's episodes reach.

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::sim::{Rects, RunMatrix, StartSet};

#[derive(clap::Args)]
pub struct Args {
    /// The rule table (.lr).
    pub rules: PathBuf,
    /// The rectangles whose episodes give the windows: ROWSxCOLS, each side
    /// a number or an inclusive range.
    #[arg(long, default_value = "2..8x2..8")]
    pub rect: Rects,
    /// Also the random scheduler with seeds 0..N (0: sequential only).
    #[arg(long, default_value_t = 0)]
    pub seeds: u64,
    /// How many hazard windows to draw per rule.
    #[arg(long, default_value_t = 6)]
    pub show: usize,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let table = lrc::rules::parse(&lrc::io::read_source(&args.rules)?)?;
    let controller = table.controller();
    let matrix = RunMatrix::builder(StartSet::rectangles(args.rect)?)
        .sequential_and_random(args.seeds)
        .build()?;
    let windows =
        lrc::enumerate::episode_windows(&matrix, &[&controller], &crate::bars::Bars::from_env());
    let report = lrc::check::check(&table, &windows);
    out!("{}", report.to_text(args.show));
    Ok(if report.is_clean() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
