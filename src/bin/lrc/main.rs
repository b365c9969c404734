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
mod flags;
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
    /// Generate code from a rule table: `--rust` for a Rust module, `--c`
    /// for C99.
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
    /// One worker process of `lrc verify --workers N` (started by it).
    #[command(hide = true)]
    VerifyWorker(verify::WorkerArgs),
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
        Command::VerifyWorker(args) => verify::run_worker(args),
    }
}

/// Reads a start world file: the demonstration language's picture
/// notation (or a demonstration file, whose first start world is used),
/// with its `goal` line if it has one.
fn world_file(path: &std::path::Path) -> lrc::Result<lrc::sim::Start> {
    lrc::demo::load_start(&lrc::io::read_source(path)?)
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
/// before any search runs, naming the memory it would need: one search of
/// that many states needing more memory than is available
/// (`lrc::verify::memory_estimate` against `MemAvailable`), or a bound past
/// the 32-bit state numbers (`lrc::verify::MAX_STATE_BOUND`).
fn check_state_bound(flag: &str, max_states: usize) -> lrc::Result<()> {
    let max = lrc::verify::MAX_STATE_BOUND;
    if max_states == 0 {
        return Err(lrc::Error::usage(format!(
            "{flag} must be from 1 to {max} states per start, not 0"
        )));
    }
    let need = lrc::verify::memory_estimate(max_states);
    let per_state = lrc::verify::BYTES_PER_STATE;
    if let Some(available) = lrc::io::available_memory() {
        if need > available {
            return Err(lrc::Error::usage(format!(
                "{flag} {max_states}: a search of that many states may need {} ({per_state} bytes per state), more than the {} of memory available; give a smaller bound",
                human_bytes(need),
                human_bytes(available)
            )));
        }
    }
    if max_states > max {
        return Err(lrc::Error::usage(format!(
            "{flag} {max_states}: at most {max} states per start (states are numbered in 32 bits; that many may need {} at {per_state} bytes per state)",
            human_bytes(need)
        )));
    }
    Ok(())
}

/// `1.5 GiB`, `120.0 TiB`.
fn human_bytes(bytes: u64) -> String {
    let units = ["B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < units.len() {
        value /= 1024.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{bytes} B")
    } else {
        format!("{value:.1} {}", units[unit])
    }
}

/// A memory size on the command line: bytes, or a number with K, M, G or
/// T (binary units, an optional `iB` or `B` after them): `8G`, `512MiB`.
fn parse_bytes(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let digits = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(digits);
    let shift = match unit.trim().to_ascii_uppercase().as_str() {
        "" | "B" => 0,
        "K" | "KB" | "KIB" => 10,
        "M" | "MB" | "MIB" => 20,
        "G" | "GB" | "GIB" => 30,
        "T" | "TB" | "TIB" => 40,
        other => return Err(format!("unknown unit `{other}` (use K, M, G or T)")),
    };
    let value: f64 = number
        .parse()
        .map_err(|_| format!("`{text}` is not a size such as 8G or 512M"))?;
    let bytes = value * (1u64 << shift) as f64;
    if !(bytes >= 1.0 && bytes < u64::MAX as f64) {
        return Err(format!("`{text}` is not a size from 1 byte up"));
    }
    Ok(bytes as u64)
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
