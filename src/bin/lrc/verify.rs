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
    /// Memory one start's search and analysis may take (e.g. 8G, 512M);
    /// the search stops before passing it and says so. Default: half the
    /// memory available when the command starts (4G if it cannot tell).
    #[arg(long, value_parser = crate::parse_bytes)]
    pub max_memory: Option<u64>,
    /// Worker threads of the search (default: one per core). Verdicts,
    /// counts and counterexamples do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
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
    let available = lrc::io::available_memory();
    let max_memory = match (args.max_memory, available) {
        (Some(m), Some(a)) if m > a => {
            return Err(lrc::Error::usage(format!(
                "--max-memory {}: more than the {} of memory available",
                crate::human_bytes(m),
                crate::human_bytes(a)
            )))
        }
        (Some(m), _) => m,
        (None, Some(a)) => a / 2,
        (None, None) => verify::DEFAULT_MAX_MEMORY,
    };
    if args.threads == Some(0) {
        return Err(lrc::Error::usage("--threads must be at least 1"));
    }
    let settings = VerifySettings::builder()
        .max_states(args.max_states)
        .max_memory(max_memory)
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
    let run = || {
        verify::verify(
            &controller,
            &starts,
            &settings,
            &crate::bars::Bars::from_env(),
        )
    };
    let report = match args.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| lrc::Error::usage(format!("--threads {n}: {e}")))?
            .install(run)?,
        None => run()?,
    };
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
