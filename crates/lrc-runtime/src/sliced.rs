//! The bit-sliced shape of generated code: many windows decided together,
//! one bit of each in every machine word, for a host that decides for many
//! modules at once (a simulator, block code stepping a whole robot).
//!
//! A batch of up to [`BATCH`] keys is turned on its side ([`planes`]):
//! plane b holds bit b of every key of the batch, `LANES` words of 64
//! windows. A rule's match over the whole batch is then the AND of the
//! planes (or their complements) of the bits it constrains, so each
//! literal of a rule costs one AND for 64 windows per word, where the
//! other shapes pay at least a load per window. The generated code writes
//! the table's rules as that network of ANDs (shared between rules), the
//! first match as an OR per run of rules with the same label, and the
//! label as four planes of its number's bits; [`guard_fails`] runs the
//! guard's flood over the planes for the windows whose answer needs it,
//! and [`write_labels`] turns the label planes back into one label per
//! window.
//!
//! A key design decision is that no step branches on a window: the only
//! branches are the batch loop's, the flood's (one per two sweeps over the
//! window, taken when a window of the batch still grows) and whether any
//! window of the batch needs the guard at all. A mispredicted branch costs
//! more than the work of a batch's window, so the other shapes' costs (a
//! branch per guarded answer and per word of rules) are what this one
//! removes. The words are plain arrays that the compiler keeps in vector
//! registers where the target has them: no `unsafe`, no intrinsics.

use crate::{Label, WindowKey, CENTRE, KEY_BITS};

/// Words of 64 windows per plane.
pub const LANES: usize = 4;

/// Windows decided together.
pub const BATCH: usize = 64 * LANES;

/// One plane: bit i of word l is the bit of window 64l + i.
pub type Plane = [u64; LANES];

/// Every window of the batch.
pub const ALL: Plane = [!0; LANES];

/// No window of the batch.
pub const NONE: Plane = [0; LANES];

#[inline(always)]
pub fn and(a: Plane, b: Plane) -> Plane {
    core::array::from_fn(|l| a[l] & b[l])
}

/// `a` and not `b`.
#[inline(always)]
pub fn andn(a: Plane, b: Plane) -> Plane {
    core::array::from_fn(|l| a[l] & !b[l])
}

#[inline(always)]
pub fn or(a: Plane, b: Plane) -> Plane {
    core::array::from_fn(|l| a[l] | b[l])
}

#[inline(always)]
pub fn not(a: Plane) -> Plane {
    core::array::from_fn(|l| !a[l])
}

/// Whether any window of the plane is set.
#[inline(always)]
pub fn any(a: Plane) -> bool {
    a.iter().fold(0, |acc, &w| acc | w) != 0
}

/// The batch `keys` (at most [`BATCH`]) on its side: `planes[b]` holds bit
/// b of every key, window j at bit j % 64 of word j / 64; windows past the
/// keys are zero (no module, not even at the centre).
pub fn planes(keys: &[WindowKey]) -> [Plane; 64] {
    assert!(keys.len() <= BATCH, "a batch holds at most {BATCH} keys");
    let mut m = [NONE; 64];
    for (l, lane) in keys.chunks(64).enumerate() {
        for (row, k) in m.iter_mut().zip(lane) {
            row[l] = k.bits();
        }
    }
    // The transpose of each word's 64 × 64 bit matrix, in six rounds of
    // block swaps (half, quarter, … blocks), every lane at once.
    swap_blocks::<32>(&mut m, 0x0000_0000_ffff_ffff);
    swap_blocks::<16>(&mut m, 0x0000_ffff_0000_ffff);
    swap_blocks::<8>(&mut m, 0x00ff_00ff_00ff_00ff);
    swap_blocks::<4>(&mut m, 0x0f0f_0f0f_0f0f_0f0f);
    swap_blocks::<2>(&mut m, 0x3333_3333_3333_3333);
    swap_blocks::<1>(&mut m, 0x5555_5555_5555_5555);
    m
}

/// One round of the transpose: in every block of 2W rows, the high W
/// columns of the first W rows trade places with the low W columns of
/// the last W (`mask`: the low W columns of every 2W).
#[inline(always)]
fn swap_blocks<const W: usize>(m: &mut [Plane; 64], mask: u64) {
    for block in m.chunks_exact_mut(2 * W) {
        let (low, high) = block.split_at_mut(W);
        for (a, b) in low.iter_mut().zip(high) {
            for l in 0..LANES {
                let t = ((a[l] >> W) ^ b[l]) & mask;
                a[l] ^= t << W;
                b[l] ^= t;
            }
        }
    }
}

/// The robot plane of cell k (bit 2k).
#[inline(always)]
fn module(planes: &[Plane; 64], k: usize) -> Plane {
    planes[2 * k]
}

/// The mover's edge neighbours: W (k = 7), N (11), S (13), E (17).
const EDGE: [usize; 4] = [CENTRE - 5, CENTRE - 1, CENTRE + 1, CENTRE + 5];

