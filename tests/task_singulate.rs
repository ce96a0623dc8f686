//! A candidate that no bimanual grasp fits beside its neighbours is pushed
//! by one hand to where one does, then verified again (`hemmed_can`,
//! mission 139 of the learned campaign).

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn a_can_hemmed_in_by_boxes_is_pushed_clear_and_retrieved() {
    let run = common::run_mission_seeded("hemmed_can", "task-hemmed-can", 12821277103587214202);
    let r = &run.report;
    let first = |text: &str| r.notes.iter().position(|n| n.contains(text));
    let infeasible = first("verification of contact 6: no feasible grasp")
        .unwrap_or_else(|| panic!("no infeasible grasp: {:#?}", r.notes));
    let pushed = first("singulation of contact 6: the right hand pushes it")
        .unwrap_or_else(|| panic!("no singulation: {:#?}", r.notes));
    assert!(infeasible < pushed, "{:#?}", r.notes);
    run.assert_outcome(MissionOutcome::Retrieved);
    // The push (along the boxes, toward -x) was classified like any
    // other, and at most `runtime.max_singulations` (1) were made of the
    // can.
    let can = r.contacts.iter().find(|c| c.id == 6).expect("contact 6");
    let last = can.pushes.last().expect("pushes");
    assert!(last.normal[0] > 0.9, "{:#?}", can.pushes);
    let singulations = r
        .notes
        .iter()
        .filter(|n| n.contains("singulation of contact 6: the"))
        .count();
    assert_eq!(singulations, 1, "{:#?}", r.notes);
    let gt = r.ground_truth.as_ref().expect("ground truth (simulator)");
    let lifted = gt.lifted.as_ref().expect("an object rose");
    assert_eq!(lifted.object, "tomato_soup_can");
}
