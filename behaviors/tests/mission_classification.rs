//! The classification flow with the calibrated classifier: a low-confidence
//! push leads to re-pushes, never more than three per contact (and the
//! fused evidence policy becomes confident sooner; the end-of-search
//! revisit verifies the unsure target the paper's rule leaves); a confident
//! single-hand error is caught by the bimanual verification.

mod mission_common;

use handsight_behaviors::mission::{Mission, MissionClassifier, MissionOutcome};
use handsight_perception::{CalibratedClassifier, CalibratedConfig, FusionRule, WeightClass};
use handsight_sim::SimRobot;
use mission_common::*;

const LONE_CAN: &str =
    "[[object]]\nname = \"tomato_soup_can\"\nweight = \"light\"\nposition_m = [0.25, 0.15]\n";

/// Right every time, but only 0.6-0.8 confident: below tau_cls = 0.9;
/// verification right at a confidence drawn from `verification`.
fn unsure(seed: u64, verification: [f64; 2]) -> MissionClassifier<SimRobot> {
    MissionClassifier::Calibrated {
        single_hand: calibrated(1.0, [0.6, 0.8], seed),
        verification: calibrated(1.0, verification, seed + 1),
        truth: Box::new(SimTruth),
    }
}

fn run(policy: FusionRule, seed: u64) -> Mission<SimRobot> {
    run_with_revisits(policy, seed, 0)
}

/// `max_revisits` 0 is paper 003's flow, which ends `not_found` once the
/// search is over.
fn run_with_revisits(policy: FusionRule, seed: u64, max_revisits: u32) -> Mission<SimRobot> {
    run_verified(policy, seed, max_revisits, [0.95, 1.0])
}

/// The lone can, its pushes unsure, its verifications `verification`
/// confident.
fn run_verified(
    policy: FusionRule,
    seed: u64,
    max_revisits: u32,
    verification: [f64; 2],
) -> Mission<SimRobot> {
    let config = sim_config(seed);
    let scene = scene(LONE_CAN, &config);
    let robot = SimRobot::new(config, &scene).unwrap();
    let mut spec = spec("tomato_soup_can", WeightClass::Light, seed);
    spec.evidence_policy = policy;
    spec.limits.time_limit_s = 200.0;
    spec.runtime.max_revisits = max_revisits;
    let mut m = Mission::new(spec, robot, unsure(seed, verification)).unwrap();
    run_to_end(&mut m);
    m
}

#[test]
fn low_confidence_pushes_lead_to_re_pushes_never_more_than_three_per_contact() {
    let m = run(FusionRule::MaxConfidence, 41);
    let report = m.report(0.0);
    let pushes: Vec<usize> = report.contacts.iter().map(|c| c.pushes.len()).collect();
    eprintln!(
        "max_confidence: {:?}: {}; pushes per contact {pushes:?}",
        report.outcome, report.reason
    );
    assert!(!pushes.is_empty());
    assert!(pushes.iter().all(|&p| (1..=4).contains(&p)), "{pushes:?}");
    assert!(pushes.iter().any(|&p| p > 1), "no re-push: {pushes:?}");
    // The paper's rule never reaches 0.9 from pushes at most 0.8 confident:
    // nothing is taken for the target.
    assert!(report.contacts.iter().all(|c| !c.taken_as_target));
    assert_ne!(report.outcome, MissionOutcome::Retrieved);
    // Each push recorded the normal and the points of the skin that
    // touched the can (the last felt while in contact: a push ends backed
    // off the object), and the contact's centre estimate lies on the can.
    let touched: Vec<bool> = {
        let w = m.world().lock();
        w.contacts
            .iter()
            .flat_map(|c| c.pushes.iter().map(|p| p.surface_normal.is_some()))
            .collect()
    };
    assert!(touched.iter().all(|&t| t), "{touched:?}");
    let can = m.robot().ground_truth().objects[0].pose.translation.vector;
    let centre = report.contacts[0].centre_m;
    let off_m = (centre[0] - can.x).hypot(centre[1] - can.y);
    eprintln!("centre {centre:?}, can at {can:?}: {off_m:.4} m off");
    assert!(off_m < 0.02, "{off_m}");
}

