//! `lrc fmt FILE [--check | --write]`: the canonical text of a rule file.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Print a rule file (.lr) in canonical form.
#[derive(clap::Args)]
pub struct Args {
    /// The rule file.
    pub file: PathBuf,
    /// Print nothing; exit 1 (and say so) when the file is not canonical.
    #[arg(long, conflicts_with = "write")]
    pub check: bool,
    /// Rewrite the file in place (atomically) instead of printing it.
    #[arg(long)]
    pub write: bool,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let source = lrc::io::read_source(&args.file)?;
    let formatted = lrc::rules::format(&source)?;
    if args.check {
        if formatted.canonical {
            return Ok(ExitCode::SUCCESS);
        }
        eprintln!(
            "{}: not in canonical form; `lrc fmt --write {}` rewrites it",
            source.path, source.path
        );
        return Ok(ExitCode::from(1));
    }
    if args.write {
        if !formatted.canonical {
            lrc::io::write_atomic(&args.file, formatted.text.as_bytes())?;
        }
        return Ok(ExitCode::SUCCESS);
    }
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(formatted.text.as_bytes());
    Ok(ExitCode::SUCCESS)
}
