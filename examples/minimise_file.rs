//! Minimises the problems of a JSON file (as `lrc compile --problems`
//! writes them) and prints lrc's rule count per label, for comparison with
//! `scripts/espresso_reference.py` on the same file.
//!
//! ```sh
//! cargo run --release --example minimise_file -- problems.json [orders] [seed_all_up_to]
//! ```

use std::time::Instant;

use lrc::minimise::{cover_problem, MinimiseConfig, Problem};
use lrc::runtime::WindowKey;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1]).expect("a problems file");
    let doc: serde_json::Value = serde_json::from_str(&text).expect("json");
    let mut cfg = MinimiseConfig::default();
    if let Some(o) = args.get(2) {
        cfg = cfg.orders(o.parse().expect("orders"));
    }
    if let Some(n) = args.get(3) {
        cfg = cfg.seed_all_up_to(n.parse().expect("a size"));
    }
    let keys = |v: &serde_json::Value| -> Vec<WindowKey> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|k| WindowKey::from_bits(k.as_u64().unwrap()).unwrap())
            .collect()
    };
    for p in doc["problems"].as_array().unwrap() {
        let problem = Problem {
            label: p["label"].as_str().unwrap().parse().unwrap(),
            on: keys(&p["on"]),
            off: keys(&p["off"]),
        };
        let t = Instant::now();
        let c = cover_problem(&problem, &cfg);
        println!(
            "{} on {} off {}: {} rules, {} cells, {} candidates, exact {}, {:?}",
            problem.label,
            problem.on.len(),
            problem.off.len(),
            c.cubes.len(),
            c.cubes.iter().map(|c| c.cells()).sum::<u32>(),
            c.candidates,
            c.exact,
            t.elapsed()
        );
    }
}
