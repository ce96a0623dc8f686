//! Scripted task test 2 (issue 8): a target among non-targets; the
//! non-targets are marked and flown over, and the target is retrieved.

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn non_targets_are_marked_and_flown_over_and_the_target_is_retrieved() {
    let run = common::run_mission("among_non_targets", "task-among-non-targets");
    let r = &run.report;
    run.assert_outcome(MissionOutcome::Retrieved);
    let gt = r.ground_truth.as_ref().expect("ground truth");
    let truth_of = |id: u32| {
        gt.contacts
            .iter()
            .find(|(c, _)| *c == id)
            .map(|(_, n)| n.clone())
            .expect("every contact scored")
    };
    // Classified non-targets (a contact the other arm met while the
    // target was being verified may stay unpushed).
    let non_targets: Vec<_> = r
        .contacts
        .iter()
        .filter(|c| truth_of(c.id).object != "tomato_soup_can" && !c.pushes.is_empty())
        .collect();
    assert!(
        !non_targets.is_empty(),
        "the mug in the left arm's first lane is met before the target: {:?}",
        r.contacts
    );
    for c in &non_targets {
        assert!(!c.taken_as_target, "contact {} taken as the target", c.id);
        assert_eq!(c.belief.label, truth_of(c.id), "exact classifier");
    }
    let lifted = gt.lifted.as_ref().expect("an object rose");
    assert_eq!(lifted.object, "tomato_soup_can");
    // Flown over: the summary shows the collision regions of the marked objects.
    let svg = std::fs::read_to_string(run.dir.join("summary.svg")).unwrap();
    assert!(svg.contains("url(#hatch)"), "no collision region drawn");
}
