//! `lrc compile <demos…> -o rules.lr`: demonstrations to a rule table.

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::compile::{CompileConfig, Select};
use lrc::enumerate::EnumerateConfig;
use lrc::learn::{Grid, GridSettings, ModelKind, Spacing, C_RANGE, GAMMA_RANGE, LAMBDA_RANGE};
use lrc::sim::StartDefaults;

#[derive(Clone, Copy, clap::ValueEnum)]
enum SelectArg {
    Loocv,
    Gait,
}

/// Learn a controller from demonstrations, collect the windows it reaches
/// from the start set, and minimise it into a rule table (first match wins,
/// no match is STAY) that decides every collected window as the model does.
/// Prints a report; writes the table with -o (else prints it). Exit 0 when
/// the table's episodes on the start set are the model's, move for move.
#[derive(clap::Args)]
pub struct Args {
    /// `.demo` files or folders holding them.
    #[arg(required = true)]
    demos: Vec<PathBuf>,
    /// The `.lr` file to write (its folder must exist).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Also write the table as a generated Rust module here (as
    /// `lrc emit --rust` would from the `.lr` file).
    #[arg(long, value_name = "FILE")]
    rust: Option<PathBuf>,
    /// Also write the table as C (as `lrc emit --c` would): FILE.c and its
    /// header FILE.h beside it; without FILE, beside the -o table
    /// (`rules.lr` gives `rules.c` and `rules.h`). Named so because `--c`
    /// is the SVM's C.
    #[arg(long, value_name = "FILE.c", num_args = 0..=1)]
    c_file: Option<Option<PathBuf>>,
    /// The classifier.
    #[arg(long, value_enum, default_value = "svm")]
    model: crate::flags::Model,
    /// A fixed C (SVM) instead of the LOOCV grid 1000..60000.
    #[arg(long)]
    c: Option<f64>,
    /// A fixed gamma instead of the LOOCV grid 0.01..0.2.
    #[arg(long)]
    gamma: Option<f64>,
    /// A fixed lambda (RLS) instead of the LOOCV grid 1e-5..0.1.
    #[arg(long)]
    lambda: Option<f64>,
    /// How to choose among the grid's models: fewest LOOCV errors, or the
    /// gait that does best on the start set (the sequential success share,
    /// plus the random one with seeds 0..2, plus the share of `lrc verify`
    /// verdicts that hold on the starts of at most 6 modules; LOOCV breaks
    /// ties).
    #[arg(long, value_enum, default_value = "loocv")]
    select: SelectArg,
    /// The start set of the enumeration and the evaluation [default:
    /// 2..8x2..8, sequential and random seeds 0..8].
    #[command(flatten)]
    starts: crate::flags::StartArgs,
    #[command(flatten)]
    episodes: crate::flags::EpisodeArgs,
    /// States the all-orders search explores per start before it stops.
    #[arg(long, default_value_t = 2_000)]
    state_bound: usize,
    /// Starts with at most this many modules get the all-orders search.
    #[arg(long, default_value_t = 12)]
    orders_max_modules: usize,
    /// Opt out of the guard: the table's moves are executed even where the
    /// window cannot prove the robot stays connected, and its header says
    /// `meta unguarded`. By default every table is guarded.
    #[arg(long)]
    unguarded: bool,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    /// Also write the per-label minimisation problems (on- and off-sets)
    /// here as JSON, the input of `scripts/espresso_reference.py`.
    #[arg(long, value_name = "FILE")]
    problems: Option<PathBuf>,
    /// Verify the compiled table (every turn order, as `lrc verify`) on the
    /// starts of at most 12 modules; the verdicts go into the report, and a
    /// verdict that is not clean makes the exit code 1 (the table is still
    /// written).
    #[arg(long)]
    verify: bool,
    /// States per start of `--verify`'s searches.
    #[arg(long, default_value_t = 200_000)]
    verify_max_states: usize,
    /// Skip the held-out comparison (table against model on episodes the
    /// enumeration did not run).
    #[arg(long)]
    no_held_out: bool,
}

