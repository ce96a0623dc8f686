//! Scripted task test 4 (issue 8): a low-confidence first push leads to
//! re-pushes, never more than three per contact.

mod common;

#[test]
fn low_confidence_leads_to_repushes_never_more_than_three() {
    let run = common::run_mission("low_confidence", "task-repush");
    let r = &run.report;
    assert!(!r.contacts.is_empty(), "{}: {}", r.reason, run.stderr);
    for c in &r.contacts {
        assert!(
            (1..=4).contains(&c.pushes.len()),
            "contact {}: {} pushes (1 and at most 3 re-pushes)",
            c.id,
            c.pushes.len()
        );
        // Every push is below tau_cls = 0.9: never confident, never the target.
        assert!(c.pushes.iter().all(|p| p.decision.object_confidence < 0.9));
        assert!(!c.taken_as_target, "contact {}", c.id);
    }
    // The first contact (the can, met in open space) re-pushes, each
    // re-push from a new place around the object. A re-push whose contact
    // lasted less than one window (100 frames from the contact onset,
    // where windows start) gives no vote and so no push record, but it
    // used up one of the three: here 2 records (the first push and one
    // re-push; the other two re-pushes touched the can for 0.8 s each),
    // 3 before the contact centres of 2026-12-22 (pressed cells' points
    // on the skin, each push's own side), 4 with windows from the push's
    // first frame (before 2026-12-15).
    let first = &r.contacts[0];
    assert!((2..=4).contains(&first.pushes.len()), "{:?}", first.pushes);
    let start = first.pushes[0].start_m;
    assert!(first.pushes[1..].iter().all(|p| {
        let d: f64 = (0..3).map(|k| (p.start_m[k] - start[k]).powi(2)).sum();
        d.sqrt() > 0.02
    }));
    assert_ne!(
        r.outcome,
        handsight_behaviors::mission::MissionOutcome::Retrieved
    );
}

/// A can standing on the line where the arms' regions meet: going round
/// it, a hand reaches over the split (planning `push.repush_reach_m`),
/// so it is pushed from the other arm's side too, not only from its own.
#[test]
fn a_can_on_the_arms_split_is_re_pushed_from_across_the_split() {
    let run = common::run_mission("split_repush", "task-split-repush");
    let r = &run.report;
    assert!(!r.contacts.is_empty(), "{}: {}", r.reason, run.stderr);
    // The split is y = 0 (configs/missions/planning_sim.toml: the map's
    // y from -0.4 to 0.4, split_fraction 0.5); the right arm searches
    // y < 0. A sweep keeps the hand in its region and a first push starts
    // where the sweep met the can, so a push starting 2 cm across the
    // split comes from going round.
    let across: Vec<_> = r
        .contacts
        .iter()
        .flat_map(|c| &c.pushes)
        .filter(|p| match p.hand {
            handsight_robot::Hand::Right => p.start_m[1] > 0.02,
            handsight_robot::Hand::Left => p.start_m[1] < -0.02,
        })
        .collect();
    assert!(
        !across.is_empty(),
        "no push from across the split: {:?}",
        r.contacts
            .iter()
            .map(|c| c
                .pushes
                .iter()
                .map(|p| (p.hand, p.start_m))
                .collect::<Vec<_>>())
            .collect::<Vec<_>>()
    );
}
