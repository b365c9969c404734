//! Minimises the problems of a JSON file (as `lrc compile --problems`
//! writes them) and prints lrc's rule count per label, for comparison with
//! `scripts/espresso_reference.py` on the same file.
//!
//! With `LRC_CUBES=1` it also prints every chosen cube (mask and value in
//! hex), so that two builds of the minimiser can be diffed for identical
//! output.
//!
//! ```sh
//! cargo run --release --example minimise_file -- problems.json [orders] [seed_all_up_to]
//! ```

use std::time::Instant;

use lrc::minimise::{cover_problem, problems_from_json, MinimiseConfig};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1]).expect("a problems file");
    let problems = problems_from_json(&text).expect("a problems file");
    let mut cfg = MinimiseConfig::default();
    if let Some(o) = args.get(2) {
        cfg = cfg.orders(o.parse().expect("orders"));
    }
    if let Some(n) = args.get(3) {
        cfg = cfg.seed_all_up_to(n.parse().expect("a size"));
    }
    for problem in problems {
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
        if std::env::var_os("LRC_CUBES").is_some() {
            for cube in &c.cubes {
                println!("  {:013x} {:013x}", cube.mask(), cube.value());
            }
        }
    }
}
