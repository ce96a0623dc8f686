//! A sweep that meets an object with the bare strip at the edge of the
//! hand's back (no cell touches it, four see it 1 cm away) stops for it
//! (`runtime.near_proximity_raw`) and the target is retrieved; with the
//! rule off, the same sweep shoves it off the searched map unfelt.

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn an_object_the_hand_pushes_where_no_cell_is_is_met_not_shoved_off_the_map() {
    let run = common::run_mission("shoved_target", "task-shoved-target");
    let r = &run.report;
    run.assert_outcome(MissionOutcome::Retrieved);
    assert!(
        r.notes.iter().any(|n| n.contains("met as an object")),
        "{:#?}",
        r.notes
    );
    let gt = r.ground_truth.as_ref().expect("ground truth (simulator)");
    let lifted = gt.lifted.as_ref().expect("an object rose");
    assert_eq!(lifted.object, "tomato_soup_can");

    let off = common::run_mission("shoved_target_unwatched", "task-shoved-target-off");
    let r = &off.report;
    assert_eq!(r.outcome, MissionOutcome::NotFound, "{}", r.reason);
    let gt = r.ground_truth.as_ref().expect("ground truth (simulator)");
    assert!(
        gt.contacts
            .iter()
            .all(|(_, l)| l.object != "tomato_soup_can"),
        "the can was met: {:?}",
        gt.contacts
    );
    assert!(
        !r.notes.iter().any(|n| n.contains("met as an object")),
        "{:#?}",
        r.notes
    );
}
