//! Scripted task test 5 (issue 8): the calibrated classifier errs on the
//! single-hand stage (a look-alike taken for the target) and is exact
//! bimanually; verification catches the error and nothing is lifted.

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn verification_catches_a_single_hand_error() {
    let run = common::run_mission("verification_catches", "task-verification");
    let r = &run.report;
    assert_ne!(r.outcome, MissionOutcome::Retrieved, "{}", r.reason);
    assert_ne!(r.outcome, MissionOutcome::WrongObject, "{}", r.reason);
    // The decoy is taken for the target, maybe more than once: a
    // verification that ends before classifying (a hand touched something
    // on its way, the palms closed on nothing) leaves it undecided, and a
    // sweep meeting it again takes it up as a new contact. The one
    // verification classified is the one to check.
    let decoy = r
        .contacts
        .iter()
        .find(|c| c.taken_as_target && c.verification.is_some())
        .unwrap_or_else(|| panic!("the decoy taken for the target verified: {:?}", r.contacts));
    assert_eq!(decoy.belief.label.object, "tomato_soup_can");
    let v = decoy.verification.as_ref().expect("verified");
    assert_eq!(v.label.object, "master_chef_can");
    let gt = r.ground_truth.as_ref().unwrap();
    assert!(gt.lifted.is_none(), "lifted {:?}", gt.lifted);
    let truth = gt
        .contacts
        .iter()
        .find(|(id, _)| *id == decoy.id)
        .map(|(_, t)| t)
        .expect("the decoy contact scored");
    assert_eq!(truth.object, "master_chef_can");
    assert_ne!(decoy.belief.label.object, truth.object, "single hand erred");
    assert_eq!(v.label, *truth, "verification right");
}
