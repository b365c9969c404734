//! `lrc samples <paths…> [--format libsvm|json] [-o FILE]`: write the
//! training set of the demonstrations.

use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Clone, Copy, clap::ValueEnum)]
enum Format {
    Libsvm,
    Json,
}

#[derive(clap::Args)]
pub struct Args {
    /// `.demo` files or folders holding them.
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// The output format.
    #[arg(long, value_enum, default_value = "libsvm")]
    format: Format,
    /// Write here (atomically) instead of to standard output.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let set = lrc::demo::load(&args.paths)?;
    let ts = lrc::dataset::TrainingSet::from_demos(&set);
    let text = match args.format {
        Format::Libsvm => lrc::dataset::write_libsvm(&ts),
        Format::Json => lrc::dataset::write_json(&ts),
    };
    match args.output {
        Some(path) => lrc::io::write_atomic(&path, text.as_bytes())?,
        None => print!("{text}"),
    }
    Ok(ExitCode::SUCCESS)
}
