//! Scripted task test 6 (issue 8): a heavy target gets a higher allocated
//! grip force than a light one, and both are lifted without slipping.

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn a_heavy_target_gets_more_grip_and_both_are_held() {
    let light = common::run_mission("lone_target", "task-light");
    let heavy = common::run_mission("heavy_target", "task-heavy");
    for run in [&light, &heavy] {
        let r = &run.report;
        run.assert_outcome(MissionOutcome::Retrieved);
        // Held: at the lift height for the whole hold, per ground truth the
        // object rose with the hands.
        assert!(
            r.lift_height_m >= 0.08,
            "{}: lift {}",
            r.mission,
            r.lift_height_m
        );
        assert!(
            r.hold_time_s >= 2.0 - 1e-9,
            "{}: held {}",
            r.mission,
            r.hold_time_s
        );
        assert!(r.ground_truth.as_ref().unwrap().lifted.is_some());
    }
    let grip = |r: &handsight_behaviors::mission::MissionReport| {
        r.grip_force_n.left + r.grip_force_n.right
    };
    assert!(
        grip(&heavy.report) > grip(&light.report),
        "heavy {} N, light {} N",
        grip(&heavy.report),
        grip(&light.report)
    );
}
