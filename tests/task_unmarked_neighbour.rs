//! A verification grasp whose hand comes down on an object no sweep has
//! marked is planned again around what the hand touched (issue 8: the
//! verification grasp of a target among objects). The wood block stands
//! 13 cm from the can, on the side the left arm's sweep has not reached
//! when it identifies the can; the exact calibrated classifier leaves only
//! the geometry to test.

mod common;

use handsight_behaviors::mission::MissionOutcome;

fn notes_with(notes: &[String], text: &str) -> usize {
    notes.iter().filter(|n| n.contains(text)).count()
}

#[test]
fn a_hand_that_comes_down_on_an_unmarked_object_has_the_grasp_planned_around_it() {
    let run = common::run_mission("unmarked_neighbour", "task-unmarked-neighbour");
    let r = &run.report;
    run.assert_outcome(MissionOutcome::Retrieved);
    let touched = notes_with(&r.notes, "touched something");
    let replanned = notes_with(&r.notes, "re-planning the grasp around what the");
    assert_eq!((touched, replanned), (1, 1), "notes: {:#?}", r.notes);
    // Retrieved on that verification: the block was never met as a
    // contact, and the can was taken up only once.
    assert_eq!(r.contacts.len(), 1, "contacts: {:#?}", r.contacts);
    assert_eq!(notes_with(&r.notes, "taken up again"), 0, "{:#?}", r.notes);
    let c = &r.contacts[0];
    assert_eq!(c.grasp_centres_m.len(), 2, "one grasp, then the re-plan");
    let gt = r.ground_truth.as_ref().expect("ground truth (simulator)");
    let lifted = gt.lifted.as_ref().expect("an object rose");
    assert_eq!(lifted.object, "tomato_soup_can");
    assert!(r.hold_time_s >= 2.0 - 1e-9, "held {} s", r.hold_time_s);
}

#[test]
fn without_the_re_plan_the_touch_ends_the_verification_and_the_can_waits_for_a_sweep() {
    // `runtime.max_grasp_replans = 0`: the touch ends the verification, the
    // can stays undecided until a sweep meets it again, after meeting the
    // block.
    let run = common::run_mission(
        "unmarked_neighbour_no_replan",
        "task-unmarked-neighbour-no-replan",
    );
    let r = &run.report;
    assert_eq!(
        notes_with(&r.notes, "re-planning the grasp"),
        0,
        "{:#?}",
        r.notes
    );
    assert!(
        r.notes.first().is_some_and(
            |n| n.contains("verification of contact 0") && n.contains("touched something")
        ),
        "{:#?}",
        r.notes
    );
    assert!(
        notes_with(&r.notes, "met undecided contact 0 again") >= 1,
        "{:#?}",
        r.notes
    );
    // The sweep went on to meet the block before the can was verified again.
    assert!(r.contacts.len() >= 2, "contacts: {:#?}", r.contacts);
}