/// The windows of `need` (a subset of the batch) whose move the guard
/// refuses: those whose edge neighbours are not all joined by modules
/// inside the window without the centre, the criterion of
/// [`crate::proves_connected`]. A flood from one edge neighbour (the first
/// of W, N, S, E that is a module) through the other modules, swept over
/// the window forwards and backwards until no window of `need` grows or
/// every one has joined its edge neighbours.
pub fn guard_fails(planes: &[Plane; 64], need: Plane) -> Plane {
    let mut others = [NONE; 25];
    for (k, cell) in others.iter_mut().enumerate() {
        if k != CENTRE {
            *cell = module(planes, k);
        }
    }
    let mut reach = [NONE; 25];
    let mut seeded = NONE;
    for &e in &EDGE {
        reach[e] = andn(others[e], seeded);
        seeded = or(seeded, others[e]);
    }
    // Bit j of `joined`: every edge neighbour of window j is reached.
    let joined = |reach: &[Plane; 25]| {
        EDGE.iter()
            .fold(ALL, |acc, &e| and(acc, or(reach[e], not(others[e]))))
    };
    loop {
        for k in 0..25 {
            reach[k] = and(spread(&reach, k), others[k]);
        }
        let mut grew = NONE;
        for k in (0..25).rev() {
            let next = and(spread(&reach, k), others[k]);
            grew = or(grew, andn(next, reach[k]));
            reach[k] = next;
        }
        let done = or(joined(&reach), not(grew));
        if !any(andn(need, done)) {
            return andn(need, joined(&reach));
        }
    }
}

/// Cell k and its neighbours inside the window, of `reach`.
#[inline(always)]
fn spread(reach: &[Plane; 25], k: usize) -> Plane {
    let (c, r) = (k / 5, k % 5);
    let mut x = reach[k];
    if r > 0 {
        x = or(x, reach[k - 1]);
    }
    if r < 4 {
        x = or(x, reach[k + 1]);
    }
    if c > 0 {
        x = or(x, reach[k - 5]);
    }
    if c < 4 {
        x = or(x, reach[k + 5]);
    }
    x
}

/// Labels by number; 9..15 never occur.
const LABELS: [Label; 16] = {
    let mut all = [Label::Stay; 16];
    let mut n = 0;
    while n < Label::ALL.len() {
        all[n] = Label::ALL[n];
        n += 1;
    }
    all
};

/// Byte m of `SPREAD[x]` is bit m of x.
const SPREAD: [u64; 256] = {
    let mut table = [0u64; 256];
    let mut x = 0;
    while x < 256 {
        let mut m = 0;
        while m < 8 {
            table[x] |= ((x as u64 >> m) & 1) << (8 * m);
            m += 1;
        }
        x += 1;
    }
    table
};

/// One label per window from the four planes of the labels' numbers
/// (`bits[j]`: bit j of each window's number), eight windows at a time:
/// a table spreads a plane's byte into eight bytes, and the four planes'
/// bytes, shifted and ORed, are the eight windows' numbers.
pub fn write_labels(bits: &[Plane; 4], out: &mut [Label]) {
    for (e, eight) in out.chunks_mut(8).enumerate() {
        let (l, shift) = (e / 8, 8 * (e % 8));
        let byte = |j: usize| SPREAD[(bits[j][l] >> shift & 0xff) as usize];
        let numbers = byte(0) | byte(1) << 1 | byte(2) << 2 | byte(3) << 3;
        for (m, o) in eight.iter_mut().enumerate() {
            *o = LABELS[(numbers >> (8 * m) & 0xf) as usize];
        }
    }
}

const _: () = assert!(KEY_BITS <= 64, "a key's bits fit the planes");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{proves_connected, Cell};

    /// Keys with modules twice as likely as empty cells or obstacles, so
    /// that floods have something to cross.
    fn keys(n: usize, seed: u64) -> std::vec::Vec<WindowKey> {
        let cells = &[Cell::Empty, Cell::Module, Cell::Obstacle, Cell::Module];
        crate::test_keys(seed, cells).take(n).collect()
    }

    #[test]
    fn planes_hold_each_keys_bits() {
        let batch = keys(BATCH - 3, 5);
        let p = planes(&batch);
        for (j, k) in batch.iter().enumerate() {
            for (b, plane) in p.iter().enumerate() {
                assert_eq!(
                    plane[j / 64] >> (j % 64) & 1,
                    k.bits() >> b & 1,
                    "key {j} bit {b}"
                );
            }
        }
        for j in batch.len()..BATCH {
            assert!(p.iter().all(|plane| plane[j / 64] >> (j % 64) & 1 == 0));
        }
    }

    #[test]
    fn the_sliced_guard_is_the_runtimes() {
        for seed in 0..40 {
            let batch = keys(BATCH, seed);
            let p = planes(&batch);
            let need: Plane = core::array::from_fn(|l| {
                0x5555_5555_5555_5555u64.rotate_left(l as u32 + seed as u32)
            });
            let fails = guard_fails(&p, need);
            for (j, &k) in batch.iter().enumerate() {
                let bit = |x: Plane| x[j / 64] >> (j % 64) & 1 != 0;
                assert_eq!(bit(fails), bit(need) && !proves_connected(k), "{k}");
            }
        }
    }

    #[test]
    fn labels_come_back_from_their_planes() {
        let mut bits = [NONE; 4];
        for j in 0..BATCH {
            let n = (j % 9) as u64;
            for (b, plane) in bits.iter_mut().enumerate() {
                plane[j / 64] |= (n >> b & 1) << (j % 64);
            }
        }
        let mut out = [Label::N; BATCH];
        write_labels(&bits, &mut out);
        for (j, &l) in out.iter().enumerate() {
            assert_eq!(l.index() as usize, j % 9);
        }
    }
}
