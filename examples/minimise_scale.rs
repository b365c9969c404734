//! Times the minimiser on many windows: every window of random connected
//! blobs, labelled by a toy eastward controller.
//!
//! With a second argument it also writes the per-label problems there (as
//! `lrc compile --problems` does), for `examples/minimise_file.rs` or
//! `scripts/espresso_reference.py`.
//!
//! ```sh
//! cargo run --release --example minimise_scale -- 20000 [problems.json]
//! ```

use std::collections::{BTreeMap, BTreeSet};
use std::time::Instant;

use lrc::lattice::{check_local, Cell, Label, Pos, WindowKey, World};
use lrc::minimise::{minimise, problems_json, MinimiseConfig};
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
    let want: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_000);
    let mut rng = Pcg64::seed_from_u64(1);
    let mut map = BTreeMap::new();
    while map.len() < want {
        // Grow a blob on the floor by adding random edge neighbours.
        let n = 4 + (rng.next_u64() % 30) as usize;
        let mut cells = BTreeSet::from([Pos::new(0, 0)]);
        while cells.len() < n {
            let v: Vec<Pos> = cells.iter().copied().collect();
            let p = v[(rng.next_u64() % v.len() as u64) as usize];
            let q = p.edge_neighbours()[(rng.next_u64() % 4) as usize];
            if q.y >= 0 {
                cells.insert(q);
            }
        }
        let w = World::new(true, cells, []).unwrap();
        for &p in w.modules() {
            let k = w.window(p);
            map.insert(k, toy(k));
        }
    }
    if let Some(path) = std::env::args().nth(2) {
        let json = problems_json(&map, &format!("minimise_scale {want}"));
        std::fs::write(&path, json).expect("the problems file is written");
    }
    let t = Instant::now();
    let m = minimise(&map, &MinimiseConfig::default());
    eprintln!(
        "{} windows: {} rules, {} cells, {:?}",
        map.len(),
        m.rules.len(),
        m.constrained_cells(),
        t.elapsed()
    );
    for l in &m.labels {
        eprintln!(
            "  {}: on {} off {} -> {} cubes, {} candidates, exact {}",
            l.label,
            l.on,
            l.off,
            l.cubes.len(),
            l.candidates,
            l.exact
        );
    }
}
