//! Whether the rules before a rule together match every window it matches:
//! the complete dead-rule test of `lrc check`.
//!
//! A key design decision is to reason over the windows that can exist, cell
//! by cell with three values (empty, module, obstacle), not over the 50 key
//! bits: a rule's [`Cube`] is compared through the bits its window set
//! fixes ([`Cube::fixed`]: a cell forced to be a module is forced not to be
//! an obstacle, and the other way round), so that containment
//! ([`Cube::within`]) is containment of the window sets. The test is a
//! Shannon expansion: a rule's cube is
//! covered when one earlier rule contains it, and otherwise it is split on
//! a cell that an overlapping earlier rule constrains more, each part
//! tested in turn. The domain fixes what every window of a [`Domain`] has:
//! on a flat floor the rows below it obstacles (the centre, always the
//! module, is never constrained by a cube).

use crate::cube::Cube;

/// The obstacle bit of every cell (bit 2k + 1).
const OBSTACLE: u64 = 0xA_AAAA_AAAA_AAAA & ((1 << 50) - 1);

/// Which windows can exist at all.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// Every window with its centre a module (any world, obstacles
    /// anywhere).
    AnyWorld,
    /// Worlds with a floor and no listed obstacles: obstacles are exactly
    /// the cells under the floor, so a window holds no obstacle, or the
    /// bottom row of obstacles, or the two bottom rows (the centre stands
    /// on or above the floor).
    FlatFloor,
}

impl Domain {
    /// The domain as a union of cubes.
    pub fn cubes(self) -> Vec<Cube> {
        let row = |r: usize| -> u64 { (0..5).map(|c| 3u64 << (2 * (5 * c + r))).sum() };
        let obstacles_in = |r: usize| -> u64 { (0..5).map(|c| 2u64 << (2 * (5 * c + r))).sum() };
        match self {
            Domain::AnyWorld => vec![Cube::new(0, 0)],
            Domain::FlatFloor => {
                let mut out = Vec::new();
                // Floor rows: none; row 4 (two below the centre); rows 3, 4.
                for floor_rows in [&[][..], &[4][..], &[3, 4][..]] {
                    let mut mask = OBSTACLE;
                    let mut value = 0;
                    for &r in floor_rows {
                        mask |= row(r);
                        value |= obstacles_in(r);
                    }
                    out.push(Cube::try_new(mask, value).expect("non-empty"));
                }
                out
            }
        }
    }
}

/// The answer of a coverage test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Covered {
    Yes,
    No,
    /// The expansion ran out of its node budget.
    Unknown,
}

/// Whether every window of `cube` (inside `domain`) is matched by one of
/// `earlier`, within `budget` expansion nodes.
pub fn covered(cube: Cube, earlier: &[Cube], domain: Domain, budget: usize) -> Covered {
    let mut nodes = 0usize;
    let mut all = Covered::Yes;
    for d in domain.cubes() {
        let Some(part) = cube.meet(d) else { continue };
        match expand(part, earlier, &mut nodes, budget) {
            Covered::Yes => {}
            Covered::No => return Covered::No,
            Covered::Unknown => all = Covered::Unknown,
        }
    }
    all
}

fn expand(cube: Cube, earlier: &[Cube], nodes: &mut usize, budget: usize) -> Covered {
    *nodes += 1;
    if *nodes > budget {
        return Covered::Unknown;
    }
    let overlapping: Vec<Cube> = earlier
        .iter()
        .filter_map(|e| e.meet(cube).map(|_| *e))
        .collect();
    if overlapping.is_empty() {
        return Covered::No;
    }
    if overlapping.iter().any(|&e| cube.within(e)) {
        return Covered::Yes;
    }
    // Split on the cell the most overlapping rules constrain beyond `cube`.
    let fixed = cube.fixed();
    let mut best = (0usize, 0usize);
    for k in 0..25 {
        let cell = 3u64 << (2 * k);
        if fixed & cell == cell {
            continue;
        }
        let count = overlapping
            .iter()
            .filter(|e| e.fixed() & cell & !fixed != 0)
            .count();
        if count > best.0 {
            best = (count, k);
        }
    }
    let k = best.1;
    let mut result = Covered::Yes;
    for v in [0u64, 1, 2] {
        let Some(part) = Cube::new(3 << (2 * k), v << (2 * k)).meet(cube) else {
            continue;
        };
        match expand(part, &overlapping, nodes, budget) {
            Covered::Yes => {}
            Covered::No => return Covered::No,
            Covered::Unknown => result = Covered::Unknown,
        }
    }
    result
}
