//! The simulator against the plain reference of MODEL.md in `tests/plain`:
//! random small worlds and random controllers give the same trace, line
//! for line, the same blocked count, and traces the reference replays.

use crate::plain;

use std::collections::BTreeSet;

use crate::plain::Plain;
use lrc::lattice::{Pos, World};
use lrc::runtime::{FnController, Label};
use lrc::sim::{run_episode, Scheduler, SimConfig};
use proptest::prelude::*;

fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A random world: a polyomino of up to 9 modules grown from (0, 0) inside
/// a 5 × 4 box (mostly connected, sometimes not when `scatter` is set), a
/// few obstacles, a floor or not.
fn random_world(seed: u64) -> Plain {
    let mut s = seed;
    let floor = !splitmix(&mut s).is_multiple_of(4);
    let target = 1 + (splitmix(&mut s) % 9) as usize;
    let scatter = splitmix(&mut s).is_multiple_of(8);
    let mut modules = BTreeSet::from([(0, 0)]);
    let in_box = |p: (i32, i32)| (0..5).contains(&p.0) && (0..4).contains(&p.1);
    let mut tries = 0;
    while modules.len() < target && tries < 200 {
        tries += 1;
        let p = if scatter {
            ((splitmix(&mut s) % 5) as i32, (splitmix(&mut s) % 4) as i32)
        } else {
            let all: Vec<_> = modules.iter().copied().collect();
            let base = all[(splitmix(&mut s) % all.len() as u64) as usize];
            let d = [(0, 1), (1, 0), (0, -1), (-1, 0)][(splitmix(&mut s) % 4) as usize];
            (base.0 + d.0, base.1 + d.1)
        };
        if in_box(p) {
            modules.insert(p);
        }
    }
    let mut obstacles = BTreeSet::new();
    for _ in 0..splitmix(&mut s) % 4 {
        let p = (
            (splitmix(&mut s) % 7) as i32 - 1,
            (splitmix(&mut s) % 5) as i32,
        );
        if !modules.contains(&p) {
            obstacles.insert(p);
        }
    }
    Plain {
        floor,
        modules,
        obstacles,
    }
}

/// A random controller: a label for each key from a hash of it. By the
/// salt, one of: uniform over the nine labels; biased to the east; or the
/// built-in wheel (`builtin:roll`) with one key in eight answered at random,
/// so that successes are reached too.
fn table(salt: u64) -> impl Fn(u64) -> usize + Sync + Copy {
    const EASTWARD: [usize; 8] = [3, 2, 4, 3, 2, 4, 1, 5];
    move |key| {
        let mut s = key ^ salt;
        let h = splitmix(&mut s);
        match salt % 3 {
            0 => (h % 9) as usize,
            1 if h.is_multiple_of(4) => 0,
            1 => EASTWARD[((h >> 8) % 8) as usize],
            _ if h.is_multiple_of(8) => ((h >> 8) % 9) as usize,
            _ => ROLL.with(|r| {
                r.decide(lrc::runtime::WindowKey::from_bits(key).unwrap())
                    .index() as usize
            }),
        }
    }
}

thread_local! {
    static ROLL: lrc::controllers::BoxedController =
        lrc::controllers::builtin("roll").unwrap();
}

fn to_world(p: &Plain) -> World {
    World::new(
        p.floor,
        p.modules.iter().map(|&(x, y)| Pos::new(x, y)),
        p.obstacles.iter().map(|&(x, y)| Pos::new(x, y)),
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1500))]

    #[test]
    fn every_trace_matches_the_plain_model(
        world_seed in any::<u64>(), salt in any::<u64>(), seed in any::<u64>(),
        random in any::<bool>(), max_moves in 1u64..80,
    ) {
        let start = random_world(world_seed);
        let decide = table(salt);
        let cfg = SimConfig::builder()
            .scheduler(if random { Scheduler::Random } else { Scheduler::Sequential })
            .seed(seed)
            .max_moves(max_moves)
            .record_trace(true)
            .build()
            .unwrap();
        let controller = FnController(move |k: lrc::runtime::WindowKey| {
            Label::from_index(decide(k.bits()) as u8).unwrap()
        });
        let report = run_episode(&to_world(&start), &controller, &cfg);
        let text = report.trace.as_ref().unwrap().to_jsonl();
        // The reference replays the trace and agrees with its outcome.
        let replayed = plain::replay(&text);
        prop_assert_eq!(replayed.as_deref(), Ok(report.outcome.name()), "{}", text);
        // Running the episode itself gives the same lines and counts.
        let reference = plain::episode(&start, decide, random, seed, max_moves);
        let ours: Vec<serde_json::Value> =
            text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        prop_assert_eq!(&ours, &reference.lines);
        prop_assert_eq!(report.blocked, reference.blocked);
    }
}

#[test]
fn the_reference_catches_a_forged_trace() {
    // A sanity check of the checker: an illegal move and a wrong outcome
    // are refused.
    let header = r#"{"lrc_trace":1,"floor":true,"modules":[[0,0],[1,0]],"obstacles":[]}"#;
    let jump = format!(
        "{header}\n{}\n{}\n",
        r#"{"step":1,"from":[0,0],"to":[-1,0],"dir":"W"}"#,
        r#"{"outcome":"stuck","moves":1,"rounds":1,"com_dx":-0.5}"#
    );
    assert!(plain::replay(&jump).unwrap_err().contains("local rule"));
    let lie = format!(
        "{header}\n{}\n",
        r#"{"outcome":"success","moves":0,"rounds":1,"com_dx":0.0}"#
    );
    assert!(plain::replay(&lie).is_err());
}

#[test]
fn the_random_cases_reach_every_outcome() {
    // The property above means little if its cases all end alike.
    let mut seen = std::collections::BTreeMap::new();
    for i in 0..300u64 {
        let start = random_world(i);
        let cfg = SimConfig::builder()
            .scheduler(if i % 2 == 0 {
                Scheduler::Random
            } else {
                Scheduler::Sequential
            })
            .seed(i)
            .max_moves(1 + i % 60)
            .build()
            .unwrap();
        let decide = table(i.wrapping_mul(31));
        let controller = FnController(move |k: lrc::runtime::WindowKey| {
            Label::from_index(decide(k.bits()) as u8).unwrap()
        });
        let r = run_episode(&to_world(&start), &controller, &cfg);
        *seen.entry(r.outcome.name()).or_insert(0) += 1;
    }
    eprintln!("{seen:?}");
    for outcome in ["success", "disconnected", "stuck", "timeout"] {
        assert!(
            seen.contains_key(outcome),
            "{outcome} never reached: {seen:?}"
        );
    }
}
