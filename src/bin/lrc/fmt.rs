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
    finish(
        &args.file,
        &source,
        &formatted.text,
        formatted.canonical,
        (args.check, args.write),
        "lrc fmt",
    )
}

/// What `lrc fmt` and `lrc demos fmt` do with a file's canonical text:
/// `--check` says whether it is canonical (exit 1 when not), `--write`
/// rewrites it (atomically, only when it changes), else it is printed.
pub fn finish(
    file: &std::path::Path,
    source: &lrc::diag::Source,
    text: &str,
    canonical: bool,
    (check, write): (bool, bool),
    command: &str,
) -> lrc::Result<ExitCode> {
    if check {
        if canonical {
            return Ok(ExitCode::SUCCESS);
        }
        eprintln!(
            "{}: not in canonical form; `{command} --write {}` rewrites it",
            source.path, source.path
        );
        return Ok(ExitCode::from(1));
    }
    if write {
        if !canonical {
            lrc::io::write_atomic(file, text.as_bytes())?;
        }
        return Ok(ExitCode::SUCCESS);
    }
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes());
    Ok(ExitCode::SUCCESS)
}
