//! A candidate that no bimanual grasp fits beside its neighbours is pushed
//! by one hand to where one does, then verified again (`hemmed_can`,
//! mission 139 of the learned campaign).

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn a_can_hemmed_in_by_boxes_is_pushed_clear_and_retrieved() {
    let run = common::run_mission_seeded("hemmed_can", "task-hemmed-can", 12821277103587214202);
    let r = &run.report;
    // (The squeeze's re-centring before the grasp moves the hands, not
    // the can.)
    let about_the_can: Vec<&String> = r
        .notes
        .iter()
        .filter(|n| n.contains("contact 6") && !n.contains("re-centred the grasp"))
        .collect();
    let at = |text: &str| {
        about_the_can
            .iter()
            .position(|n| n.contains(text))
            .unwrap_or_else(|| panic!("no {text:?}: {:#?}", r.notes))
    };
    // No grasp fitted; the right hand pushed the can along the boxes; the
    // verification that followed named it, and it was grasped, lifted and
    // held, with no other move of the can between.
    let infeasible = at("verification of contact 6: no feasible grasp");
    let pushed = at("singulation of contact 6: the right hand pushes it");
    let grasped = at("grasp of contact 6: the wrists carry");
    assert_eq!(
        (pushed, grasped),
        (infeasible + 1, infeasible + 2),
        "{about_the_can:#?}"
    );
    run.assert_outcome(MissionOutcome::Retrieved);
    // The push (toward -x) was classified like any other.
    let can = r.contacts.iter().find(|c| c.id == 6).expect("contact 6");
    let last = can.pushes.last().expect("pushes");
    assert!(last.normal[0] > 0.9, "{:#?}", can.pushes);
    let gt = r.ground_truth.as_ref().expect("ground truth (simulator)");
    let lifted = gt.lifted.as_ref().expect("an object rose");
    assert_eq!(lifted.object, "tomato_soup_can");
}
