//! `lrc samples <paths…> [--format libsvm|json] [-o FILE]`: write the
//! training set of the demonstrations; `lrc samples --episodes CONTROLLER
//! --count N [-o FILE]`: the first N distinct windows the controller reads
//! in its episodes, labelled by it (LIBSVM text; large sets for the
//! learners' tests and benchmarks).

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
    #[arg(required_unless_present = "episodes", conflicts_with = "episodes")]
    paths: Vec<PathBuf>,
    /// Instead of demonstrations: the windows this controller (a rule table
    /// .lr, a model .json or builtin:NAME) reads in its episodes on the
    /// rectangles 2..8 x 2..8, sequential then random seeds 0, 1, ...
    #[arg(long, value_name = "CONTROLLER", requires = "count")]
    episodes: Option<String>,
    /// How many distinct windows --episodes collects.
    #[arg(long, requires = "episodes")]
    count: Option<usize>,
    /// The output format.
    #[arg(long, value_enum, default_value = "libsvm")]
    format: Format,
    /// Write here (atomically) instead of to standard output.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

/// Random seeds tried before `--episodes` settles for fewer windows.
const MAX_SEEDS: u64 = 1000;

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    if let (Some(name), Some(count)) = (&args.episodes, args.count) {
        if matches!(args.format, Format::Json) {
            return Err(lrc::Error::usage("--episodes writes LIBSVM text only"));
        }
        let controller = lrc::controllers::load(name)?;
        let samples = lrc::dataset::episode_samples(&controller, count, MAX_SEEDS)?;
        if samples.len() < count {
            return Err(lrc::Error::usage(format!(
                "{name} reads {} distinct windows in its episodes ({MAX_SEEDS} random seeds), fewer than --count {count}",
                samples.len()
            )));
        }
        let text = lrc::dataset::libsvm_text(samples);
        match args.output {
            Some(path) => lrc::io::write_atomic(&path, text.as_bytes())?,
            None => out!("{text}"),
        }
        return Ok(ExitCode::SUCCESS);
    }
    let set = lrc::demo::load(&args.paths)?;
    let ts = lrc::dataset::TrainingSet::from_demos(&set);
    let text = match args.format {
        Format::Libsvm => lrc::dataset::write_libsvm(&ts),
        Format::Json => lrc::dataset::write_json(&ts),
    };
    match args.output {
        Some(path) => lrc::io::write_atomic(&path, text.as_bytes())?,
        None => out!("{text}"),
    }
    Ok(ExitCode::SUCCESS)
}
