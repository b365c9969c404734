//! From a decided label to what the motors do: the move as a slide along a
//! substrate or a swing around a pivot, read off the module's own window.
//!
//! A key design decision is that the module works out the helpers of its
//! move (which neighbours it slides along, which one it swings around)
//! from the same 5×5 window it decided on, by the local rules of
//! `MODEL.md` ("Moves and labels"), so firmware needs nothing beyond the
//! key to actuate. Connectivity of the rest of the robot is not local and
//! is not checked here: the rules are trusted to keep it.

use crate::{Cell, Label, WindowKey};

/// A move as the module carries it out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Motion {
    /// Do nothing this turn.
    Stay,
    /// Slide one cell `toward` (N, E, S or W) along the two modules on the
    /// `along` side (the one beside the module and the one beside the
    /// target).
    Slide { toward: Label, along: Label },
    /// Swing `toward` (NE, SE, SW or NW) around the module on the `pivot`
    /// side, through the empty cell on the `through` side.
    Pivot {
        toward: Label,
        pivot: Label,
        through: Label,
    },
}

/// Why the window does not allow the move.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Blocked {
    /// The target cell holds a module or an obstacle.
    TargetNotEmpty,
    /// A slide without two modules on either side to slide along.
    NoSubstrate,
    /// A swing without an empty cell to pass and a module to pivot around.
    NoPivot,
}

impl core::fmt::Display for Blocked {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Blocked::TargetNotEmpty => "the target cell is not empty",
            Blocked::NoSubstrate => "no pair of modules to slide along",
            Blocked::NoPivot => "no module to swing around through an empty cell",
        })
    }
}

impl Motion {
    /// The motion that carries out `label` for a module that sees `key`:
    /// the first substrate side (or pivot order) in the order of
    /// [`Label::components`] that the window allows.
    pub fn plan(label: Label, key: WindowKey) -> Result<Motion, Blocked> {
        let cell = |d: (i32, i32)| key.at(d.0, d.1).unwrap_or(Cell::Empty);
        let Some((a, b)) = label.components() else {
            return Ok(Motion::Stay);
        };
        let d = label.delta();
        if cell(d) != Cell::Empty {
            return Err(Blocked::TargetNotEmpty);
        }
        if label.is_cardinal() {
            for along in [a, b] {
                let e = along.delta();
                if cell(e) == Cell::Module && cell((d.0 + e.0, d.1 + e.1)) == Cell::Module {
                    return Ok(Motion::Slide {
                        toward: label,
                        along,
                    });
                }
            }
            Err(Blocked::NoSubstrate)
        } else {
            for (through, pivot) in [(a, b), (b, a)] {
                if cell(through.delta()) == Cell::Empty && cell(pivot.delta()) == Cell::Module {
                    return Ok(Motion::Pivot {
                        toward: label,
                        pivot,
                        through,
                    });
                }
            }
            Err(Blocked::NoPivot)
        }
    }

    /// The direction moved, `Label::Stay` for none.
    pub const fn label(self) -> Label {
        match self {
            Motion::Stay => Label::Stay,
            Motion::Slide { toward, .. } | Motion::Pivot { toward, .. } => toward,
        }
    }

    /// The displacement `(dx, dy)`, y north.
    pub const fn delta(self) -> (i32, i32) {
        self.label().delta()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(rows: [&str; 5]) -> WindowKey {
        let mut cells = [[Cell::Empty; 5]; 5];
        for (r, row) in rows.iter().enumerate() {
            for (c, ch) in row.bytes().enumerate() {
                cells[r][c] = match ch {
                    b'o' | b'@' => Cell::Module,
                    b'#' => Cell::Obstacle,
                    _ => Cell::Empty,
                };
            }
        }
        WindowKey::from_cells(cells).unwrap()
    }

    #[test]
    fn slides_and_swings_name_their_helpers() {
        let climb = key([".....", ".....", "..@o.", "...o.", "....."]);
        assert_eq!(Motion::plan(Label::N, climb), Err(Blocked::NoSubstrate));
        let climb = key([".....", "...o.", "..@o.", ".....", "....."]);
        assert_eq!(
            Motion::plan(Label::N, climb),
            Ok(Motion::Slide {
                toward: Label::N,
                along: Label::E
            })
        );
        let swing = key([".....", ".....", "..@o.", ".....", "....."]);
        assert_eq!(
            Motion::plan(Label::NE, swing),
            Ok(Motion::Pivot {
                toward: Label::NE,
                pivot: Label::E,
                through: Label::N
            })
        );
        assert_eq!(Motion::plan(Label::E, swing), Err(Blocked::TargetNotEmpty));
        assert_eq!(Motion::plan(Label::SW, swing), Err(Blocked::NoPivot));
        assert_eq!(Motion::plan(Label::Stay, swing), Ok(Motion::Stay));
        assert_eq!(Motion::plan(Label::NE, swing).unwrap().delta(), (1, 1));
    }
}
