//! Mission outcomes on the simulated robot with the calibrated classifier
//! at perfect accuracy: a target among non-targets (they are marked and
//! flown over, the target is retrieved), and an absent target (not found,
//! with at least 99 % of the reachable voxels explored).

mod mission_common;

use handsight_behaviors::mission::{Mission, MissionOutcome};
use handsight_perception::WeightClass;
use handsight_sim::SimRobot;
use mission_common::*;

#[test]
fn a_target_among_non_targets_is_retrieved_after_they_are_marked() {
    let seed = 5;
    let config = sim_config(seed);
    let scene = scene(
        "[[object]]\nname = \"tomato_soup_can\"\nweight = \"light\"\nposition_m = [0.3, 0.15]\n\
         [[object]]\nname = \"foam_brick\"\nweight = \"light\"\nposition_m = [0.2, -0.15]\n\
         [[object]]\nname = \"mug\"\nweight = \"light\"\nposition_m = [0.15, 0.2]\n",
        &config,
    );
    let robot = SimRobot::new(config, &scene).unwrap();
    let mut mission = Mission::new(
        spec("tomato_soup_can", WeightClass::Light, seed),
        robot,
        perfect(seed),
    )
    .unwrap();
    let outcome = run_to_end(&mut mission);
    let report = mission.report(0.0);
    eprintln!(
        "{outcome:?}: {} ({:.1} s simulated, {} contacts)",
        report.reason,
        report.sim_time_s,
        report.contacts.len()
    );
    for n in mission.notes() {
        eprintln!("note: {n}");
    }
    assert_eq!(outcome, MissionOutcome::Retrieved, "{}", report.reason);
    let marked: Vec<_> = report
        .contacts
        .iter()
        .filter(|c| !c.taken_as_target)
        .map(|c| c.belief.label.object.clone())
        .collect();
    eprintln!("non-targets met: {marked:?}");
    assert!(!marked.is_empty(), "no non-target was met");
    assert!(marked.iter().all(|m| m != "tomato_soup_can"));
    let map = mission.map_snapshot();
    assert!(
        map.objects.iter().any(|o| !o.is_target),
        "no non-target marked in the map"
    );
    let truth = mission.robot().ground_truth();
    let can = truth
        .objects
        .iter()
        .find(|o| o.name == "tomato_soup_can")
        .unwrap();
    assert!(
        can.pose.translation.z > 0.13,
        "can at z = {}",
        can.pose.translation.z
    );
}

#[test]
fn an_absent_target_is_not_found_with_at_least_99_percent_coverage() {
    let seed = 6;
    let config = sim_config(seed);
    let scene = scene(
        "[[object]]\nname = \"mug\"\nweight = \"light\"\nposition_m = [0.25, -0.15]\n",
        &config,
    );
    let robot = SimRobot::new(config, &scene).unwrap();
    let mut mission = Mission::new(
        spec("tomato_soup_can", WeightClass::Light, seed),
        robot,
        perfect(seed),
    )
    .unwrap();
    let outcome = run_to_end(&mut mission);
    let report = mission.report(0.0);
    eprintln!(
        "{outcome:?}: {} ({:.1} s simulated, coverage {:.4} / {:.4}, total {:.4})",
        report.reason,
        report.sim_time_s,
        report.coverage.left,
        report.coverage.right,
        report.coverage_total
    );
    for n in mission.notes() {
        eprintln!("note: {n}");
    }
    assert_eq!(outcome, MissionOutcome::NotFound, "{}", report.reason);
    assert!(report.coverage.left >= 0.99 && report.coverage.right >= 0.99);
    assert!(report.coverage_total >= 0.99);
    // The mug is met again beside its marked side after the push moved it
    // (issue 8): recognised by its estimated centre and passed over, never
    // pushed and classified as a new contact.
    assert_eq!(report.contacts.len(), 1, "{:?}", report.contacts);
    assert!(
        mission
            .notes()
            .iter()
            .any(|n| n.contains("met contact 0 again")),
        "the mug was not met again: the scene no longer tests recognition"
    );
    assert!(report
        .contacts
        .iter()
        .all(|c| c.belief.label.object == "mug" && !c.taken_as_target));
    assert!(report.identified.is_none());
}

/// Retrieves a lone tomato soup can of `weight`; returns the mean
/// allocated grip force per hand and how high the can ended above its rest.
fn retrieve_can(weight: &str, class: WeightClass, seed: u64) -> (f64, f64) {
    let config = sim_config(seed);
    let scene = scene(
        &format!(
            "[[object]]\nname = \"tomato_soup_can\"\nweight = \"{weight}\"\nposition_m = [0.25, 0.15]\n"
        ),
        &config,
    );
    let robot = SimRobot::new(config, &scene).unwrap();
    let mut mission =
        Mission::new(spec("tomato_soup_can", class, seed), robot, perfect(seed)).unwrap();
    let outcome = run_to_end(&mut mission);
    let report = mission.report(0.0);
    for n in mission.notes() {
        eprintln!("note: {n}");
    }
    assert_eq!(
        outcome,
        MissionOutcome::Retrieved,
        "{weight}: {}",
        report.reason
    );
    let can = &mission.robot().ground_truth().objects[0];
    let grip = 0.5 * (report.grip_force_n.left + report.grip_force_n.right);
    eprintln!(
        "{weight}: grip {grip:.2} N per hand, can at z {:.3} m, held {:.2} s",
        can.pose.translation.z, report.hold_time_s
    );
    (grip, can.pose.translation.z - 0.0505)
}

#[test]
fn a_heavy_target_gets_more_grip_force_than_a_light_one_and_both_are_lifted() {
    let (light_n, light_rise) = retrieve_can("light", WeightClass::Light, 7);
    let (heavy_n, heavy_rise) = retrieve_can("heavy", WeightClass::Heavy, 7);
    assert!(
        heavy_n > 1.5 * light_n,
        "heavy {heavy_n} N vs light {light_n} N"
    );
    // Held at the top without slipping: the can rose with the hands (10 cm).
    for (w, rise) in [("light", light_rise), ("heavy", heavy_rise)] {
        assert!(rise > 0.085, "the {w} can rose only {rise} m");
    }
}
