//! Exports per-label minimisation problems as JSON, for the Espresso
//! reference script (`scripts/espresso_reference.py`).
//!
//! The windows are those a toy eastward controller (climb NE over an east
//! neighbour, slide E along a top, roll SE and slide S down the east face)
//! meets on rectangles 2..6 × 2..6 on a floor, in rounds under the
//! sequential order and shuffled ones (seeds 1..3), with the moves checked by `lrc::lattice`. This is a
//! stand-in for the windows of a real `lrc compile`, which needs none of it.
//!
//! ```sh
//! cargo run --example minimise_problems -- tests/fixtures/minimise/toy_problems.json
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use lrc::lattice::{check_local, check_move, Cell, Label, Pos, WindowKey, World};
use lrc::minimise::problems_json;
use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64;

fn toy(key: WindowKey) -> Label {
    let cell = |dx, dy| key.at(dx, dy).unwrap_or(Cell::Empty);
    let legal = |d| check_local(cell, d).is_ok();
    if cell(0, 1) == Cell::Empty && cell(1, 0) == Cell::Module && legal(Label::NE) {
        Label::NE
    } else if cell(0, 1) == Cell::Empty && cell(0, -1) == Cell::Module && legal(Label::E) {
        Label::E
    } else if cell(0, 1) == Cell::Empty && legal(Label::SE) {
        Label::SE
    } else if cell(1, 0) == Cell::Empty && legal(Label::S) {
        Label::S
    } else {
        Label::Stay
    }
}

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "tests/fixtures/minimise/toy_problems.json".to_string());
    let mut seen: BTreeMap<WindowKey, Label> = BTreeMap::new();
    for (rows, cols, seed) in
        (2..=6).flat_map(|r| (2..=6).flat_map(move |c| (0..4).map(move |s| (r, c, s))))
    {
        {
            let mut world = World::rectangle(rows, cols);
            let mut rng = Pcg64::seed_from_u64(seed);
            'episode: for _round in 0..40 {
                let mut order: Vec<Pos> = world.modules().iter().copied().collect();
                // Seed 0 is the sequential order; the others shuffle each round.
                if seed > 0 {
                    for i in (1..order.len()).rev() {
                        order.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
                    }
                }
                let mut moved = false;
                for p in order {
                    let key = world.window(p);
                    let label = toy(key);
                    seen.insert(key, label);
                    if label == Label::Stay {
                        continue;
                    }
                    match check_move(&world, p, label) {
                        Ok(()) => {
                            world.make_move(p, label).expect("checked");
                            moved = true;
                        }
                        Err(e) if !e.is_local() => break 'episode,
                        Err(_) => {}
                    }
                }
                if !moved {
                    break;
                }
            }
        }
    }
    write(&out, "toy eastward controller", &seen);
    // A harder instance on the same windows: labels from a hash of the key
    // (half STAY, the rest NE, E or SE), a table with no structure to find.
    let scrambled: BTreeMap<WindowKey, Label> = seen
        .keys()
        .map(|&k| {
            let h = k.bits().wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 60;
            let label = [Label::NE, Label::E, Label::SE][(h % 3) as usize];
            (k, if h < 8 { Label::Stay } else { label })
        })
        .collect();
    let scrambled_out = out.replace("toy_problems", "scrambled_problems");
    write(
        &scrambled_out,
        "labels hashed from the key (half STAY)",
        &scrambled,
    );
}

fn write(out: &str, what: &str, seen: &BTreeMap<WindowKey, Label>) {
    let source = format!("examples/minimise_problems.rs: windows of a toy eastward controller on rectangles 2..6 x 2..6, sequential rounds and random ones (seeds 1..3); labels: {what}");
    let text = problems_json(seen, &source);
    lrc::io::write_atomic(Path::new(out), text.as_bytes()).expect("write the fixture");
    eprintln!("{} windows, written to {out}", seen.len());
}
