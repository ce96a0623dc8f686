//! A wrist tare that crept while something no cell saw pushed the hand is
//! re-seated once the free readings stay steady off it as the hand moves
//! on (`wrist_bias_crept`, mission 42 of the learned campaign): the wrist
//! no longer reads a steady pull against every sweep.

mod common;

use handsight_behaviors::mission::MissionOutcome;

#[test]
fn a_crept_wrist_bias_is_re_seated_and_no_sweep_reads_a_phantom_drag() {
    let run = common::run_mission_seeded(
        "wrist_bias_crept",
        "task-wrist-bias-crept",
        17532488217563185893,
    );
    let r = &run.report;
    assert_ne!(r.outcome, MissionOutcome::Aborted, "{}", r.reason);
    // The drag watch's notes give the mean force against the sweep; before
    // the re-seat the right wrist read 3.6 N on every lane after 45 s.
    let drags: Vec<f64> = r
        .notes
        .iter()
        .filter_map(|n| {
            let (_, rest) = n.split_once("its wrist reads ")?;
            let (force, _) = rest.split_once(" N against its steady sweep")?;
            force.parse().ok()
        })
        .collect();
    assert!(drags.iter().all(|&f| f < 2.0), "{drags:?}\n{:#?}", r.notes);
}
