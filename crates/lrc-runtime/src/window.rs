//! The 5×5 window and its 50-bit key.
//!
//! A key design decision is that the key *is* the window: there is no second
//! representation to keep in sync. [`WindowKey`] only guarantees the
//! invariants every window has (no bit above 50, no cell both robot and
//! obstacle, the centre a robot), so rule matching is one mask-and-compare.

use core::fmt;

/// Width and height of the window.
pub const SIDE: usize = 5;
/// Number of feature bits in a key.
pub const KEY_BITS: u32 = 50;
/// The index k = 5c + r of the centre cell.
pub const CENTRE: usize = 12;

/// What a cell of the lattice holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Cell {
    Empty,
    Module,
    Obstacle,
}

/// A 5×5 window, packed as `MODEL.md` says.
///
/// Ordering is that of the packed integer, so sorted keys are deterministic
/// everywhere (tables, hashes, generated code). Its layout is the
/// `u64`'s, so a slice of keys can be handed to C's `lrc_decide_many` as
/// an array of `uint64_t`.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(transparent)]
pub struct WindowKey(u64);

/// Why a 64-bit integer is not a window key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyError {
    /// A bit at or above bit 50 is set.
    HighBits,
    /// Cell k has both its robot and its obstacle bit set.
    BothBits { cell: usize },
    /// The centre cell is not a robot.
    CentreNotModule,
}

impl fmt::Display for KeyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KeyError::HighBits => f.write_str("a bit at or above bit 50 is set"),
            KeyError::BothBits { cell } => {
                write!(f, "cell {cell} is both robot and obstacle")
            }
            KeyError::CentreNotModule => f.write_str("the centre cell is not a module"),
        }
    }
}

/// The two bits of one cell, as [`WindowKey::cell_bits`] gives them and
/// generated code matches them.
pub mod bits {
    /// Neither bit: empty.
    pub const EMPTY: u64 = 0;
    /// Bit 0: a module.
    pub const MODULE: u64 = 1;
    /// Bit 1: an obstacle.
    pub const OBSTACLE: u64 = 2;
}

const ROBOT_BITS: u64 = 0x5_5555_5555_5555 & ((1 << KEY_BITS) - 1);

impl WindowKey {
    /// The window whose only module is the centre.
    pub const LONE: WindowKey = WindowKey(1 << (2 * CENTRE));

    /// The cell index k = 5c + r of column `c` (west to east) and row `r`
    /// (north to south).
    pub const fn cell_index(c: usize, r: usize) -> usize {
        5 * c + r
    }

    /// The cell index of the offset `(dx, dy)` from the centre (y north),
    /// if it lies in the window.
    pub const fn offset_index(dx: i32, dy: i32) -> Option<usize> {
        if dx < -2 || dx > 2 || dy < -2 || dy > 2 {
            None
        } else {
            Some(Self::cell_index((dx + 2) as usize, (2 - dy) as usize))
        }
    }

    /// Checks the invariants and wraps the integer.
    pub const fn from_bits(bits: u64) -> Result<WindowKey, KeyError> {
        if bits >> KEY_BITS != 0 {
            return Err(KeyError::HighBits);
        }
        let both = bits & (bits >> 1) & ROBOT_BITS;
        if both != 0 {
            return Err(KeyError::BothBits {
                cell: (both.trailing_zeros() / 2) as usize,
            });
        }
        if bits & (1 << (2 * CENTRE)) == 0 || bits & (1 << (2 * CENTRE + 1)) != 0 {
            return Err(KeyError::CentreNotModule);
        }
        Ok(WindowKey(bits))
    }

    /// The packed integer.
    pub const fn bits(self) -> u64 {
        self.0
    }

    /// Builds a key from a cell function over (column, row); the centre is
    /// forced to be a module.
    pub fn from_fn(mut cell: impl FnMut(usize, usize) -> Cell) -> WindowKey {
        let mut bits = 0u64;
        for c in 0..SIDE {
            for r in 0..SIDE {
                let k = Self::cell_index(c, r);
                let v = if k == CENTRE {
                    Cell::Module
                } else {
                    cell(c, r)
                };
                bits |= encode(v) << (2 * k);
            }
        }
        WindowKey(bits)
    }

    /// The key of a module's sensed window: `rows[r][c]`, row r north to
    /// south, column c west to east, the module itself at the centre.
    /// Refused when the centre is not a module (a sensor fault).
    pub const fn from_cells(rows: [[Cell; SIDE]; SIDE]) -> Result<WindowKey, KeyError> {
        if !matches!(rows[2][2], Cell::Module) {
            return Err(KeyError::CentreNotModule);
        }
        let mut bits = 0u64;
        let mut r = 0;
        while r < SIDE {
            let mut c = 0;
            while c < SIDE {
                bits |= encode(rows[r][c]) << (2 * Self::cell_index(c, r));
                c += 1;
            }
            r += 1;
        }
        Ok(WindowKey(bits))
    }

    /// The two bits of cell k ([`bits`]): what generated code matches on.
    #[inline]
    pub const fn cell_bits(self, k: usize) -> u64 {
        (self.0 >> (2 * k)) & 3
    }

    /// The cell with index k.
    pub const fn cell_at(self, k: usize) -> Cell {
        decode((self.0 >> (2 * k)) & 3)
    }

    /// The cell in column `c` (0 west) and row `r` (0 north).
    pub const fn cell(self, c: usize, r: usize) -> Cell {
        self.cell_at(Self::cell_index(c, r))
    }

