//! `lrc demos check <paths…>`: replay demonstrations and report them;
//! `lrc demos record CONTROLLER`: an episode written as a demonstration.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Subcommand;

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: DemosCommand,
}

#[derive(Subcommand)]
enum DemosCommand {
    /// Replay every demonstration under the lattice model; print per
    /// demonstration its moves, labels per class and conflicts.
    Check {
        /// `.demo` files or folders holding them.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Label exactly as MODEL.md says (every neighbour of a vacated
        /// cell STAY), without the gait-aware rule that gives a module that
        /// moves next, or starts the next cycle, its move instead.
        #[arg(long)]
        plain: bool,
    },
    /// Print a demonstration file in canonical form (the form `lrc studio`
    /// saves): the file is checked first, pictures are redrawn, comments
    /// kept above the item they belong to.
    Fmt {
        /// The `.demo` file.
        file: PathBuf,
        /// Print nothing; exit 1 (and say so) when the file is not canonical.
        #[arg(long, conflicts_with = "write")]
        check: bool,
        /// Rewrite the file in place (atomically) instead of printing it.
        #[arg(long)]
        write: bool,
    },
    /// Run one episode of a controller and write it as a demonstration:
    /// the start world, every executed move (the movers lettered, in the
    /// order they first move) and a checkpoint of the end, with the
    /// controller, scheduler and outcome in comments. Exit 0 when the
    /// episode succeeded, 1 when it ended otherwise (the file is written
    /// either way).
    #[command(group(clap::ArgGroup::new("start").required(true).args(["rect", "world"])))]
    Record {
        /// The controller: a trained model (.json), a rule table (.lr) or
        /// builtin:NAME.
        controller: String,
        /// A ROWSxCOLS rectangle on a floor.
        #[arg(long, value_parser = crate::sim::one_rect)]
        rect: Option<(u32, u32)>,
        /// A start world file.
        #[arg(long)]
        world: Option<PathBuf>,
        /// The turn order: sequential or random.
        #[arg(long, default_value = "sequential")]
        scheduler: lrc::sim::Scheduler,
        /// The random scheduler's seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// The move budget [default: max(1000, 100 × modules)].
        #[arg(long)]
        max_moves: Option<u64>,
        /// The demonstration's name [default: the start's name, the
        /// scheduler and the seed].
        #[arg(long)]
        name: Option<String>,
        /// Write every turn as the controller's decision (`decisions
        /// only`): its moves, and `A decides STAY` the first time a module
        /// stays in a window, so that no STAY is inferred for neighbours of
        /// a move (use it to record a teacher).
        #[arg(long)]
        decisions: bool,
        /// The `.demo` file to write.
        #[arg(short, long, required = true)]
        output: PathBuf,
    },
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    match args.command {
        DemosCommand::Check { paths, plain } => {
            let set = lrc::demo::load(&paths)?;
            lrc::controllers::check_teachers(&set)?;
            if plain {
                let ts = lrc::dataset::TrainingSet::from_demos_plain(&set);
                out!("{}", lrc::render::demos::check_report(&set, &ts, &[]));
            } else {
                let labelled = lrc::dataset::LabelledSet::new(&set);
                let ts = labelled.training_set();
                out!(
                    "{}",
                    lrc::render::demos::check_report(&set, ts, labelled.relabels())
                );
                out!(
                    "{}",
                    lrc::render::demos::yields_report(ts, labelled.yields(), 20)
                );
                out!(
                    "{}",
                    lrc::render::demos::corrections_report(ts, labelled.corrections(), 20)
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        DemosCommand::Fmt { file, check, write } => {
            let source = lrc::io::read_source(&file)?;
            let formatted = lrc::demo::text::format(&source)?;
            crate::fmt::finish(
                &file,
                &source,
                &formatted.text,
                formatted.canonical,
                (check, write),
                "lrc demos fmt",
            )
        }
        DemosCommand::Record {
            controller,
            rect,
            world,
            scheduler,
            seed,
            max_moves,
            name,
            decisions,
            output,
        } => {
            let loaded = lrc::controllers::load_decider(&controller)?;
            let teacher = loaded.decider.decider();
            let start = match (&world, rect) {
                (Some(path), _) => crate::world_file(path)?,
                (None, Some((rows, cols))) => lrc::sim::Start::rectangle(rows, cols),
                (None, None) => {
                    return Err(lrc::Error::usage("give --rect ROWSxCOLS or --world FILE"))
                }
            };
            lrc::io::check_output_folder(&output)?;
            let mut b = lrc::sim::SimConfig::builder()
                .scheduler(scheduler)
                .seed(seed)
                .record_trace(true);
            if let Some(m) = max_moves {
                b = b.max_moves(m);
            }
            let cfg = start.sim_config(b)?;
            let name = match name {
                Some(n) => n,
                None => lrc::teach::record::default_name(&start, &cfg),
            };
            let (text, report) = if decisions {
                let (text, report, _) = lrc::teach::record::record_decisions(
                    &name,
                    &controller,
                    (None, Some(&crate::command_line())),
                    teacher,
                    &start,
                    &cfg,
                )?;
                (text, report)
            } else {
                lrc::teach::record::record_episode(
                    &name,
                    &controller,
                    Some(&crate::command_line()),
                    teacher,
                    &start,
                    &cfg,
                )?
            };
            lrc::io::write_atomic(&output, text.as_bytes())?;
            let result = lrc::sim::EvalResult::new(&start, &cfg, &report);
            out!("{}", result.to_text());
            outln!("wrote {}", output.display());
            Ok(if report.outcome.is_success() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
    }
}
