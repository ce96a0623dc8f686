//! Shared set-up of the mission tests: a small simulated workspace, the
//! mission spec over it, a ground-truth source for the calibrated
//! classifier, and a loop that runs a mission to its end.
#![allow(dead_code)]

use std::path::PathBuf;

use handsight_behaviors::mission::{
    Mission, MissionClassifier, MissionOutcome, MissionSpec, RuntimeConfig, SafetyLimits,
    TruthSource,
};
use handsight_control::ControlConfig;
use handsight_perception::{
    CalibratedClassifier, CalibratedConfig, FusionRule, Label, PerceptionConfig, WeightClass,
    NEGATIVE_OBJECT,
};
use handsight_planning::PlanningConfig;
use handsight_sim::{Catalogue, Scene, SimConfig, SimRobot};

pub fn configs() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs")
}

pub fn catalogue() -> Catalogue {
    Catalogue::load(&configs().join("objects.toml")).unwrap()
}

/// A 40 x 60 cm workspace (x 0..0.4 m, y -0.3..0.3 m): each arm sweeps
/// 40 x 30 cm.
pub fn sim_config(seed: u64) -> SimConfig {
    let mut c = SimConfig::with_seed(seed);
    c.world.workspace_size_m = [0.4, 0.6];
    c
}

/// A scene from `[[object]]` TOML text over the small workspace.
pub fn scene(text: &str, config: &SimConfig) -> Scene {
    Scene::parse(text, "test scene", &catalogue(), config.scene_area()).unwrap()
}

/// The class index of a catalogue name.
pub fn class_of(name: &str) -> usize {
    catalogue()
        .object
        .iter()
        .position(|o| o.name == name)
        .unwrap_or_else(|| panic!("{name} is not in the catalogue"))
}

fn weight_of(w: handsight_sim::WeightClass) -> WeightClass {
    match w.name() {
        "light" => WeightClass::Light,
        "medium" => WeightClass::Medium,
        "heavy" => WeightClass::Heavy,
        _ => WeightClass::None,
    }
}

/// Truth from the simulator: the object whose footprint is nearest the
/// point (within the radius of it), else the negative class.
pub struct SimTruth;

impl TruthSource<SimRobot> for SimTruth {
    fn label_near(&self, robot: &SimRobot, point_m: [f64; 3], radius_m: f64) -> Label {
        let truth = robot.ground_truth();
        let names = catalogue();
        let mut best: Option<(f64, Label)> = None;
        for (o, p) in truth.objects.iter().zip(robot.placements()) {
            let c = o.pose.translation.vector;
            let [x0, x1, y0, y1] = p.footprint_m();
            let half = 0.5 * ((x1 - x0).max(y1 - y0));
            let d = ((c.x - point_m[0]).powi(2) + (c.y - point_m[1]).powi(2)).sqrt() - half;
            let object = names.object.iter().position(|s| s.name == o.name);
            if let (true, Some(object)) = (d < radius_m, object) {
                let label = Label::new(object, weight_of(o.weight)).unwrap();
                if best.is_none_or(|(b, _)| d < b) {
                    best = Some((d, label));
                }
            }
        }
        let label = best
            .map(|(_, l)| l)
            .unwrap_or_else(|| Label::new(NEGATIVE_OBJECT, WeightClass::None).unwrap());
        trace_truth(point_m, label);
        label
    }
}

/// A calibrated classifier with the given object/weight accuracy (joint =
/// both right whenever possible) and confidences.
pub fn calibrated(accuracy: f64, confidence_right: [f64; 2], seed: u64) -> CalibratedClassifier {
    CalibratedClassifier::new(
        CalibratedConfig {
            object_accuracy: accuracy,
            weight_accuracy: accuracy,
            joint_accuracy: accuracy,
            confidence_right,
            ..CalibratedConfig::default()
        },
        seed,
    )
    .unwrap()
}

