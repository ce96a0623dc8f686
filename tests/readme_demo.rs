//! The README's main command, `handsight run configs/missions/retrieve_demo.toml`:
//! the committed model finds the light tomato soup can among the demo
//! scene's six other objects by touch, verifies it with both hands and
//! lifts it.

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn the_readme_demo_retrieves_the_light_can() {
    let run = common::run_mission_file("configs/missions/retrieve_demo.toml", "readme-demo");
    let r = &run.report;
    run.assert_outcome(MissionOutcome::Retrieved);
    assert_eq!(run.code, Some(0));
    let gt = r.ground_truth.as_ref().expect("ground truth (simulator)");
    let lifted = gt.lifted.as_ref().expect("an object rose");
    assert_eq!(
        (lifted.object.as_str(), lifted.weight.as_str()),
        ("tomato_soup_can", "light")
    );
    assert!(r.lift_height_m >= 0.08, "lift {} m", r.lift_height_m);
    assert!(r.hold_time_s >= 2.0 - 1e-9, "held {} s", r.hold_time_s);
}
