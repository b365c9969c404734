//! The runtime of lrc: what a module needs on board to execute a rule table.
//!
//! A module sees the 5×5 window centred on itself, encodes it as a 50-bit
//! [`WindowKey`], and asks a [`Controller`] for a [`Label`]: STAY or one of
//! the eight directions. Rule tables compiled by lrc, trained models and
//! generated Rust `match` code all answer through the same trait.
//!
//! Around the decision, firmware gets what it needs each turn: the key from
//! the module's sensed 5×5 cells ([`WindowKey::from_cells`]) and the label
//! as a motion to actuate ([`Motion::plan`]: which neighbours to slide
//! along or swing around).
//!
//! A key design decision of this crate is that it is `#![no_std]`, depends
//! on nothing and does no I/O and no allocation, so that generated
//! controllers can link it alone on a small processor (the `std` feature,
//! on by default, adds only `Controller` for `Box`). Everything heavy
//! (parsing, learning, simulation) lives in the `lrc` crate, which
//! re-exports this one as `lrc::runtime`.
//!
//! The encoding is the contract of `MODEL.md` ("The 5×5 view"): column c = 0..4
//! runs west to east, row r = 0..4 north to south, cell k = 5c + r owns bit 2k
//! (robot) and bit 2k + 1 (obstacle); both clear means empty.

#![no_std]
#![forbid(unsafe_code)]

#[cfg(any(feature = "std", test))]
extern crate std;

pub mod guard;
mod label;
pub mod lookup;
mod motion;
mod rules;
pub mod sliced;
mod window;

pub use guard::{guard, proves_connected, Guarded};
pub use label::{Label, ParseLabelError};
pub use motion::{Blocked, Motion};
pub use rules::{CompiledRule, RuleSet};
pub use window::{bits, Cell, KeyError, WindowKey, CENTRE, KEY_BITS, SIDE};

/// A local controller: the decision of one module from its window alone.
///
/// Implementations must be pure functions of the key (the simulator, the
/// distiller and the verifier all assume that asking twice gives the same
/// answer) and cheap: no I/O, no allocation.
pub trait Controller: Sync {
    /// The label this controller decides for a module that sees `key`.
    fn decide(&self, key: WindowKey) -> Label;
}

impl<C: Controller + ?Sized> Controller for &C {
    fn decide(&self, key: WindowKey) -> Label {
        (**self).decide(key)
    }
}

#[cfg(feature = "std")]
impl<C: Controller + ?Sized> Controller for std::boxed::Box<C> {
    fn decide(&self, key: WindowKey) -> Label {
        (**self).decide(key)
    }
}

/// A controller given by a plain function, handy for tests and examples.
pub struct FnController<F>(pub F);

impl<F: Fn(WindowKey) -> Label + Sync> Controller for FnController<F> {
    fn decide(&self, key: WindowKey) -> Label {
        (self.0)(key)
    }
}

/// Valid keys for the unit tests, from a fixed seed (an LCG): every cell
/// drawn from `cells` (a cell listed twice is drawn twice as often), the
/// centre a module.
#[cfg(test)]
pub(crate) fn test_keys(seed: u64, cells: &'static [Cell]) -> impl Iterator<Item = WindowKey> {
    let mut state = seed;
    core::iter::repeat(()).map(move |_| {
        WindowKey::from_fn(|_, _| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            cells[(state >> 33) as usize % cells.len()]
        })
    })
}
