//! A module's controller with its rule tables linked in as Rust: what a
//! lattice module runs each turn — sense its 5×5 window, build the key,
//! decide, act.
//!
//! The tables are `.lr` files turned into Rust by `build.rs` through
//! `lrc::build` (regenerated when a file changes; a bad file fails the
//! build with its line and column): [`eastward`], the hand-written gait of
//! `rules/eastward.lr`, and [`demos`], the table `lrc compile demos/`
//! wrote to `rules/demos.lr`. A key design decision is that this crate
//! depends on `lrc-runtime` alone, without its `std` feature: what links
//! into firmware is the generated `match` code and the runtime's key and
//! motion helpers, no parser and no allocator.

#![no_std]
#![forbid(unsafe_code)]

use lrc_runtime::{Blocked, Cell, Controller, KeyError, Label, Motion, WindowKey, SIDE};

/// The hand-written eastward gait (`rules/eastward.lr`).
pub mod eastward {
    include!(concat!(env!("OUT_DIR"), "/eastward.rs"));
}

/// The table compiled from the demonstrations (`rules/demos.lr`).
pub mod demos {
    include!(concat!(env!("OUT_DIR"), "/demos.rs"));
}

/// What a module senses: the 5×5 cells around it, `cells[r][c]`, row r
/// north to south and column c west to east, itself at the centre.
pub trait Sense {
    fn sense(&mut self) -> [[Cell; SIDE]; SIDE];
}

/// What a module's motors do with a planned motion.
pub trait Act {
    fn act(&mut self, motion: Motion);
}

/// What happened in one turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Turn {
    /// The table decided `label`, carried out as `motion` (STAY included).
    Acted { label: Label, motion: Motion },
    /// The table decided a move the window does not allow; nothing moved.
    Blocked { label: Label, why: Blocked },
    /// The sensors gave a window without the module at its centre.
    SensorFault(KeyError),
}

/// One module: its table, its sensors and its motors.
pub struct Module<C, S, A> {
    pub controller: C,
    pub sensors: S,
    pub motors: A,
}

impl<C: Controller, S: Sense, A: Act> Module<C, S, A> {
    /// One turn: sense, build the key, decide, plan the motion, act.
    pub fn turn(&mut self) -> Turn {
        let key = match WindowKey::from_cells(self.sensors.sense()) {
            Ok(key) => key,
            Err(e) => return Turn::SensorFault(e),
        };
        let label = self.controller.decide(key);
        match Motion::plan(label, key) {
            Ok(motion) => {
                self.motors.act(motion);
                Turn::Acted { label, motion }
            }
            Err(why) => Turn::Blocked { label, why },
        }
    }
}
