//! The flags several commands share, defined once (as cargo's
//! `command_prelude` and ripgrep's `flags` do). The start set's, one
//! vocabulary for every command that runs episodes: `--rect`,
//! `--worlds`, `--generated`, and for the commands that choose turn orders
//! `--scheduler`, `--seeds`, `--seed`. Each is an `Option` (or empty) here;
//! the defaults and the checks are the library's (`lrc::sim::StartSpec`,
//! `lrc::sim::StartDefaults`), so they are written once.

use std::path::PathBuf;

use lrc::learn::ModelKind;
use lrc::sim::{Rects, Scheduler, StartDefaults, StartSpec};

/// The classifier (`--model`), for `train` and `compile` alike.
#[derive(Clone, Copy, Debug, Default, clap::ValueEnum)]
pub enum Model {
    /// An RBF SVM (C-SVC, one-versus-one).
    #[default]
    Svm,
    /// Kernel regularised least squares (one-versus-all).
    Rls,
}

impl Model {
    pub fn kind(self) -> ModelKind {
        match self {
            Model::Svm => ModelKind::Svm,
            Model::Rls => ModelKind::Rls,
        }
    }
}

/// The start worlds.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct StartArgs {
    /// Start rectangles on a floor, ROWSxCOLS, each side a number or an
    /// inclusive range (`2..8x2..8`, `3x4`); repeatable [default, unless
    /// --worlds or --generated is given: 2..8x2..8; verify: 2..4x2..4]
    #[arg(long, value_name = "ROWSxCOLS")]
    pub rect: Vec<Rects>,
    /// Also every start world (`.world` file) in this folder.
    #[arg(long, value_name = "DIR")]
    pub worlds: Option<PathBuf>,
    /// Also N random obstacle courses (half with a floor, half standing on a
    /// strip of obstacles with none), drawn from --generated-seed.
    #[arg(long, value_name = "N")]
    pub generated: Option<u64>,
    /// The seed of the random obstacle courses.
    #[arg(long, value_name = "SEED", default_value_t = 0)]
    pub generated_seed: u64,
}

/// The turn orders each start runs under.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct EpisodeArgs {
    /// The schedulers (comma-separated or repeated): sequential, random
    /// [default: sequential, and random when --seeds or --seed is given;
    /// compile and teach: both]
    #[arg(long, value_delimiter = ',')]
    pub scheduler: Vec<Scheduler>,
    /// How many seeds the random scheduler runs, from --seed on [default:
    /// 1; compile: 8; teach: 10]
    #[arg(long, value_name = "N")]
    pub seeds: Option<u64>,
    /// The random scheduler's first seed (measure on seeds a teaching loop
    /// or an enumeration never ran) [default: 0]
    #[arg(long, value_name = "SEED", alias = "first-seed")]
    pub seed: Option<u64>,
}

impl StartArgs {
    /// The library's start set description, the world files read.
    pub fn spec(&self) -> lrc::Result<StartSpec> {
        let mut worlds = Vec::new();
        if let Some(dir) = &self.worlds {
            let mut set = lrc::sim::StartSet::new();
            if crate::add_world_files(&mut set, dir)? == 0 {
                return Err(lrc::Error::usage(format!(
                    "--worlds {}: no .world files there",
                    dir.display()
                )));
            }
            worlds = set.to_vec();
        }
        Ok(StartSpec {
            rects: self.rect.clone(),
            worlds,
            generated: self.generated.map(|n| (n, self.generated_seed)),
            ..StartSpec::default()
        })
    }

    /// The start set, with `defaults` where nothing is given.
    pub fn starts(&self, defaults: &StartDefaults) -> lrc::Result<lrc::sim::StartSet> {
        self.spec()?.starts(defaults)
    }
}

/// The start set and its episodes.
pub fn run_matrix(
    starts: &StartArgs,
    episodes: &EpisodeArgs,
    max_moves: Option<u64>,
    defaults: &StartDefaults,
) -> lrc::Result<lrc::sim::RunMatrix> {
    let spec = StartSpec {
        schedulers: episodes.scheduler.clone(),
        seeds: episodes.seeds,
        first_seed: episodes.seed,
        max_moves,
        ..starts.spec()?
    };
    spec.run_matrix(defaults)
}
