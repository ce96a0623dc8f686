//! Scripted task test 8 (issue 8): a halt in the middle of a mission leaves
//! no hand moving. Through the library: the mission is built by hand and
//! interrupted as the Ctrl-C handler of `handsight run` does; the binary's
//! half (the recording stays readable) is in `tests/mission_cli.rs`.

use std::path::Path;

use handsight_behaviors::mission::{
    Mission, MissionClassifier, MissionOutcome, MissionSpec, RuntimeConfig, SafetyLimits,
    TruthSource,
};
use handsight_control::ControlConfig;
use handsight_perception::{
    CalibratedClassifier, CalibratedConfig, ClassifierKind, FusionRule, Label, PerceptionConfig,
    WeightClass, NEGATIVE_OBJECT,
};
use handsight_planning::PlanningConfig;
use handsight_robot::{Hand, HandCommand, Robot};
use handsight_sim::{Catalogue, Scene, SimConfig, SimRobot};

/// Ground truth by object centre: the object whose centre is nearest, if
/// within `radius_m` plus 10 cm (the largest half-size in the catalogue).
struct CentreTruth {
    names: Vec<String>,
}

impl TruthSource<SimRobot> for CentreTruth {
    fn label_near(&self, robot: &SimRobot, point_m: [f64; 3], radius_m: f64) -> Label {
        let truth = robot.ground_truth();
        let nearest = truth
            .objects
            .iter()
            .map(|o| {
                let c = o.pose.translation.vector;
                let d = ((c.x - point_m[0]).powi(2) + (c.y - point_m[1]).powi(2)).sqrt();
                (o, d)
            })
            .filter(|(_, d)| *d <= radius_m + 0.1)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match nearest {
            Some((o, _)) => Label {
                object: self.names.iter().position(|n| *n == o.name).unwrap(),
                weight: WeightClass::from_mass_kg(o.mass_kg),
            },
            None => Label {
                object: NEGATIVE_OBJECT,
                weight: WeightClass::None,
            },
        }
    }
}

fn exact() -> CalibratedConfig {
    CalibratedConfig {
        object_accuracy: 1.0,
        weight_accuracy: 1.0,
        joint_accuracy: 1.0,
        lookalike_pairs: vec![],
        lookalike_share: 0.0,
        confidence_right: [0.95, 1.0],
        confidence_wrong: [0.5, 0.95],
    }
}

#[test]
fn a_halt_in_the_middle_leaves_no_hand_moving() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let catalogue = Catalogue::load(&root.join("configs/objects.toml")).unwrap();
    let names: Vec<String> = catalogue.object.iter().map(|o| o.name.clone()).collect();
    let sim = SimConfig::load(&root.join("configs/sim.toml")).unwrap();
    let scene = Scene::load(
        &root.join("tests/missions/scenes/among_non_targets.toml"),
        &catalogue,
        sim.scene_area(),
    )
    .unwrap();
    let mut perception = PerceptionConfig::load(&root.join("configs/perception.toml")).unwrap();
    perception.classifier = ClassifierKind::Calibrated;
    let control_text = std::fs::read_to_string(root.join("configs/control.toml")).unwrap();
    let spec = MissionSpec {
        name: "halt".into(),
        tree_path: root.join("configs/trees/retrieve.xml"),
        tree_id: None,
        target: Label {
            object: 0,
            weight: WeightClass::Light,
        },
        target_mass_kg: None,
        class_names: names.clone(),
        evidence_policy: FusionRule::MaxConfidence,
        limits: SafetyLimits::default(),
        planning: PlanningConfig::from_file(&root.join("configs/missions/planning_sim.toml"))
            .unwrap(),
        control: ControlConfig::from_toml(&control_text).unwrap(),
        perception,
        runtime: RuntimeConfig::default(),
        seed: 3,
    };
    let robot = SimRobot::new(sim, &scene).unwrap();
    let classifier = MissionClassifier::Calibrated {
        single_hand: CalibratedClassifier::new(exact(), 1).unwrap(),
        verification: CalibratedClassifier::new(exact(), 2).unwrap(),
        truth: Box::new(CentreTruth { names }),
    };
    let mut mission = Mission::new(spec, robot, classifier).unwrap();
    // 20 s of simulated time: both arms are sweeping their lanes.
    for _ in 0..2000 {
        assert_eq!(mission.step().unwrap(), None, "ended before the halt");
    }
    let moving = Hand::BOTH
        .iter()
        .any(|&h| mission.cycle().observation.hands[h].twist.linear.norm() > 0.01);
    assert!(moving, "a hand should be moving before the halt");
    mission.interrupt("interrupted (test)");
    let mut outcome = None;
    for _ in 0..500 {
        outcome = mission.step().unwrap();
        if outcome.is_some() {
            break;
        }
    }
    assert_eq!(
        outcome,
        Some(MissionOutcome::Aborted),
        "safe stop within 5 s"
    );
    let report = mission.report(0.0);
    assert!(
        report.reason.contains("interrupted (test)"),
        "{}",
        report.reason
    );
    // The stop is commanded at once; the hands decelerate under their
    // drives. `handsight run` steps the robot on until they rest (at most
    // 2 s); so does this test.
    let cycle = mission.cycle();
    for hand in Hand::BOTH {
        match &cycle.command.hands[hand] {
            HandCommand::Hold => {}
            HandCommand::Twist(t) => assert!(t.linear.norm() == 0.0 && t.angular.norm() == 0.0),
            other => panic!("{} hand commanded {other:?} after the stop", hand.name()),
        }
    }
    let before = Hand::BOTH.map(|h| mission.robot().hand_pose(h).translation.vector);
    for _ in 0..100 {
        mission.robot_mut().step(0.01).unwrap();
    }
    // Stepping the mission on after its end changes nothing.
    assert_eq!(mission.step().unwrap(), Some(MissionOutcome::Aborted));
    let obs = mission.robot_mut().observe().unwrap();
    for (k, hand) in Hand::BOTH.into_iter().enumerate() {
        let speed = obs.hands[hand].twist.linear.norm();
        assert!(
            speed < 0.001,
            "{} hand at {speed} m/s 1 s after the stop",
            hand.name()
        );
        let drift = (mission.robot().hand_pose(hand).translation.vector - before[k]).norm();
        assert!(
            drift < 0.01,
            "{} hand moved {drift} m after the stop",
            hand.name()
        );
    }
}
