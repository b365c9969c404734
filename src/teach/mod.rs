//! Teaching: demonstrations where the compiled table fails (the idea of
//! DAgger, Ross, Gordon and Bagnell 2011, with demonstration files as the
//! data set, so that every label stays readable and reviewable).
//!
//! - [`record`]: an episode of any controller, or a teacher's answer, as
//!   demonstration text.
//! - [`examine`]: the table's episodes on a start set (both schedulers,
//!   seeds), each failing one's first wrong decision, the hazard windows,
//!   and, given a teacher, every visited decision where the teacher would
//!   do otherwise.
//! - [`stubs`]: one demonstration stub per distinct failure, for a person.
//! - [`questions`]: the same examination as questions for a person
//!   (`lrc teach --ask`, the studio's teach view), and [`answers_text`],
//!   their answers as people's demonstrations with an `asked by` header.
//! - [`teach`]: the loop: compile, examine, record the teacher's answers as
//!   demonstrations, recompile, round after round.
//!
//! A key design decision is that the teacher never overrides a person: a
//! window a human demonstration labels is never taught, and where the
//! teacher's decision differs from the human label the disagreement is
//! reported as a conflict (a teacher must be consistent with the
//! demonstrations it extends, or the mixture walks neither gait).

mod ask;
mod config;
mod examine;
mod lessons;
pub mod record;
mod repair;
mod rounds;
mod text;

pub use ask::*;
pub use config::*;
pub use examine::*;
pub use lessons::*;
pub use repair::{repair_lessons, Repair, REPAIR_TEACHER};
pub use rounds::*;
pub use text::*;
#[doc(inline)]
pub use crate::render::teach::curve_svg;

use std::collections::{BTreeMap, BTreeSet};

use rayon::prelude::*;

use crate::compile::{CompileConfig, Compiled};
use crate::dataset::TrainingSet;
use crate::demo::DemoSet;
use crate::diag::{Result, Source};
use crate::lattice::{check_local, check_move, Cell, Label, Pos, World};
use crate::progress::Progress;
use crate::runtime::{Controller, WindowKey};
use crate::sim::{
    for_start, run_episode_observed, Decider, Grid, Outcome, RunMatrix, Scheduler, SimConfig,
    Turns,
};

use record::{Recording, Step};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::ModelKind;

    #[test]
    fn the_settings_refuse_a_target_beyond_one_and_empty_budgets() {
        let compile = CompileConfig::builder(ModelKind::Svm).build().unwrap();
        let cfg = TeachConfig::builder(compile.clone()).build().unwrap();
        assert_eq!((cfg.rounds(), cfg.max_lessons()), (5, 400));
        assert_eq!(cfg.taught_dir(), "demos/taught");
        // The examination defaults to the compile's starts with ten seeds.
        assert_eq!(cfg.exam().seeds(), 10);
        assert_eq!(
            cfg.exam().starts().len(),
            compile.matrix().starts().len()
        );
        for bad in [
            TeachConfig::builder(compile.clone()).target(1.5),
            TeachConfig::builder(compile.clone()).target(f64::NAN),
            TeachConfig::builder(compile.clone()).max_lessons(0),
            TeachConfig::builder(compile.clone()).verify_max_states(0),
        ] {
            assert!(bad.build().is_err());
        }
    }
}
