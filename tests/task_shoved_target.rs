//! A sweep that meets an object with the bare strip at the edge of the
//! hand's back (no cell touches it, four see it 1 cm away) stops for it
//! (`runtime.near_proximity_raw`) and the target is retrieved; with the
//! rule and the riding watch off, the same sweep shoves it off the searched
//! map unfelt. A can met by the bare corner, which one column sees 13 mm
//! away, is met by the riding watch (`runtime.riding_persist_s`: a surface
//! ahead that keeps its distance while the hand advances); with the watch
//! off it is shoved off the map too. A can 1.5 cm further out, which no
//! cell sees, is met by the drag watch (`runtime.drag_force_n`: the wrist's
//! mean force against a steady sweep), and shoved off the map without it.

mod common;

use handsight_behaviors::mission::MissionOutcome;

/// Runs `mission` (the rule on): the can is retrieved and a note says the
/// rule met it (`note` in it).
fn assert_met(mission: &str, run_name: &str, note: &str) {
    let run = common::run_mission(mission, run_name);
    let r = &run.report;
    run.assert_outcome(MissionOutcome::Retrieved);
    assert!(r.notes.iter().any(|n| n.contains(note)), "{:#?}", r.notes);
    let gt = r.ground_truth.as_ref().expect("ground truth (simulator)");
    let lifted = gt.lifted.as_ref().expect("an object rose");
    assert_eq!(lifted.object, "tomato_soup_can");
}

/// Runs `mission` (the rules off): the can is shoved off the map, never
/// met, and no note says a rule met something (`note` in none).
fn assert_shoved_off(mission: &str, run_name: &str, note: &str) {
    let off = common::run_mission(mission, run_name);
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
    assert!(!r.notes.iter().any(|n| n.contains(note)), "{:#?}", r.notes);
}

#[test]
fn an_object_the_hand_pushes_where_no_cell_is_is_met_not_shoved_off_the_map() {
    let met = "met as an object";
    assert_met("shoved_target", "task-shoved-target", met);
    assert_shoved_off("shoved_target_unwatched", "task-shoved-target-off", met);
}

#[test]
fn an_object_the_hand_s_bare_corner_pushes_is_met_by_the_riding_watch() {
    let rides = "keep its distance";
    assert_met("corner_shoved", "task-corner-shoved", rides);
    assert_shoved_off("corner_shoved_unwatched", "task-corner-shoved-off", rides);
}

#[test]
fn an_object_the_hand_s_blind_corner_drags_is_met_by_the_drag_watch() {
    let drags = "against its steady sweep";
    assert_met("corner_dragged", "task-corner-dragged", drags);
    assert_shoved_off("corner_dragged_unwatched", "task-corner-dragged-off", drags);
}