#[test]
fn the_end_of_search_revisit_verifies_an_unsure_target_and_retrieves_it() {
    // The same unsure pushes: the paper's rule never takes the can, but
    // its evidence gives the target the most probability, so once the
    // search is over the revisit verifies it with both hands.
    let m = run_with_revisits(FusionRule::MaxConfidence, 41, 2);
    let report = m.report(0.0);
    eprintln!("revisit: {:?}: {}", report.outcome, report.reason);
    for n in m.notes() {
        eprintln!("note: {n}");
    }
    assert_eq!(
        report.outcome,
        MissionOutcome::Retrieved,
        "{}",
        report.reason
    );
    assert!(m.notes().iter().any(|n| n.contains("revisiting contact")));
    let id = report.identified.as_ref().unwrap();
    assert!(id.verification.is_some());
    assert!(report.contacts.iter().all(|c| c.pushes.len() <= 4));
}

#[test]
fn a_revisited_target_the_verification_doubted_is_revisited_once_more_and_no_more() {
    // Verification names the can, but below its 0.8 threshold every time:
    // the revisit takes the can up a second time (a verification left),
    // never a third, and the mission ends not found.
    let m = run_verified(FusionRule::MaxConfidence, 41, 3, [0.6, 0.75]);
    let report = m.report(0.0);
    let revisits: Vec<String> = m
        .notes()
        .into_iter()
        .filter(|n| n.contains("revisiting contact"))
        .collect();
    eprintln!("{:?}: {}; {revisits:#?}", report.outcome, report.reason);
    assert_eq!(
        report.outcome,
        MissionOutcome::NotFound,
        "{}",
        report.reason
    );
    let w = m.world().lock();
    let can = w
        .contacts
        .iter()
        .max_by_key(|c| c.verification_attempts)
        .unwrap();
    assert_eq!(can.revisits, 2, "{revisits:#?}");
    assert_eq!(can.verification_attempts, 2);
    assert!(
        revisits.iter().any(|n| n.contains("again")),
        "{revisits:#?}"
    );
}

#[test]
fn the_fused_policy_becomes_confident_from_unsure_pushes_and_retrieves() {
    let m = run(FusionRule::Fused, 42);
    let report = m.report(0.0);
    let pushes: Vec<usize> = report.contacts.iter().map(|c| c.pushes.len()).collect();
    eprintln!(
        "fused: {:?}: {}; pushes per contact {pushes:?}",
        report.outcome, report.reason
    );
    assert_eq!(
        report.outcome,
        MissionOutcome::Retrieved,
        "{}",
        report.reason
    );
    assert!(pushes.iter().all(|&p| p <= 4), "{pushes:?}");
    let id = report.identified.as_ref().unwrap();
    assert!(id.single_hand.object_confidence >= 0.9);
}

#[test]
fn verification_catches_a_confident_single_hand_error() {
    let seed = 43;
    let config = sim_config(seed);
    // A master chef can; the single hand takes it for its look-alike, the
    // target tomato soup can (right weight), 95-100 % sure.
    let scene = scene(
        "[[object]]\nname = \"master_chef_can\"\nweight = \"light\"\nposition_m = [0.25, 0.15]\n",
        &config,
    );
    let robot = SimRobot::new(config, &scene).unwrap();
    let wrong = CalibratedClassifier::new(
        CalibratedConfig {
            object_accuracy: 0.0,
            weight_accuracy: 1.0,
            joint_accuracy: 0.0,
            lookalike_pairs: vec![[class_of("tomato_soup_can"), class_of("master_chef_can")]],
            lookalike_share: 1.0,
            confidence_right: [0.95, 1.0],
            confidence_wrong: [0.95, 1.0],
        },
        seed,
    )
    .unwrap();
    let classifier = MissionClassifier::Calibrated {
        single_hand: wrong,
        verification: calibrated(1.0, [0.95, 1.0], seed + 1),
        truth: Box::new(SimTruth),
    };
    let mut spec = spec("tomato_soup_can", WeightClass::Light, seed);
    spec.limits.time_limit_s = 200.0;
    let mut m = Mission::new(spec, robot, classifier).unwrap();
    let outcome = run_to_end(&mut m);
    let report = m.report(0.0);
    eprintln!("{outcome:?}: {}", report.reason);
    let c = &report.contacts[0];
    assert!(c.taken_as_target, "{c:?}");
    assert_eq!(c.belief.label.object, "tomato_soup_can");
    let v = c.verification.as_ref().expect("verified");
    assert_eq!(v.label.object, "master_chef_can");
    assert_eq!(outcome, MissionOutcome::NotFound, "{}", report.reason);
    let can = &m.robot().ground_truth().objects[0];
    assert!(can.pose.translation.z < 0.1, "the wrong can was lifted");
}
