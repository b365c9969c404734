//! `lrc check RULES.lr`: dead rules, overlapping rules with other actions,
//! and disconnection hazards over the windows the table's episodes reach.

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::sim::StartDefaults;

#[derive(clap::Args)]
pub struct Args {
    /// The rule table (.lr).
    pub rules: PathBuf,
    /// The start set whose episodes give the windows [default: 2..8x2..8,
    /// sequential].
    #[command(flatten)]
    pub starts: crate::flags::StartArgs,
    #[command(flatten)]
    pub episodes: crate::flags::EpisodeArgs,
    /// How many hazard windows to draw per rule.
    #[arg(long, default_value_t = 6)]
    pub show: usize,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let table = lrc::rules::parse(&lrc::io::read_source(&args.rules)?)?;
    let controller = table.controller();
    let matrix =
        crate::flags::run_matrix(&args.starts, &args.episodes, None, &StartDefaults::EVAL)?;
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
