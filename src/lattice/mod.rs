//! The lattice model of `MODEL.md`: cells, worlds, move legality and the
//! connectivity rule.
//!
//! This is the reference every other pass agrees with: the demonstration
//! checker replays moves with [`check_move`], the simulator asks the same
//! questions (with incremental bookkeeping of its own, tested against this
//! module), and the rule checker reasons about windows with [`check_local`].
//!
//! A key design decision is that legality is split in two. Everything but
//! connectivity depends only on the mover's 8-neighbourhood, so
//! [`check_local`] takes a cell lookup relative to the mover and works as
//! well on a window key as on a world. Connectivity is global and lives in
//! [`World::connected_without`].

mod moves;
mod picture;
mod world;

pub use moves::{check_local, check_move, legal_directions, movable, Illegal};
pub use picture::{render_around, render_box};
pub use world::{Pos, World, WorldError};

pub use crate::runtime::{Cell, Label, WindowKey};

#[cfg(test)]
pub(crate) use picture::test_world;