/// A fixed parameter `--FLAG V` as a grid of one value; V must lie in
/// `range` (`lrc::learn::C_RANGE` and the others), where the solvers work.
pub(crate) fn fixed(
    v: Option<f64>,
    spacing: Spacing,
    flag: &str,
    range: &std::ops::RangeInclusive<f64>,
) -> lrc::Result<Option<Grid>> {
    match v {
        Some(v) => {
            lrc::learn::check_range(&format!("--{flag}"), v, range)?;
            Grid::single(v, spacing).map(Some)
        }
        None => Ok(None),
    }
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let kind = args.model.kind();
    match kind {
        ModelKind::Svm if args.lambda.is_some() => {
            return Err(lrc::Error::usage("--lambda is for --model rls"))
        }
        ModelKind::Rls if args.c.is_some() => {
            return Err(lrc::Error::usage("--c is for --model svm"))
        }
        _ => {}
    }
    let mut grid = GridSettings::builder(kind);
    if let Some(g) = fixed(args.c, Spacing::Geometric, "c", &C_RANGE)? {
        grid = grid.c(g);
    }
    if let Some(g) = fixed(args.gamma, Spacing::Linear, "gamma", &GAMMA_RANGE)? {
        grid = grid.gamma(g);
    }
    if let Some(g) = fixed(args.lambda, Spacing::Geometric, "lambda", &LAMBDA_RANGE)? {
        grid = grid.lambda(g);
    }
    if args.verify {
        crate::check_state_bound("--verify-max-states", args.verify_max_states)?;
    }
    let matrix =
        crate::flags::run_matrix(&args.starts, &args.episodes, None, &StartDefaults::COMPILE)?;
    let c_file = match &args.c_file {
        None => None,
        Some(Some(p)) => Some(p.clone()),
        Some(None) => match &args.output {
            Some(out) => Some(out.with_extension("c")),
            None => {
                return Err(lrc::Error::usage(
                    "--c-file without a FILE writes beside the table, so it needs -o",
                ))
            }
        },
    };
    if let Some(c) = &c_file {
        lrc::emit::c::header_path(c)?;
    }
    for out in args
        .output
        .iter()
        .chain(&args.problems)
        .chain(&args.rust)
        .chain(&c_file)
    {
        lrc::io::check_output_folder(out)?;
    }
    let demos = lrc::demo::load(&args.demos)?;
    lrc::controllers::check_teachers(&demos)?;
    if args.verify && args.verify_max_states == 0 {
        return Err(lrc::Error::usage("--verify-max-states must be at least 1"));
    }
    let verify = if args.verify {
        Some(
            lrc::verify::VerifySettings::builder()
                .max_states(args.verify_max_states)
                .build()?,
        )
    } else {
        None
    };
    let cfg = CompileConfig::builder(kind)
        .grid(grid.build())
        .select(match args.select {
            SelectArg::Loocv => Select::Loocv,
            SelectArg::Gait => Select::Gait,
        })
        .matrix(matrix)
        .guarded(!args.unguarded)
        .enumerate(
            EnumerateConfig::builder()
                .state_bound(args.state_bound)
                .orders_max_modules(args.orders_max_modules)
                .build(),
        )
        .held_out(!args.no_held_out)
        .verify(verify)
        .build()?;
    let compiled = lrc::compile::compile(&demos, &cfg, &crate::bars::Bars::from_env())?;
    if let Some(path) = &args.problems {
        let source = format!(
            "lrc compile {}: the model's decisions on the collected windows",
            args.demos
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(" ")
        );
        let json = lrc::minimise::problems_json(&compiled.decisions, &source);
        lrc::io::write_atomic(path, json.as_bytes())?;
    }
    if let Some(path) = &args.rust {
        let origin = match &args.output {
            Some(out) => out.display().to_string(),
            None => "the table `lrc compile` printed".to_string(),
        };
        let settings = lrc::emit::rust::RustSettings::default();
        let code = lrc::emit::rust::generate(&compiled.table, &origin, &settings)?;
        lrc::io::write_atomic(path, code.as_bytes())?;
    }
    if let Some(path) = &c_file {
        let origin = match &args.output {
            Some(out) => out.display().to_string(),
            None => "the table `lrc compile` printed".to_string(),
        };
        crate::emit::write_c(&compiled.table, &origin, path)?;
    }
    match &args.output {
        Some(out) => lrc::io::write_atomic(out, compiled.text.as_bytes())?,
        None if !args.json => out!("{}", compiled.text),
        None => {}
    }
    if args.json {
        out!("{}", compiled.report.to_json());
    } else if args.output.is_some() {
        out!("{}", compiled.report.text());
    } else {
        eprint!("{}", compiled.report.text());
    }
    let verified = compiled
        .report
        .verification
        .as_ref()
        .is_none_or(|v| v.is_clean());
    Ok(
        if compiled.report.agreement.differing.is_empty() && verified {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        },
    )
}
