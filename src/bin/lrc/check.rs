//! `lrc check RULES.lr`: dead rules, overlapping rules with other actions,
//! and disconnection hazards over the windows the table's episodes reach.

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::rules::diff::{self, DiffConfig};

#[derive(clap::Args)]
pub struct Args {
    /// The rule table (.lr).
    pub rules: PathBuf,
    /// The rectangles whose episodes give the windows: ROWSxCOLS, each side
    /// a number or an inclusive range.
    #[arg(long, value_parser = diff::parse_rect_range, default_value = "2..8x2..8")]
    pub rect: ((u32, u32), (u32, u32)),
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
    let windows = diff::episode_windows(
        &[&controller],
        &DiffConfig {
            rows: args.rect.0,
            cols: args.rect.1,
            seeds: args.seeds,
        },
    )?;
    let report = lrc::check::check(&table, &windows);
    print!("{}", report.to_text(args.show));
    Ok(if report.is_clean() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
