//! A lone target in open space is found by sweeping, pushed, verified,
//! grasped, lifted 10 cm and held 2 s (calibrated classifier, perfect).

mod mission_common;

use handsight_behaviors::mission::{Mission, MissionOutcome};
use handsight_perception::WeightClass;
use handsight_sim::SimRobot;
use mission_common::*;

#[test]
fn a_lone_target_in_open_space_is_retrieved() {
    let seed = 3;
    let config = sim_config(seed);
    let scene = scene(
        "[[object]]\nname = \"tomato_soup_can\"\nweight = \"light\"\nposition_m = [0.25, 0.15]\n",
        &config,
    );
    let robot = SimRobot::new(config, &scene).unwrap();
    let mut mission = Mission::new(
        spec("tomato_soup_can", WeightClass::Light, seed),
        robot,
        perfect(seed),
    )
    .unwrap();
    let outcome = run_to_end(&mut mission);
    let report = mission.report(0.0);
    eprintln!(
        "{outcome:?}: {} ({:.1} s simulated, {} contacts, lift {:.3} m held {:.2} s, grip {:.2}/{:.2} N)",
        report.reason,
        report.sim_time_s,
        report.contacts.len(),
        report.lift_height_m,
        report.hold_time_s,
        report.grip_force_n.left,
        report.grip_force_n.right
    );
    assert_eq!(outcome, MissionOutcome::Retrieved, "{}", report.reason);
    let can = &mission.robot().ground_truth().objects[0];
    assert!(
        can.pose.translation.z > 0.05 + 0.08,
        "can at z = {}",
        can.pose.translation.z
    );
}
