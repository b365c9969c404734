//! What decides the turns of an episode: a window controller, or a decider
//! that sees the whole world (the planner, `crate::plan`).
//!
//! A key design decision is that the runtime's `Controller` stays a pure
//! function of the window key (what a module's firmware can run), and the
//! simulator gets a second, wider seam here: a [`Decider`] is asked once
//! when an episode starts ([`Decider::begin`], where a planner searches
//! from the start world, or refuses it) and returns the [`Turns`] that
//! answer each turn from the grid, the mover's position and its window.
//! Every `Controller` is a `Decider` (a blanket impl that reads the key
//! alone), so every pass that runs episodes can take either, and the
//! runtime crate knows nothing of it.

use crate::lattice::{Pos, World};
use crate::runtime::{Controller, Label, WindowKey};

use super::grid::Grid;

/// Decides the turns of episodes. Implemented by every
/// [`Controller`] (the window alone decides) and by the planner.
pub trait Decider: Sync {
    /// Prepares an episode from `start` whose goal is `goal_dx` cells: the
    /// turns' decisions, or why this decider cannot run from there (the
    /// planner: a start beyond its bound is bad input, a goal it cannot
    /// reach `Error::Infeasible`).
    fn begin(&self, start: &World, goal_dx: u32) -> crate::Result<Box<dyn Turns + '_>>;
}

/// The decisions of one episode.
pub trait Turns {
    /// The label of the module at `at` (its window `key`) in `grid`;
    /// `None` when this decider has no answer for the configuration (a
    /// planner asked about a configuration its search never reached),
    /// which an episode takes as STAY.
    fn decide(&mut self, grid: &Grid, at: Pos, key: WindowKey) -> Option<Label>;

    /// [`Turns::decide`], told what another controller (the table being
    /// taught) decides there: a decider with several equally good answers
    /// returns `preferred` when it is one of them. By default the same as
    /// `decide`.
    fn decide_preferring(
        &mut self,
        grid: &Grid,
        at: Pos,
        key: WindowKey,
        preferred: Label,
    ) -> Option<Label> {
        let _ = preferred;
        self.decide(grid, at, key)
    }
}

/// A window controller's turns: its decision on the key.
pub struct Windows<'a, C: ?Sized>(pub &'a C);

impl<C: Controller + ?Sized> Turns for Windows<'_, C> {
    fn decide(&mut self, _: &Grid, _: Pos, key: WindowKey) -> Option<Label> {
        Some(self.0.decide(key))
    }
}

impl<C: Controller + ?Sized> Decider for C {
    fn begin(&self, _: &World, _: u32) -> crate::Result<Box<dyn Turns + '_>> {
        Ok(Box::new(Windows(self)))
    }
}

/// `error` from a start named `name`, with the name in front of its
/// message (a decider's refusal does not know the start's name).
pub fn for_start(error: crate::Error, name: &str) -> crate::Error {
    use crate::Error;
    match error {
        Error::Usage(m) => Error::Usage(format!("{name}: {m}")),
        Error::Infeasible(m) => Error::Infeasible(format!("{name}: {m}")),
        other => other,
    }
}
