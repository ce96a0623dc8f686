//! A verification squeeze whose palms feel the object near their edges
//! moves across and closes again before the grasp lifts it
//! (`off_centre_can`, mission 163 of the learned campaign).

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn a_can_felt_at_the_palms_edges_is_re_centred_and_lifted_without_slipping() {
    let run =
        common::run_mission_seeded("off_centre_can", "task-off-centre-can", 7815244902153512870);
    let r = &run.report;
    let about_the_can: Vec<&String> = r.notes.iter().filter(|n| n.contains("contact 4")).collect();
    // The squeeze re-centred (the palms felt the can over 1 cm off their
    // middles) and the grasp that followed held it: no slip, no revisit.
    let recentred: Vec<_> = about_the_can
        .iter()
        .filter(|n| n.contains("re-centred the grasp"))
        .collect();
    assert!(!recentred.is_empty(), "{about_the_can:#?}");
    assert!(
        !r.notes
            .iter()
            .any(|n| n.contains("lost contact while lifting")),
        "{:#?}",
        r.notes
    );
    run.assert_outcome(MissionOutcome::Retrieved);
    let gt = r.ground_truth.as_ref().expect("ground truth (simulator)");
    let lifted = gt.lifted.as_ref().expect("an object rose");
    assert_eq!(lifted.object, "tomato_soup_can");
    // The planned grasp was far off the can across the palms; each
    // re-centring is a grasp centre of its own, and the last is nearer.
    let errors: Vec<f64> = gt
        .grasp_centre_errors
        .iter()
        .filter(|e| e.contact_id == 4)
        .map(|e| e.distance_m)
        .collect();
    assert_eq!(errors.len(), 1 + recentred.len(), "{errors:?}");
    assert!(errors[0] > 0.04, "{errors:?}");
    assert!(*errors.last().unwrap() < 0.02, "{errors:?}");
}
