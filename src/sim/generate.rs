//! Random obstacle courses: start worlds that no demonstration, teaching
//! round or enumeration used, for the tests and `--generated N`.
//!
//! A course is a rectangle of 2..6 × 2..6 modules standing on a ground and
//! one to four obstacles east of it, each 1..2 wide and 1..3 high, with
//! gaps of 0..4 cells; its goal is past the last obstacle, as in
//! `courses/`. Half the courses stand on the world's floor; the other half
//! have no floor and stand on a strip of obstacles instead (with nothing
//! below it), so a module that leaves the strip's top has nothing but
//! modules to hold on to. A key design decision is that a course is a pure
//! function of its index and seed (`rand_pcg`, and the scheduler's own
//! bounded draw), so a failing course is named by its seed and index and
//! made again anywhere.

use rand_core::SeedableRng;

use crate::lattice::{Pos, World};

use super::scheduler::below;
use super::starts::Start;

/// Course `index` of the set drawn from `seed`, named
/// `generated-SEED-INDEX` (with `-nofloor` when it has no floor).
pub fn generated_course(seed: u64, index: u64) -> Start {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed ^ index.wrapping_mul(0x9e37_79b9_7f4a_7c15));
    let rows = 2 + below(&mut rng, 5) as i32;
    let cols = 2 + below(&mut rng, 5) as i32;
    let floor = index.is_multiple_of(2);
    let mut obstacles = Vec::new();
    let mut x = cols + below(&mut rng, 3) as i32;
    let count = 1 + below(&mut rng, 4);
    let mut last = x;
    for _ in 0..count {
        let width = 1 + below(&mut rng, 2) as i32;
        let height = 1 + below(&mut rng, 3) as i32;
        for dx in 0..width {
            for y in 0..height {
                obstacles.push(Pos::new(x + dx, y));
            }
        }
        last = x + width - 1;
        x += width + below(&mut rng, 5) as i32;
    }
    if !floor {
        // The ground: a strip one cell deep under the robot and the course,
        // and a little beyond, with nothing under it.
        for gx in -2..=last + cols + 3 {
            obstacles.push(Pos::new(gx, -1));
        }
    }
    let modules = (0..cols).flat_map(|x| (0..rows).map(move |y| Pos::new(x, y)));
    let world = World::new(floor, modules, obstacles).expect("modules stand beside the obstacles");
    let name = format!(
        "generated-{seed}-{index}{}",
        if floor { "" } else { "-nofloor" }
    );
    // Past the last obstacle: the centre of mass starts at (cols - 1) / 2.
    let goal = (last + 1 - (cols - 1) / 2).max(super::DEFAULT_GOAL_DX as i32) as u32;
    Start {
        name,
        rect: None,
        world,
        goal_dx: goal,
    }
}

/// Courses `0..count` of the set drawn from `seed`.
pub fn generated_courses(seed: u64, count: u64) -> Vec<Start> {
    (0..count).map(|i| generated_course(seed, i)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn courses_are_reproducible_connected_and_varied() {
        let a = generated_courses(7, 40);
        assert_eq!(a, generated_courses(7, 40));
        assert_ne!(a, generated_courses(8, 40));
        for s in &a {
            assert!(s.world.is_connected(), "{}", s.name);
            assert!(!s.world.obstacles().is_empty());
            assert!(s.goal_dx >= super::super::DEFAULT_GOAL_DX);
        }
        assert!(a.iter().any(|s| !s.world.has_floor()));
        assert!(a.iter().any(|s| s.world.has_floor()));
        let sizes: std::collections::BTreeSet<usize> =
            a.iter().map(|s| s.world.modules().len()).collect();
        assert!(sizes.len() > 5, "{sizes:?}");
    }
}
