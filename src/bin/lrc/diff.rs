//! `lrc diff A B`: how two controllers differ, on the windows their
//! episodes (and, with `--demos`, the demonstrations) reach.

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::diff;
use lrc::sim::StartDefaults;

/// Compare two controllers (rule files, trained models or builtin:NAME) on
/// the windows met in episodes of either on a matrix of rectangles; for two
/// rule files, also rule by rule. Exit 0 when they decide alike on every
/// such window, 1 when they differ.
#[derive(clap::Args)]
pub struct Args {
    /// The first controller (A).
    pub a: String,
    /// The second controller (B).
    pub b: String,
    /// The start set whose episodes give the windows [default: 2..8x2..8,
    /// sequential].
    #[command(flatten)]
    pub starts: crate::flags::StartArgs,
    #[command(flatten)]
    pub episodes: crate::flags::EpisodeArgs,
    /// Also the windows of the demonstrations in this folder.
    #[arg(long)]
    pub demos: Option<PathBuf>,
    /// How many differing windows to draw (text output).
    #[arg(long, default_value_t = 24)]
    pub show: usize,
    /// Print the report as JSON (every differing window).
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let a = lrc::controllers::load(&args.a)?;
    let b = lrc::controllers::load(&args.b)?;
    let matrix =
        crate::flags::run_matrix(&args.starts, &args.episodes, None, &StartDefaults::EVAL)?;
    let mut windows =
        lrc::enumerate::episode_windows(&matrix, &[&a, &b], &crate::bars::Bars::from_env());
    if let Some(dir) = &args.demos {
        let files = lrc::io::collect_files(std::slice::from_ref(dir), "demo")?;
        let set = lrc::demo::load(&files)?;
        let ts = lrc::dataset::TrainingSet::from_demos(&set);
        windows.extend(ts.samples.iter().map(|s| s.key));
    }
    let tables = (rule_table(&args.a)?, rule_table(&args.b)?);
    let report = diff::Report {
        names: (args.a.clone(), args.b.clone()),
        semantic: diff::semantic(&a, &b, &windows),
        structural: match &tables {
            (Some(ta), Some(tb)) => Some(diff::structural(ta, tb)),
            _ => None,
        },
    };
    if args.json {
        out!("{}", report.to_json());
    } else {
        out!("{}", report.to_text(args.show));
    }
    Ok(if report.is_same() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The rule table of a `.lr` controller argument, for the structural diff.
fn rule_table(arg: &str) -> lrc::Result<Option<lrc::rules::Table>> {
    if !arg.ends_with(".lr") {
        return Ok(None);
    }
    let source = lrc::io::read_source(std::path::Path::new(arg))?;
    lrc::rules::parse(&source).map(Some)
}
