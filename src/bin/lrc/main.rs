//! The `lrc` command: a thin clap layer over the library.
//!
//! Each subcommand lives in its own module with its flags (`Args`) and a
//! `run` that parses the flags into built values, calls the library and
//! picks the exit code: 0 success, 1 the command ran and found a failure,
//! 2 bad input or usage (including clap's own usage errors), 3 a numerical
//! solver failed on valid input, 4 an internal error (a bug in lrc); see
//! `lrc::Error::exit_code`.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// `println!` for the commands' output. Output piped into a reader that
/// stops early (`lrc eval … | head`) closes standard output; `println!`
/// would panic there, so this ends the process quietly instead, with exit
/// code 0, as a filter that was told enough.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::write_stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// [`outln!`] without the newline.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::write_stdout(format_args!($($arg)*))
    };
}

/// Writes to standard output; a closed pipe ends the process (exit 0),
/// any other write error too, with the error on standard error (exit 2:
/// the output asked for cannot be given).
fn write_stdout(args: std::fmt::Arguments) {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout.write_fmt(args) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(2);
    }
}

mod bars;
mod check;
mod compile;
mod demos;
mod diff;
mod emit;
mod eval;
mod fmt;
mod learn_input;
mod predict;
mod samples;
mod sim;
mod studio;
mod svs;
mod teach;
mod train;
mod verify;

/// The lattice rule compiler: learn local rules for lattice modular robots
/// from demonstrations and compile them into checked rule tables.
#[derive(Parser)]
#[command(name = "lrc", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check a rule table: dead rules, overlaps, disconnection hazards.
    Check(check::Args),
    /// Compile demonstrations into a rule table (.lr): train, collect the
    /// reached windows, minimise, emit.
    Compile(compile::Args),
    /// Work with demonstration files.
    Demos(demos::Args),
    /// Write the training set of demonstrations (LIBSVM or JSON).
    Samples(samples::Args),
    /// Print a rule file (.lr) in canonical form, or check that it is.
    Fmt(fmt::Args),
    /// How two controllers differ on the windows their episodes reach.
    Diff(diff::Args),
    /// Generate code from a rule table: `--rust` for a Rust module.
    Emit(emit::Args),
    /// Run one episode of a controller.
    Sim(sim::Args),
    /// Serve the demonstrator page on 127.0.0.1: demonstrate by clicking,
    /// watch a gait.
    Studio(studio::Args),
    /// Run a controller on a matrix of rectangles (and world files).
    Eval(eval::Args),
    /// Teach: find where the compiled table fails, write stubs or record a
    /// teacher's answers as demonstrations, recompile round after round.
    Teach(teach::Args),
    /// Train an SVM or RLS classifier, parameters chosen by LOOCV.
    Train(train::Args),
    /// The label a model decides for each window of a LIBSVM file.
    Predict(predict::Args),
    /// The support vectors of an SVM model per class (and their picture).
    Svs(svs::Args),
    /// Every turn order on small start worlds: disconnections, deadlocks,
    /// livelocks, with the shortest counterexamples.
    Verify(verify::Args),
}

/// Runs one subcommand.
fn run(command: Command) -> lrc::Result<ExitCode> {
    match command {
        Command::Check(args) => check::run(args),
        Command::Compile(args) => compile::run(args),
        Command::Demos(args) => demos::run(args),
        Command::Samples(args) => samples::run(args),
        Command::Fmt(args) => fmt::run(args),
        Command::Diff(args) => diff::run(args),
        Command::Emit(args) => emit::run(args),
        Command::Sim(args) => sim::run(args),
        Command::Studio(args) => studio::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Teach(args) => teach::run(args),
        Command::Train(args) => train::run(args),
        Command::Predict(args) => predict::run(args),
        Command::Svs(args) => svs::run(args),
        Command::Verify(args) => verify::run(args),
    }
}

/// Reads a start world file: the demonstration language's picture
/// notation (or a demonstration file, whose first start world is used),
/// with its `goal` line if it has one.
fn world_file(path: &std::path::Path) -> lrc::Result<lrc::sim::Start> {
    let source = lrc::io::read_source(path)?;
    let file = lrc::demo::load_world(&source)?;
    let start = lrc::sim::Start::named(path.display().to_string(), file.world)?;
    Ok(match file.goal_dx {
        Some(goal) => start.with_goal_dx(goal),
        None => start,
    })
}

/// The start set of `compile` and `teach`: the rectangles given, or
/// 2..8 × 2..8 when neither rectangles nor a world folder are, and every
/// start world in `worlds` (a folder without any is bad input).
fn start_set(
    rects: &[lrc::sim::Rects],
    worlds: Option<&std::path::Path>,
) -> lrc::Result<lrc::sim::StartSet> {
    let mut starts = lrc::sim::StartSet::new();
    let rects = if rects.is_empty() && worlds.is_none() {
        vec!["2..8x2..8".parse().expect("a valid rectangle set")]
    } else {
        rects.to_vec()
    };
    for r in rects {
        starts.add_rects(r)?;
    }
    if let Some(dir) = worlds {
        if add_world_files(&mut starts, dir)? == 0 {
            return Err(lrc::Error::usage(format!(
                "no .world files in {}",
                dir.display()
            )));
        }
    }
    Ok(starts)
}

/// Adds every start world (`.world` file) in `dir` to `starts`, in path
/// order, and says how many. Every bad file is reported, not only the
/// first.
fn add_world_files(starts: &mut lrc::sim::StartSet, dir: &std::path::Path) -> lrc::Result<usize> {
    let mut bad = Vec::new();
    let files = lrc::io::collect_files(&[dir.to_path_buf()], "world")?;
    for path in &files {
        match world_file(path) {
            Ok(start) => starts.push(start),
            Err(lrc::Error::Input(diagnostics)) => bad.extend(diagnostics),
            Err(other) => return Err(other),
        }
    }
    if !bad.is_empty() {
        return Err(lrc::Error::Input(bad));
    }
    Ok(files.len())
}

/// The command line as a person would type it again (`lrc` and the
/// arguments, lossily decoded), for the `taught by` header of the files a
/// command writes.
fn command_line() -> String {
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    format!("lrc {}", args.join(" "))
}

/// Refuses a verifier's state bound (`flag`) that the machine cannot hold,
/// before any search runs: above `lrc::verify::MAX_STATE_BOUND`, or one
/// search of that many states needing more memory than is available
/// (`lrc::verify::memory_estimate` against `MemAvailable`).
fn check_state_bound(flag: &str, max_states: usize) -> lrc::Result<()> {
    let max = lrc::verify::MAX_STATE_BOUND;
    if max_states == 0 || max_states > max {
        return Err(lrc::Error::usage(format!(
            "{flag} must be from 1 to {max} states per start, not {max_states}"
        )));
    }
    let need = lrc::verify::memory_estimate(max_states);
    if let Some(available) = lrc::io::available_memory() {
        if need > available {
            let gib = |b: u64| b as f64 / (1u64 << 30) as f64;
            return Err(lrc::Error::usage(format!(
                "{flag} {max_states}: a search of that many states may need {:.1} GiB ({} bytes per state), more than the {:.1} GiB of memory available; give a smaller bound",
                gib(need),
                lrc::verify::BYTES_PER_STATE,
                gib(available)
            )));
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result: lrc::Result<ExitCode> = run(cli.command);
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::from(e.exit_code())
        }
    }
}
