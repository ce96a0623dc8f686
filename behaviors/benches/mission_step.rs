//! One mission cycle on the simulated robot: observe, skin baselines,
//! perception, map integration, tree tick, skills, command and one 10 ms
//! physics step, during the sweep (two arms exploring, 40 x 60 cm
//! workspace, one object). Reports simulated seconds per wall second as
//! criterion's throughput (one element = one 10 ms cycle).
//!
//! `cargo bench -p handsight-behaviors --bench mission_step`

use std::path::PathBuf;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use handsight_behaviors::mission::{
    Mission, MissionClassifier, MissionSpec, RuntimeConfig, SafetyLimits, TruthSource,
};
use handsight_control::ControlConfig;
use handsight_perception::{
    CalibratedClassifier, CalibratedConfig, FusionRule, Label, PerceptionConfig, WeightClass,
};
use handsight_planning::PlanningConfig;
use handsight_sim::{Catalogue, Scene, SimConfig, SimRobot};

struct Tomato;

impl TruthSource<SimRobot> for Tomato {
    fn label_near(&self, _: &SimRobot, _: [f64; 3], _: f64) -> Label {
        Label::new(0, WeightClass::Light).unwrap()
    }
}

fn mission() -> Mission<SimRobot> {
    let configs = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs");
    let catalogue = Catalogue::load(&configs.join("objects.toml")).unwrap();
    let mut sim = SimConfig::with_seed(1);
    sim.world.workspace_size_m = [0.4, 0.6];
    let scene = Scene::parse(
        "[[object]]\nname = \"mug\"\nweight = \"light\"\nposition_m = [0.3, -0.2]\n",
        "bench",
        &catalogue,
        sim.scene_area(),
    )
    .unwrap();
    let mut planning = PlanningConfig::default();
    planning.map.origin_m = [0.0, -0.3, 0.0];
    planning.map.extent_m = [0.4, 0.6, 0.15];
    let calibrated = |seed| CalibratedClassifier::new(CalibratedConfig::default(), seed).unwrap();
    let spec = MissionSpec {
        name: "bench".into(),
        tree_path: configs.join("trees/retrieve.xml"),
        tree_id: None,
        target: Label::new(0, WeightClass::Light).unwrap(),
        target_mass_kg: None,
        class_names: catalogue.object.iter().map(|o| o.name.clone()).collect(),
        evidence_policy: FusionRule::MaxConfidence,
        limits: SafetyLimits::default(),
        planning,
        control: ControlConfig::default(),
        perception: PerceptionConfig::default(),
        runtime: RuntimeConfig::default(),
        seed: 1,
    };
    let classifier = MissionClassifier::Calibrated {
        single_hand: calibrated(1),
        verification: calibrated(2),
        truth: Box::new(Tomato),
    };
    Mission::new(spec, SimRobot::new(sim, &scene).unwrap(), classifier).unwrap()
}

fn mission_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("mission_step");
    g.throughput(Throughput::Elements(1));
    g.measurement_time(Duration::from_secs(10));
    g.bench_function("sweep_cycle_10ms", |b| {
        let mut m = mission();
        let mut cycles = 0u32;
        b.iter(|| {
            // A fresh mission every 10 simulated seconds keeps it sweeping.
            if cycles == 1000 {
                m = mission();
                cycles = 0;
            }
            cycles += 1;
            m.step().unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, mission_step);
criterion_main!(benches);