/// Perfect classification at both stages.
pub fn perfect(seed: u64) -> MissionClassifier<SimRobot> {
    MissionClassifier::Calibrated {
        single_hand: calibrated(1.0, [0.95, 1.0], seed),
        verification: calibrated(1.0, [0.95, 1.0], seed + 1),
        truth: Box::new(SimTruth),
    }
}

/// The mission over the small workspace, target `object` of `weight`.
pub fn spec(object: &str, weight: WeightClass, seed: u64) -> MissionSpec {
    let mut planning = PlanningConfig::default();
    planning.map.origin_m = [0.0, -0.3, 0.0];
    planning.map.extent_m = [0.4, 0.6, 0.15];
    MissionSpec {
        name: "test".into(),
        tree_path: configs().join("trees/retrieve.xml"),
        tree_id: None,
        target: Label::new(class_of(object), weight).unwrap(),
        target_mass_kg: catalogue().object[class_of(object)]
            .weights
            .iter()
            .find(|v| weight_of(v.class) == weight)
            .map(|v| v.mass_kg),
        class_names: catalogue().object.iter().map(|o| o.name.clone()).collect(),
        evidence_policy: FusionRule::MaxConfidence,
        limits: SafetyLimits {
            time_limit_s: 400.0,
            ..SafetyLimits::default()
        },
        planning,
        control: ControlConfig::default(),
        perception: PerceptionConfig::default(),
        runtime: RuntimeConfig::default(),
        seed,
    }
}

/// Steps the mission to its end; returns the outcome. With the
/// environment variable `MISSION_TRACE` set, prints task-node transitions,
/// beliefs, phase changes and the mission's notes.
pub fn run_to_end(mission: &mut Mission<SimRobot>) -> MissionOutcome {
    let trace = std::env::var_os("MISSION_TRACE").is_some();
    let mut phase = None;
    loop {
        let done = mission.step().unwrap();
        if trace {
            let r = mission.cycle();
            let t = r.observation.time_s;
            if phase != Some(r.phase) {
                eprintln!("[{t:7.2}] phase {:?}", r.phase);
                phase = Some(r.phase);
            }
            for tr in &r.transitions {
                let task = handsight_behaviors::tasks::is_task_node(&tr.id);
                if task && tr.new != handsight_behaviors::tree::NodeStatus::Idle {
                    eprintln!("[{t:7.2}] {} -> {:?}", tr.path, tr.new);
                }
            }
            if r.phase == handsight_behaviors::mission::MissionPhase::Lifting
                && r.cycle.is_multiple_of(10)
            {
                let w = mission.world().lock();
                if let Some(handsight_behaviors::mission::BimanualTask {
                    kind: handsight_behaviors::mission::BimanualKind::GraspLift(g),
                    ..
                }) = &w.bimanual
                {
                    let truth = mission.robot().ground_truth();
                    eprintln!(
                        "[{t:7.2}] lift {:.3} f {:?} truth L {:?} R {:?} z {:.3} {:.3} obj {:.3?}",
                        g.lifted_m(),
                        g.contact_force_n(),
                        truth.hand_contacts_n.left,
                        truth.hand_contacts_n.right,
                        w.observation.hands.left.pose.position_m.z,
                        w.observation.hands.right.pose.position_m.z,
                        truth.objects[0].pose.translation.vector.as_slice()
                    );
                }
            }
            for b in &r.beliefs {
                eprintln!(
                    "[{t:7.2}] belief contact {} push {} {:?}: {:?} ({:.3}, {} windows)",
                    b.contact_id, b.push_index, b.stage, b.decision, b.object_confidence, b.windows
                );
            }
        }
        if let Some(o) = done {
            if trace {
                for n in mission.notes() {
                    eprintln!("note: {n}");
                }
            }
            return o;
        }
    }
}

/// With `MISSION_TRACE` set, prints what the truth source answers.
pub fn trace_truth(point: [f64; 3], label: Label) {
    if std::env::var_os("MISSION_TRACE").is_some() {
        eprintln!("truth near {point:?}: {label:?}");
    }
}
