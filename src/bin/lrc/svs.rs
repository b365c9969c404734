//! `lrc svs model.json [--svg sv.svg]`: the support vectors of an SVM
//! model per class, and their superposed picture (seed Fig. 6).

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::learn::Classifier;

#[derive(clap::Args)]
pub struct Args {
    /// An SVM model file written by `lrc train --model svm`.
    model: PathBuf,
    /// Draw the superposed support vectors here (SVG).
    #[arg(long)]
    svg: Option<PathBuf>,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let source = lrc::io::read_source(&args.model)?;
    let model = lrc::learn::load_model(&source)?;
    let Classifier::Svm(svm) = &model.classifier else {
        return Err(lrc::Diagnostic::file(
            &source.path,
            "an rls model has no support vectors (train with --model svm)",
        )
        .into());
    };
    out!("{}", model.summary());
    for class in lrc::learn::superpose(svm) {
        outln!(
            "{:>4}: {} support vectors",
            class.label,
            class.support_vectors
        );
    }
    if let Some(path) = &args.svg {
        lrc::io::write_atomic(path, lrc::learn::svs_svg(svm).as_bytes())?;
    }
    Ok(ExitCode::SUCCESS)
}