    /// The cell at offset `(dx, dy)` from the centre, y north; `None` outside.
    pub const fn at(self, dx: i32, dy: i32) -> Option<Cell> {
        match Self::offset_index(dx, dy) {
            Some(k) => Some(self.cell_at(k)),
            None => None,
        }
    }

    /// This key with cell k replaced. The centre stays a module.
    pub const fn with_cell(self, k: usize, cell: Cell) -> WindowKey {
        if k == CENTRE {
            return self;
        }
        let cleared = self.0 & !(3 << (2 * k));
        WindowKey(cleared | (encode(cell) << (2 * k)))
    }

    /// The 50 features as 0/1, feature i being bit i.
    pub fn features(self) -> [u8; KEY_BITS as usize] {
        let mut out = [0u8; KEY_BITS as usize];
        for (i, f) in out.iter_mut().enumerate() {
            *f = ((self.0 >> i) & 1) as u8;
        }
        out
    }

    /// The window as 5 text rows, north first: `@` the centre, `o` a module,
    /// `#` an obstacle, `.` empty (the picture notation of lrc's languages).
    pub fn rows(self) -> [[u8; SIDE]; SIDE] {
        let mut out = [[b'.'; SIDE]; SIDE];
        for (r, row) in out.iter_mut().enumerate() {
            for (c, ch) in row.iter_mut().enumerate() {
                *ch = if Self::cell_index(c, r) == CENTRE {
                    b'@'
                } else {
                    match self.cell(c, r) {
                        Cell::Empty => b'.',
                        Cell::Module => b'o',
                        Cell::Obstacle => b'#',
                    }
                };
            }
        }
        out
    }
}

const fn encode(cell: Cell) -> u64 {
    match cell {
        Cell::Empty => 0,
        Cell::Module => 1,
        Cell::Obstacle => 2,
    }
}

const fn decode(bits: u64) -> Cell {
    match bits {
        1 => Cell::Module,
        2 => Cell::Obstacle,
        _ => Cell::Empty,
    }
}

impl fmt::Debug for WindowKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "WindowKey({:#015x})", self.0)
    }
}

/// Five lines, north first, in the notation of [`WindowKey::rows`].
impl fmt::Display for WindowKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, row) in self.rows().iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            for &ch in row {
                write!(f, "{}", ch as char)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::format;

    #[test]
    fn sensed_cells_make_the_key_the_simulator_makes() {
        let mut rows = [[Cell::Empty; SIDE]; SIDE];
        rows[2][2] = Cell::Module;
        assert_eq!(WindowKey::from_cells(rows), Ok(WindowKey::LONE));
        rows[1][2] = Cell::Module; // north
        rows[2][3] = Cell::Obstacle; // east
        let k = WindowKey::from_cells(rows).unwrap();
        assert_eq!(k, WindowKey::from_fn(|c, r| rows[r][c]));
        assert_eq!(k.at(0, 1), Some(Cell::Module));
        assert_eq!(k.cell_bits(17), bits::OBSTACLE);
        assert_eq!(k.cell_bits(11), bits::MODULE);
        assert_eq!(k.cell_bits(0), bits::EMPTY);
        rows[2][2] = Cell::Obstacle;
        assert_eq!(WindowKey::from_cells(rows), Err(KeyError::CentreNotModule));
    }

    #[test]
    fn layout_matches_model_md() {
        // Cell k = 5c + r: column-major, north first.
        assert_eq!(WindowKey::cell_index(0, 0), 0);
        assert_eq!(WindowKey::cell_index(0, 4), 4);
        assert_eq!(WindowKey::cell_index(1, 0), 5);
        assert_eq!(WindowKey::cell_index(2, 2), CENTRE);
        // North-west corner is (dx, dy) = (-2, 2); south-east is (2, -2).
        assert_eq!(WindowKey::offset_index(-2, 2), Some(0));
        assert_eq!(WindowKey::offset_index(2, -2), Some(24));
        assert_eq!(WindowKey::offset_index(0, 1), Some(11));
        assert_eq!(WindowKey::offset_index(1, 0), Some(17));
        assert_eq!(WindowKey::offset_index(3, 0), None);
        // The lone module sets feature 2·12 = 24 only.
        assert_eq!(WindowKey::LONE.bits(), 1 << 24);
        // A module north of the centre: cell 11, robot bit 22.
        let k = WindowKey::LONE.with_cell(11, Cell::Module);
        assert_eq!(k.bits(), (1 << 24) | (1 << 22));
        // An obstacle east: cell 17, obstacle bit 35.
        let k = WindowKey::LONE.with_cell(17, Cell::Obstacle);
        assert_eq!(k.bits(), (1 << 24) | (1 << 35));
        assert_eq!(k.at(1, 0), Some(Cell::Obstacle));
        assert_eq!(format!("{k}"), ".....\n.....\n..@#.\n.....\n.....");
    }

    #[test]
    fn invalid_keys_are_refused() {
        assert_eq!(WindowKey::from_bits(0), Err(KeyError::CentreNotModule));
        assert_eq!(
            WindowKey::from_bits((1 << 24) | (1 << 50)),
            Err(KeyError::HighBits)
        );
        assert_eq!(
            WindowKey::from_bits((1 << 24) | 0b11),
            Err(KeyError::BothBits { cell: 0 })
        );
        assert_eq!(WindowKey::from_bits(1 << 24), Ok(WindowKey::LONE));
    }
}
