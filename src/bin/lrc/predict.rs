//! `lrc predict <model> <samples.libsvm>`: the label a controller file
//! decides for each window of a LIBSVM file, one per line, in file order.
//!
//! The labels in the LIBSVM file are ignored: only the windows are read.

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::runtime::Controller;

#[derive(clap::Args)]
pub struct Args {
    /// A controller: a model file written by `lrc train` (.json), a rule
    /// table (.lr) or `builtin:NAME`.
    model: String,
    /// Windows in LIBSVM form (`lrc samples --format libsvm`).
    samples: PathBuf,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let model = lrc::controllers::load(&args.model)?;
    let samples = super::learn_input::read_libsvm(&args.samples)?;
    let mut out = String::new();
    for (_, key) in samples {
        out.push_str(model.decide(key).name());
        out.push('\n');
    }
    out!("{out}");
    Ok(ExitCode::SUCCESS)
}
