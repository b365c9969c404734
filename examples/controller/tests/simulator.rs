//! The controller as a module runs it (sense, key, decide, plan, act),
//! driven through lrc's simulator over 2..8 × 2..8 under both schedulers:
//! every episode must be the interpreted table's, move for move (the whole
//! report, trace included), for both linked tables.

mod common;

use lrc::runtime::{Cell, Controller, Label, Motion, WindowKey, SIDE};
use lrc::sim::run_episode;
use lrc_example_controller::{demos, eastward, Act, Module, Sense, Turn};

/// Sensors that read the window the simulator shows the module.
struct SimSensors(WindowKey);

impl Sense for SimSensors {
    fn sense(&mut self) -> [[Cell; SIDE]; SIDE] {
        std::array::from_fn(|r| std::array::from_fn(|c| self.0.cell(c, r)))
    }
}

/// Motors that remember the motion; the simulator then makes the move.
#[derive(Default)]
struct SimMotors(Option<Motion>);

impl Act for SimMotors {
    fn act(&mut self, motion: Motion) {
        self.0 = Some(motion);
    }
}

/// The linked table, one turn of a `Module` per decision.
struct AsModule<C>(C);

impl<C: Controller> Controller for AsModule<C> {
    fn decide(&self, key: WindowKey) -> Label {
        let mut module = Module {
            controller: &self.0,
            sensors: SimSensors(key),
            motors: SimMotors::default(),
        };
        match module.turn() {
            Turn::Acted { label, motion } => {
                assert_eq!(module.motors.0, Some(motion), "the motors got the motion");
                assert_eq!(motion.label(), label);
                label
            }
            // The simulator finds the same local rule broken and counts
            // the move as blocked.
            Turn::Blocked { label, .. } => label,
            Turn::SensorFault(e) => panic!("the simulator's window has no centre module: {e}"),
        }
    }
}

fn same_episodes(path: &str, linked: &dyn Controller) {
    let (_, interpreted) = common::interpreted(path);
    let episodes = common::episodes();
    assert_eq!(episodes.len(), 49 * (1 + common::RANDOM_SEEDS as usize));
    let mut successes = 0;
    for (start, cfg) in &episodes {
        let by_table = run_episode(&start.world, &interpreted, cfg);
        let by_module = run_episode(&start.world, linked, cfg);
        assert_eq!(
            by_module,
            by_table,
            "{path}: {} under {} seed {}",
            start.name,
            cfg.scheduler().name(),
            cfg.seed()
        );
        assert!(by_table.trace.is_some(), "traces are compared too");
        successes += usize::from(by_table.outcome.is_success());
    }
    // The matrix exercises the gait, not only stuck starts.
    assert!(successes > 0, "{path}: no episode succeeds");
}

#[test]
fn the_hand_written_gait_runs_as_interpreted() {
    same_episodes("rules/eastward.lr", &AsModule(eastward::Rules));
}

#[test]
fn the_compiled_table_runs_as_interpreted() {
    same_episodes("rules/demos.lr", &AsModule(demos::Rules));
}
