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
    /// The shape of `decide`: one match arm per rule in table order (the
    /// faster one measured), or a decision tree over the tested cells.
    #[arg(long, value_enum, default_value = "chain")]
    shape: ShapeArg,
    /// With --shape tree: the most cells tested on the way to a node
    /// before it tests its remaining rules in order (default: no limit).
    #[arg(long, value_name = "N")]
    max_depth: Option<usize>,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let shape = match args.shape {
        ShapeArg::Tree => Shape::Tree,
        ShapeArg::Chain => Shape::Chain,
    };
    let mut settings = RustSettings::builder().shape(shape);
    if let Some(depth) = args.max_depth {
        if shape != Shape::Tree {
            return Err(lrc::Error::usage("--max-depth needs --shape tree"));
        }
        settings = settings.max_depth(depth);
    }
    let settings = settings.build()?;
    if let Some(out) = &args.output {
        lrc::io::check_output_folder(out)?;
    }
    let source = lrc::io::read_source(&args.file)?;
    let table = lrc::rules::parse(&source)?;
    let code = lrc::emit::rust::generate(&table, &source.path, &settings);
    match &args.output {
        Some(out) => lrc::io::write_atomic(out, code.as_bytes())?,
        None => {
            let _ = std::io::stdout().lock().write_all(code.as_bytes());
        }
    }
    Ok(ExitCode::SUCCESS)
}
