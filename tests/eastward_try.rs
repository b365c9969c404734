//! THROWAWAY until `lrc::sim` lands on main: a minimal episode loop (the
//! sequential scheduler of MODEL.md on `lrc::lattice`) to prove
//! `rules/eastward.lr` in the suite. `docs/sim-wiring.patch` replaces this
//! file with `tests/rules_sim.rs`, which goes through `lrc eval`.

use lrc::lattice::{check_move, Illegal, Label, Pos, World};
use lrc::runtime::Controller;

#[derive(Debug, PartialEq)]
enum Outcome {
    Success,
    Stuck,
    Disconnected,
    Timeout,
}

/// One sequential episode: rounds in x-then-y order of the round's start,
/// success at a centre-of-mass advance of 5, the default move budget.
fn sequential_episode(c: &dyn Controller, mut w: World) -> Outcome {
    let x0 = w.centre_of_mass_x();
    let budget = (100 * w.modules().len()).max(1000);
    let mut moves = 0;
    loop {
        let order: Vec<Pos> = w.modules().iter().copied().collect();
        let mut moved = false;
        for p in order {
            let l = c.decide(w.window(p));
            if l == Label::Stay {
                continue;
            }
            match check_move(&w, p, l) {
                Ok(()) => {
                    w.make_move(p, l).expect("checked");
                    moved = true;
                    moves += 1;
                    if w.centre_of_mass_x() - x0 >= 5.0 {
                        return Outcome::Success;
                    }
                    if moves >= budget {
                        return Outcome::Timeout;
                    }
                }
                Err(Illegal::Disconnects) => return Outcome::Disconnected,
                Err(_) => {}
            }
        }
        if !moved {
            return Outcome::Stuck;
        }
    }
}

#[test]
fn eastward_succeeds_on_every_rectangle_2_to_6_under_the_sequential_scheduler() {
    let src = lrc::io::read_source(std::path::Path::new("rules/eastward.lr")).unwrap();
    let controller = lrc::rules::parse(&src).unwrap().controller();
    let mut failures = Vec::new();
    for rows in 2..=6 {
        for cols in 2..=6 {
            let o = sequential_episode(&controller, World::rectangle(rows, cols));
            if o != Outcome::Success {
                failures.push(format!("{rows}x{cols}: {o:?}"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}
