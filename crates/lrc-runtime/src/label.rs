//! The nine labels: STAY and the eight directions, clockwise from north.
//!
//! The numbering (0 STAY, 1 N, 2 NE, 3 E, 4 SE, 5 S, 6 SW, 7 W, 8 NW) is the
//! one of `MODEL.md` and of the seed paper's Fig. 2(b); it is also the class
//! number written in LIBSVM files, so it must never change.

use core::fmt;
use core::str::FromStr;

/// What a module decides in its turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum Label {
    Stay = 0,
    N = 1,
    NE = 2,
    E = 3,
    SE = 4,
    S = 5,
    SW = 6,
    W = 7,
    NW = 8,
}

impl Label {
    /// All nine labels in numeric order.
    pub const ALL: [Label; 9] = [
        Label::Stay,
        Label::N,
        Label::NE,
        Label::E,
        Label::SE,
        Label::S,
        Label::SW,
        Label::W,
        Label::NW,
    ];

    /// The eight directions, clockwise from north.
    pub const DIRECTIONS: [Label; 8] = [
        Label::N,
        Label::NE,
        Label::E,
        Label::SE,
        Label::S,
        Label::SW,
        Label::W,
        Label::NW,
    ];

    /// The label with number `n` (0..=8).
    pub const fn from_index(n: u8) -> Option<Label> {
        if n as usize >= Self::ALL.len() {
            None
        } else {
            Some(Self::ALL[n as usize])
        }
    }

    /// The label's number, 0 for STAY.
    pub const fn index(self) -> u8 {
        self as u8
    }

    /// The short name: `STAY`, `N`, `NE`, ….
    pub const fn name(self) -> &'static str {
        match self {
            Label::Stay => "STAY",
            Label::N => "N",
            Label::NE => "NE",
            Label::E => "E",
            Label::SE => "SE",
            Label::S => "S",
            Label::SW => "SW",
            Label::W => "W",
            Label::NW => "NW",
        }
    }

    /// The displacement `(dx, dy)` of the move, `(0, 0)` for STAY; y grows
    /// to the north.
    pub const fn delta(self) -> (i32, i32) {
        match self {
            Label::Stay => (0, 0),
            Label::N => (0, 1),
            Label::NE => (1, 1),
            Label::E => (1, 0),
            Label::SE => (1, -1),
            Label::S => (0, -1),
            Label::SW => (-1, -1),
            Label::W => (-1, 0),
            Label::NW => (-1, 1),
        }
    }

    /// N, E, S or W: the moves that slide along a substrate.
    pub const fn is_cardinal(self) -> bool {
        matches!(self, Label::N | Label::E | Label::S | Label::W)
    }

    /// NE, SE, SW or NW: the convex transitions around a pivot.
    pub const fn is_diagonal(self) -> bool {
        matches!(self, Label::NE | Label::SE | Label::SW | Label::NW)
    }

    /// The opposite direction (STAY for STAY).
    pub const fn reverse(self) -> Label {
        match self {
            Label::Stay => Label::Stay,
            Label::N => Label::S,
            Label::NE => Label::SW,
            Label::E => Label::W,
            Label::SE => Label::NW,
            Label::S => Label::N,
            Label::SW => Label::NE,
            Label::W => Label::E,
            Label::NW => Label::SE,
        }
    }

    /// For a cardinal direction, the two perpendicular cardinal directions;
    /// for a diagonal one, its two cardinal components (vertical first).
    pub const fn components(self) -> Option<(Label, Label)> {
        match self {
            Label::N | Label::S => Some((Label::E, Label::W)),
            Label::E | Label::W => Some((Label::N, Label::S)),
            Label::NE => Some((Label::N, Label::E)),
            Label::SE => Some((Label::S, Label::E)),
            Label::SW => Some((Label::S, Label::W)),
            Label::NW => Some((Label::N, Label::W)),
            Label::Stay => None,
        }
    }

    /// The direction with displacement `(dx, dy)`, if any.
    pub const fn from_delta(dx: i32, dy: i32) -> Option<Label> {
        match (dx, dy) {
            (0, 0) => Some(Label::Stay),
            (0, 1) => Some(Label::N),
            (1, 1) => Some(Label::NE),
            (1, 0) => Some(Label::E),
            (1, -1) => Some(Label::SE),
            (0, -1) => Some(Label::S),
            (-1, -1) => Some(Label::SW),
            (-1, 0) => Some(Label::W),
            (-1, 1) => Some(Label::NW),
            _ => None,
        }
    }
}

impl fmt::Display for Label {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A string that names no label.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseLabelError;

impl fmt::Display for ParseLabelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("expected one of STAY, N, NE, E, SE, S, SW, W, NW")
    }
}

impl FromStr for Label {
    type Err = ParseLabelError;

    /// Accepts the names (`STAY` or `0` for STAY), case-sensitively, and the
    /// numbers 0..=8.
    fn from_str(s: &str) -> Result<Label, ParseLabelError> {
        if let Some(l) = Label::ALL.iter().find(|l| l.name() == s) {
            return Ok(*l);
        }
        match s.parse::<u8>() {
            Ok(n) => Label::from_index(n).ok_or(ParseLabelError),
            Err(_) => Err(ParseLabelError),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::string::ToString;
    use std::vec::Vec;

    #[test]
    fn numbering_is_clockwise_from_north() {
        let names: Vec<_> = Label::ALL.iter().map(|l| (l.index(), l.name())).collect();
        assert_eq!(
            names,
            [
                (0, "STAY"),
                (1, "N"),
                (2, "NE"),
                (3, "E"),
                (4, "SE"),
                (5, "S"),
                (6, "SW"),
                (7, "W"),
                (8, "NW")
            ]
        );
        // Clockwise: each direction's delta is the previous one turned by 45°.
        for w in Label::DIRECTIONS.windows(2) {
            let (ax, ay) = w[0].delta();
            let (bx, by) = w[1].delta();
            assert!(
                ax * by - ay * bx < 0,
                "{} then {} is not clockwise",
                w[0],
                w[1]
            );
        }
    }

    #[test]
    fn parse_and_reverse() {
        for l in Label::ALL {
            assert_eq!(l.name().parse::<Label>(), Ok(l));
            assert_eq!(l.index().to_string().parse::<Label>(), Ok(l));
            assert_eq!(l.reverse().reverse(), l);
            let (dx, dy) = l.delta();
            assert_eq!(Label::from_delta(dx, dy), Some(l));
            assert_eq!(l.reverse().delta(), (-dx, -dy));
        }
        assert!("ne".parse::<Label>().is_err());
        assert!("9".parse::<Label>().is_err());
    }
}
