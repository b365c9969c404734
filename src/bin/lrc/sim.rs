//! `lrc sim`: one episode of a controller on a rectangle or a world file.

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::sim::{self, Scheduler, SimConfig};

/// Run one episode and report its outcome, moves, rounds and blocked
/// decisions (exit 0 on success, 1 on any other outcome).
#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("start").required(true).args(["rect", "world"])))]
pub struct Args {
    /// The controller: a trained model (.json), a rule table (.lr) or
    /// builtin:NAME (stay, east, roll, caterpillar, planner).
    pub controller: String,
    /// A ROWSxCOLS rectangle on a floor, its south-west corner at (0, 0).
    #[arg(long, value_parser = one_rect)]
    pub rect: Option<(u32, u32)>,
    /// A start world in the demonstration language's picture notation.
    #[arg(long)]
    pub world: Option<PathBuf>,
    /// The turn order: sequential or random.
    #[arg(long, default_value = "sequential")]
    pub scheduler: Scheduler,
    /// The random scheduler's seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The move budget [default: max(1000, 100 × modules)].
    #[arg(long)]
    pub max_moves: Option<u64>,
    /// Write the trace (JSON Lines, MODEL.md's format) here.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Write the gait (snapshots side by side) as SVG here.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Snapshots in the gait picture, the start and the end included
    /// (every K = ⌈moves / (frames − 1)⌉ moves).
    #[arg(long, default_value_t = 6, value_parser = clap::value_parser!(u32).range(2..=100))]
    pub frames: u32,
    /// Make the --svg picture an animation (one square per module, 20 moves
    /// a second) instead of snapshots side by side.
    #[arg(long, requires = "svg")]
    pub animate: bool,
    /// Print the report as one JSON object.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let loaded = lrc::controllers::load_decider(&args.controller)?;
    if let Some(warning) = &loaded.warning {
        eprintln!("{warning}");
    }
    let decider = loaded.decider;
    let start = match (&args.world, args.rect) {
        (Some(path), _) => crate::world_file(path)?,
        (None, Some((rows, cols))) => sim::Start::rectangle(rows, cols),
        (None, None) => return Err(lrc::Error::usage("give --rect ROWSxCOLS or --world FILE")),
    };
    let mut b = SimConfig::builder()
        .scheduler(args.scheduler)
        .seed(args.seed)
        .record_trace(args.trace.is_some() || args.svg.is_some());
    if let Some(m) = args.max_moves {
        b = b.max_moves(m);
    }
    let cfg = start.sim_config(b)?;
    // A bar over the move budget, updated every few thousand decisions.
    let bar =
        crate::bars::Bars::from_env().bar(cfg.move_budget(start.world.modules().len()), "moves");
    let mut decisions = 0u64;
    let report =
        sim::run_decided_observed(&start.world, decider.decider(), &cfg, |grid, _, _, _| {
            decisions += 1;
            if decisions.is_multiple_of(4096) {
                bar.set_position(grid.moves());
            }
        })
        .map_err(|e| sim::for_start(e, &start.name))?;
    bar.finish_and_clear();
    if let Some(trace) = &report.trace {
        if let Some(path) = &args.trace {
            lrc::io::write_atomic(path, trace.to_jsonl().as_bytes())?;
        }
        if let Some(path) = &args.svg {
            let picture = sim::GaitPicture {
                frames: args.frames as usize,
            };
            let svg = if args.animate {
                sim::gait_animation_svg(trace, 20.0)
            } else {
                sim::gait_svg(trace, &picture)
            };
            lrc::io::write_atomic(path, svg.as_bytes())?;
        }
    }
    let result = sim::EvalResult::new(&start, &cfg, &report);
    if args.json {
        outln!("{}", result.to_json());
    } else {
        out!("{}", result.to_text());
    }
    Ok(if report.outcome.is_success() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// One `ROWSxCOLS` rectangle, parsed as every rectangle set is.
pub(crate) fn one_rect(text: &str) -> Result<(u32, u32), String> {
    let rects: sim::Rects = text.parse()?;
    rects
        .single()
        .ok_or_else(|| format!("`{text}`: expected one size ROWSxCOLS such as 8x8"))
}
