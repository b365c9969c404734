//! `lrc demos check <paths…>`: replay demonstrations and report them.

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
    },
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    match args.command {
        DemosCommand::Check { paths } => {
            let set = lrc::demo::load(&paths)?;
            let ts = lrc::dataset::TrainingSet::from_demos(&set);
            print!("{}", lrc::dataset::check_report(&set, &ts));
            Ok(ExitCode::SUCCESS)
        }
    }
}
