//! `lrc verify CONTROLLER`: every configuration reachable under every turn
//! order from small start worlds, with verdicts on safety and progress and
//! the shortest counterexamples.

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::sim::StartDefaults;
use lrc::verify::{self, VerifySettings};

#[derive(clap::Args)]
pub struct Args {
    /// The controller: a trained model (.json), a rule table (.lr) or
    /// builtin:NAME.
    pub controller: String,
    /// The start worlds [default: 2..4x2..4].
    #[command(flatten)]
    pub starts: crate::flags::StartArgs,
    /// States stored per start before the search stops (reported as
    /// incomplete).
    #[arg(long, default_value_t = 2_000_000)]
    pub max_states: usize,
    /// Counterexamples kept per kind and start, shortest first.
    #[arg(long, default_value_t = 3)]
    pub keep: usize,
    /// Counterexamples drawn in the text report.
    #[arg(long, default_value_t = 3)]
    pub show: usize,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write every counterexample kept here: START-KIND-RANK.jsonl (the
    /// trace), .demo (a demonstration stub) and .svg (the configuration).
    #[arg(long)]
    pub counterexamples: Option<PathBuf>,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    if args.max_states == 0 {
        return Err(lrc::Error::usage("--max-states must be at least 1"));
    }
    let starts = args.starts.starts(&StartDefaults::VERIFY)?;
    crate::check_state_bound("--max-states", args.max_states)?;
    let settings = VerifySettings::builder()
        .max_states(args.max_states)
        .counterexamples(args.keep)
        .build()?;
    verify::check_starts(&starts)?;
    let loaded = lrc::controllers::load_with_warning(&args.controller)?;
    if let Some(warning) = &loaded.warning {
        eprintln!("{warning}");
    }
    let controller = loaded.controller;
    if let Some(dir) = &args.counterexamples {
        lrc::io::create_folder(dir)?;
    }
    let report = verify::verify(
        &controller,
        &starts,
        &settings,
        &crate::bars::Bars::from_env(),
    )?;
    if let Some(dir) = &args.counterexamples {
        for c in report.counterexamples() {
            let stem = dir.join(c.stem());
            lrc::io::write_atomic(&stem.with_extension("jsonl"), c.trace_text().as_bytes())?;
            lrc::io::write_atomic(&stem.with_extension("demo"), c.demo_stub().as_bytes())?;
            lrc::io::write_atomic(&stem.with_extension("svg"), c.svg().as_bytes())?;
        }
    }
    if args.json {
        out!("{}", report.to_json());
    } else {
        out!("{}", report.to_text(args.show));
    }
    Ok(if report.is_clean() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
