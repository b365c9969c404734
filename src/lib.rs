//! lrc, the lattice rule compiler: from a few human demonstrations of a
//! lattice robot's gait to an explicit, checked rule table that every module
//! can execute on its own.
//!
//! # Steps
//! The data flows one way; the modules follow it in order.
//! - **syntax**: demonstration files (`grammar/demo.pest`,
//!   [`syntax::demo::parse_demo_file`]) and rule files (`grammar/rules.pest`)
//!   are parsed into plain values; pest types never leave that layer.
//! - **demo**: each demonstration is replayed under the [`lattice`] model
//!   ([`demo::load`]); an illegal move is a located diagnostic.
//! - **dataset**: the replayed moves become the training set of labelled
//!   5×5 windows ([`dataset::TrainingSet::from_demos`], written by
//!   [`dataset::write_libsvm`] and read by [`dataset::read_libsvm`]).
//! - **learn**: an RBF SVM (dual solved by clarabel) or kernel RLS, with
//!   parameters chosen by leave-one-out cross-validation.
//! - **enumerate**: the windows a controller reaches in episodes from a
//!   start set.
//! - **minimise**: a rule table with don't-care cells that reproduces the
//!   model on every reached window.
//! - **emit**: the `.lr` text with provenance ([`emit`], printed by
//!   [`rules::print`]), and any table as generated Rust `match` code
//!   ([`emit::rust`], for build scripts through [`build`]).
//! - **check**: dead rules, overlapping rules and disconnection hazards of a
//!   table ([`check::check`]).
//! - **verify**: every configuration reachable under every turn order from
//!   small starts, with verdicts on safety and progress and the shortest
//!   counterexamples ([`verify::verify`]).
//! - **diff**: how two controllers decide on the same windows, and how two
//!   tables differ rule by rule ([`diff::semantic`], [`diff::structural`]).
//!
//! [`compile::compile`] runs learn → enumerate → minimise → emit for
//! `lrc compile`; [`rules`] holds the `.lr` table and its execution.
//! Every pass that runs many episodes takes one [`sim::RunMatrix`] (a
//! [`sim::StartSet`] × schedulers × seeds).
//!
//! Beside the pipeline: [`runtime`] (keys, labels, the `Controller` trait,
//! rule execution; its own dependency-free crate), [`lattice`] (the model of
//! `MODEL.md`), [`sim`] (episodes, schedulers, traces, evaluation over a
//! matrix of start worlds; [`sim::run_episode`], [`sim::eval`]),
//! [`controllers`] (controllers named on the command line), [`plan`] (the
//! planner, `builtin:planner`: an exact search to the goal that answers
//! each turn; a `sim::Decider`, not a window controller), [`diag`]
//! (diagnostics as data),
//! [`io`] (all file access), [`render`] (reports as text), [`svg`] and
//! [`progress`] (what a person looks at).

#![forbid(unsafe_code)]

pub use lrc_runtime as runtime;

// The build-script API and what it reads and writes: all that a
// controller's build.rs gets with `default-features = false`.
pub mod build;
pub mod diag;
pub mod emit;
pub mod io;
pub mod rules;
pub mod syntax;

/// Declares modules that exist with the `full` feature (the default) only.
macro_rules! with_full_feature {
    ($($module:item)*) => { $( #[cfg(feature = "full")] $module )* };
}

// The learner, the simulator, the checks and what the binary uses.
with_full_feature! {
    pub mod check;
    pub mod compile;
    pub mod controllers;
    pub mod cube;
    pub mod dataset;
    pub mod demo;
    pub mod diff;
    pub mod enumerate;
    pub mod lattice;
    pub mod learn;
    pub mod memo;
    pub mod minimise;
    pub mod plan;
    pub mod progress;
    pub mod render;
    pub mod sim;
    pub mod studio;
    pub mod svg;
    pub mod teach;
    pub mod verify;
}

pub use diag::{Diagnostic, Error, Result, Source};
