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
    /// Worker threads of the search (default: one per core; with
    /// --workers, per worker process, default the cores shared out).
    /// Verdicts, counts and counterexamples do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Search in N worker processes on this machine over loopback TCP
    /// (127.0.0.1), each owning the states whose key hashes to it: the
    /// prototype of the search past one machine. The report is the same
    /// as without it, but for the memory figures.
    #[arg(long, value_name = "N")]
    pub workers: Option<usize>,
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
    let max_workers = verify::workers::MAX_WORKERS;
    if let Some(n) = args.workers {
        if n == 0 || n > max_workers {
            return Err(lrc::Error::usage(format!(
                "--workers {n}: give 1 to {max_workers} worker processes"
            )));
        }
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
    let report = match args.workers {
        Some(n) => in_workers(&args, n, &controller, &starts, &settings)?,
        None => in_process(&args, &controller, &starts, &settings)?,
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

/// The search in this process, on `--threads` threads.
fn in_process(
    args: &Args,
    controller: &dyn lrc::runtime::Controller,
    starts: &[lrc::sim::Start],
    settings: &VerifySettings,
) -> lrc::Result<verify::Report> {
    let run = || verify::verify(controller, starts, settings, &crate::bars::Bars::from_env());
    match args.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| lrc::Error::usage(format!("--threads {n}: {e}")))?
            .install(run),
        None => run(),
    }
}

/// The search in `workers` copies of this binary (`lrc verify-worker`),
/// each given the controller argument and its share of the threads.
fn in_workers(
    args: &Args,
    workers: usize,
    controller: &dyn lrc::runtime::Controller,
    starts: &[lrc::sim::Start],
    settings: &VerifySettings,
) -> lrc::Result<verify::Report> {
    let exe = std::env::current_exe()
        .map_err(|e| lrc::Error::internal(format!("cannot find lrc's own executable: {e}")))?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = args.threads.unwrap_or((cores / workers).max(1));
    let command = |coordinator: std::net::SocketAddr| {
        let mut c = std::process::Command::new(&exe);
        c.arg("verify-worker")
            .arg(&args.controller)
            .arg("--connect")
            .arg(coordinator.to_string())
            .arg("--threads")
            .arg(threads.to_string())
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::null());
        c
    };
    verify::workers::verify(
        controller,
        starts,
        settings,
        &crate::bars::Bars::from_env(),
        workers,
        &command,
    )
}

/// `lrc verify-worker` (hidden): one worker process of `lrc verify
/// --workers N`, started by it.
#[derive(clap::Args)]
pub struct WorkerArgs {
    /// The controller, as the coordinator was given it.
    pub controller: String,
    /// The coordinator's address (127.0.0.1:PORT).
    #[arg(long)]
    pub connect: std::net::SocketAddr,
    /// Threads of this worker's expansion.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
}

/// The environment variable that makes a worker exit at its N-th block, as
/// a crashed worker would: the hook of the test that a dead worker is an
/// error and not a hang (`tests/it/verify_workers.rs`).
const EXIT_AT_BLOCK: &str = "LRC_VERIFY_WORKER_EXIT_AT_BLOCK";

pub fn run_worker(args: WorkerArgs) -> lrc::Result<ExitCode> {
    if !args.connect.ip().is_loopback() {
        return Err(lrc::Error::usage(format!(
            "--connect {}: a verify worker connects to 127.0.0.1 only",
            args.connect
        )));
    }
    let controller = lrc::controllers::load_with_warning(&args.controller)?.controller;
    let exit_at: Option<u64> = std::env::var(EXIT_AT_BLOCK)
        .ok()
        .and_then(|v| v.parse().ok());
    let mut on_block = |n: u64| {
        if Some(n) == exit_at {
            std::process::exit(70);
        }
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.max(1))
        .build()
        .map_err(|e| lrc::Error::usage(format!("--threads {}: {e}", args.threads)))?
        .install(|| verify::workers::serve(&controller, args.connect, &mut on_block))?;
    Ok(ExitCode::SUCCESS)
}
