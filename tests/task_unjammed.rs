//! Two ways a campaign mission used to spend its time limit doing nothing,
//! each now a mission file beside this test (its scene and seed from the
//! campaign): both hands rising side by side toward a height past their
//! set-point limit, neither path up ending (`hands_jammed`, with the reach
//! boxes of then, 0.55 m); and a hand that read
//! blocked by nothing after its wrist baseline followed a slow push, and
//! backed off to the workspace's edge (`baseline_pushed`). Both missions
//! now end their search.

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn hands_jammed_rising_side_by_side_give_their_paths_up_and_part() {
    let run = common::run_mission("hands_jammed", "task-hands-jammed");
    let r = &run.report;
    assert_ne!(r.outcome, MissionOutcome::Aborted, "{}", r.reason);
    assert!(
        r.notes
            .iter()
            .any(|n| n.contains("path up made no progress")),
        "{:#?}",
        r.notes
    );
}

#[test]
fn a_wrist_baseline_that_no_push_moves_leaves_no_hand_pinned() {
    let run = common::run_mission_seeded(
        "baseline_pushed",
        "task-baseline-pushed",
        16916245107577181717,
    );
    let r = &run.report;
    run.assert_outcome(MissionOutcome::NotFound);
    assert!(
        r.coverage_total >= 0.99,
        "coverage {} ({})",
        r.coverage_total,
        r.reason
    );
}
