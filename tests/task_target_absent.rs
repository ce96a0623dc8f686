//! Scripted task test 3 (issue 8): an absent target gives not_found with
//! coverage of at least 99 %.

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn an_absent_target_is_not_found_after_full_coverage() {
    let run = common::run_mission("target_absent", "task-target-absent");
    let r = &run.report;
    run.assert_outcome(MissionOutcome::NotFound);
    assert_eq!(run.code, Some(1));
    assert!(r.coverage_total >= 0.99, "coverage {}", r.coverage_total);
    assert!(r
        .identified
        .as_ref()
        .is_none_or(|i| i.verification.is_some()));
    let gt = r.ground_truth.as_ref().unwrap();
    assert!(!gt.target_present);
    assert!(gt.lifted.is_none());
    assert!(r.contacts.iter().all(|c| !c.taken_as_target));
}
