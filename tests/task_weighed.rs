//! A lifted target is weighed against the wrists' free reading, which a
//! hand pressing on something for part of the approach must not move
//! (`weighed_can`, mission 47 of the learned campaign).

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn a_light_stretch_of_the_free_reading_does_not_weigh_the_can_out() {
    let run = common::run_mission("weighed_can", "task-weighed-can");
    let r = &run.report;
    run.assert_outcome(MissionOutcome::Retrieved);
    // The light can weighs 0.687 N; its window is 0.48 to 0.89 N.
    let load = r.carried_load_n.expect("a lift weighs what it carries");
    assert!((0.48..=0.89).contains(&load), "carried {load} N");
}
