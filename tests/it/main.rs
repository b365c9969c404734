//! The integration tests, one binary (as cargo and ripgrep do): one link
//! instead of one per file. Each module is one area; `common` runs the built
//! `lrc`, `plain` is the independent plain model the replays check against.

mod bad_input;
mod common;
mod compile;
mod compile_cli;
mod courses;
mod demo_laws;
mod demos;
mod docs;
mod emit_c;
mod emit_rust;
mod guard;
mod learn_cli;
mod learn_reference;
mod minimise_espresso;
mod model_laws;
mod plain;
mod plan;
mod plan_cli;
mod rules_cli;
mod rules_sim;
mod sim_cli;
mod sim_reference;
mod studio;
mod teach_ask;
mod teach_cli;
mod train_fixed;
mod verify;
mod verify_stubborn;
mod verify_wide;
mod verify_workers;
