//! The `lrc` command: a thin clap layer over the library.
//!
//! Each subcommand lives in its own module with its flags (`Args`) and a
//! `run` that parses the flags into built values, calls the library and
//! picks the exit code: 0 success, 1 the command ran and found a failure,
//! 2 bad input or usage (including clap's own usage errors).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod demos;
mod samples;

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
    /// Work with demonstration files.
    Demos(demos::Args),
    /// Write the training set of demonstrations (LIBSVM or JSON).
    Samples(samples::Args),
}

/// Runs one subcommand.
fn run(command: Command) -> lrc::Result<ExitCode> {
    match command {
        Command::Demos(args) => demos::run(args),
        Command::Samples(args) => samples::run(args),
    }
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
