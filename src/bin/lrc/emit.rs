//! `lrc emit RULES.lr --rust [-o rules.rs]`: a rule table as generated Rust.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use lrc::emit::rust::{RustSettings, Shape};

#[derive(Clone, Copy, clap::ValueEnum)]
enum ShapeArg {
    Tree,
    Chain,
}

/// Generate code from a rule file (.lr): with --rust, a self-contained
/// Rust module (`decide` and a `Controller`) that links against
/// lrc-runtime alone. Writes it with -o (its folder must exist), else
/// prints it.
#[derive(clap::Args)]
pub struct Args {
    /// The rule file.
    pub file: PathBuf,
    /// Generate Rust (the only target today; required so that the command
    /// line says what it makes).
    #[arg(long, required = true)]
    pub rust: bool,
    /// The file to write (its folder must exist).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// The shape of `decide`: a decision tree over the tested cells, or
    /// one match arm per rule in table order.
    #[arg(long, value_enum, default_value = "tree")]
    shape: ShapeArg,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    if let Some(out) = &args.output {
        lrc::io::check_output_folder(out)?;
    }
    let source = lrc::io::read_source(&args.file)?;
    let table = lrc::rules::parse(&source)?;
    let shape = match args.shape {
        ShapeArg::Tree => Shape::Tree,
        ShapeArg::Chain => Shape::Chain,
    };
    let settings = RustSettings::builder().shape(shape).build()?;
    let code = lrc::emit::rust::generate(&table, &source.path, &settings);
    match &args.output {
        Some(out) => lrc::io::write_atomic(out, code.as_bytes())?,
        None => {
            let _ = std::io::stdout().lock().write_all(code.as_bytes());
        }
    }
    Ok(ExitCode::SUCCESS)
}
