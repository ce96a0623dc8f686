//! Scripted task test 1 (issue 8): a lone target in open space is retrieved.

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn a_lone_target_in_open_space_is_retrieved() {
    let run = common::run_mission("lone_target", "task-lone-target");
    let r = &run.report;
    run.assert_outcome(MissionOutcome::Retrieved);
    assert_eq!(run.code, Some(0));
    let id = r.identified.as_ref().expect("an identified target");
    assert_eq!(id.single_hand.label.object, "tomato_soup_can");
    assert_eq!(id.single_hand.label.weight, "light");
    let v = id.verification.as_ref().expect("verification ran");
    assert_eq!(v.label.object, "tomato_soup_can");
    let gt = r.ground_truth.as_ref().expect("ground truth (simulator)");
    assert!(gt.target_present);
    let lifted = gt.lifted.as_ref().expect("an object rose");
    assert_eq!(
        (lifted.object.as_str(), lifted.weight.as_str()),
        ("tomato_soup_can", "light")
    );
    assert_eq!(gt.single_hand_correct, Some([true, true]));
    assert_eq!(gt.verification_correct, Some([true, true]));
    assert!(r.lift_height_m >= 0.08, "lift {} m", r.lift_height_m);
    assert!(r.hold_time_s >= 2.0 - 1e-9, "held {} s", r.hold_time_s);
    // The wrists took up the light can's weight (70 g in the catalogue:
    // 0.687 N) within 10 %.
    let load = r.carried_load_n.expect("a finished hold measures its load");
    assert!((load - 0.07 * 9.81).abs() < 0.07, "carried {load} N");
    assert!(r.sim_time_s > 0.0 && r.sim_time_s < 900.0);
}
