//! The `lrc` command: a thin clap layer over the library.
//!
//! Each subcommand lives in its own module with its flags (`Args`) and a
//! `run` that parses the flags into built values, calls the library and
//! picks the exit code: 0 success, 1 the command ran and found a failure,
//! 2 bad input or usage (including clap's own usage errors).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod eval;
mod sim;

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
    /// Run one episode of a controller.
    Sim(sim::Args),
    /// Run a controller on a matrix of rectangles (and world files).
    Eval(eval::Args),
}

/// Runs one subcommand.
fn run(command: Command) -> lrc::Result<ExitCode> {
    match command {
        Command::Sim(args) => sim::run(args),
        Command::Eval(args) => eval::run(args),
    }
}

/// Reads a start world file. Worlds are written in the demonstration
/// language's picture notation, which `lrc::demo::load_world` reads; until
/// that part is merged, a world file is refused with a clear message.
fn world_file(path: &std::path::Path) -> lrc::Result<lrc::sim::StartWorld> {
    let _source = lrc::io::read_source(path)?;
    Err(lrc::Diagnostic::file(
        path.display().to_string(),
        "world files are read by lrc::demo::load_world (the demonstration language), which this build does not have yet",
    )
    .into())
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
            ExitCode::from(2)
        }
    }
}
