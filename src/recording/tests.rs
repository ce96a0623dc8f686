//! The mission recording, written from hand-made cycles and read back, and
//! the perception re-run on it: reproduced as recorded, a tampered belief
//! reported, a calibrated recording refused.

use std::path::{Path, PathBuf};

use handsight_behaviors::mission::{
    BaselineSettings, BeliefEvent, BeliefStage, ClassName, CycleRecord, MissionOutcome,
    MissionPhase, MissionReport, MissionSpec, PerArm, RuntimeConfig, SafetyLimits, SensorBaseline,
};
use handsight_behaviors::tree::{NodeStatus, TransitionRecord};
use handsight_bridge::mcap::msgs::handsight_msgs::ClassifierBelief;
use handsight_bridge::mcap::{summarize, ObservationReader, RecordingReader};
use handsight_perception::{
    classify_push, frame_features, skin_wrenches, tactile_point_cloud, Availability, FusionRule,
    Label, LearnedClassifier, LearnedConfig, NormalisationStats, PerceptionConfig, VoteOutcome,
    WeightClass, Window, OBJECT_CLASSES,
};
use handsight_planning::{Coverage, MapSnapshot, VoxelRecord, VoxelState};
use handsight_robot::{
    Command, EePose, Hand, HandCommand, HandObservation, Observation, PerHand, SkinLayout, Twist,
};
use nalgebra::{UnitQuaternion, Vector3};

use super::belief_messages::recorded_belief;
use super::rerun_perception::{classifier_for, rerun_beliefs};
use super::{MissionRecording, RecordingMetadata};

fn temp_dir(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("handsight-recording-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn spec() -> MissionSpec {
    MissionSpec {
        name: "recording_test".into(),
        tree_path: "configs/trees/retrieval.xml".into(),
        tree_id: Some("Retrieve".into()),
        target: Label::new(3, WeightClass::Light).unwrap(),
        target_mass_kg: None,
        class_names: (0..OBJECT_CLASSES).map(|i| format!("class_{i}")).collect(),
        evidence_policy: FusionRule::MaxConfidence,
        limits: SafetyLimits::default(),
        planning: Default::default(),
        control: Default::default(),
        perception: PerceptionConfig::default(),
        runtime: RuntimeConfig::default(),
        seed: 7,
    }
}

/// Frame `i`: the left hand pushes along x, its skin reads a nearby
/// surface that comes closer; the right hand is idle.
fn observation(i: usize, layout: &SkinLayout) -> Observation {
    let s = i as f64 * 0.01;
    let pose = |y: f64| {
        EePose::new(
            Vector3::new(0.2 + 0.02 * s, y, 0.1),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.1 * s),
        )
    };
    let mut left = HandObservation::idle(pose(0.2), layout);
    left.twist = Twist::new(Vector3::new(0.02, 0.0, 0.0), Vector3::zeros());
    left.wrist_wrench.force = Vector3::new(-0.5 * s, 0.1, 9.0 + (3.0 * s).sin());
    for (k, cell) in left.skin.cells.iter_mut().enumerate() {
        let phase = 0.37 * k as f64 + 2.0 * s;
        cell.proximity_raw = 0.5 + 0.5 * phase.sin();
        cell.distance_m = (k % 3 != 0).then(|| 0.015 + 0.01 * phase.cos());
        cell.forces_n = [0.2 * (1.0 + phase.sin()), 0.1, 0.05 * k as f64 / 44.0];
        cell.valid = k != 5;
    }
    let right = HandObservation::idle(pose(-0.2), layout);
    Observation::new(s, PerHand::new(left, right))
}

fn cycle_record(i: usize, obs: Observation, config: &PerceptionConfig) -> CycleRecord {
    let hands = PerHand::new(Some(&obs.hands.left), Some(&obs.hands.right));
    let point_cloud = tactile_point_cloud(hands, &config.representation).unwrap();
    let skin = PerHand::from_fn(|h| skin_wrenches(&obs.hands[h], &config.representation).unwrap());
    let mut command = Command::hold();
    command.hands.left = HandCommand::Twist(obs.hands.left.twist);
    CycleRecord {
        cycle: i as u64,
        observation: obs,
        command,
        point_cloud,
        skin_wrenches: skin,
        transitions: if i == 0 {
            vec![TransitionRecord {
                time_ns: 0,
                uid: 1,
                path: "Retrieve/Explore".into(),
                id: "Explore".into(),
                previous: NodeStatus::Idle,
                new: NodeStatus::Running,
            }]
        } else {
            Vec::new()
        },
        beliefs: Vec::new(),
        grasps_started: Vec::new(),
        map: i.is_multiple_of(50).then(|| MapSnapshot {
            voxel_size_m: 0.02,
            origin_m: [0.0, -0.5, 0.0],
            dims: [40, 50, 20],
            voxels: vec![
                VoxelRecord {
                    index: [1, 2, 0],
                    centre_m: [0.03, -0.45, 0.01],
                    state: VoxelState::Free,
                },
                VoxelRecord {
                    index: [2, 2, 0],
                    centre_m: [0.05, -0.45, 0.01],
                    state: VoxelState::Contact,
                },
            ],
            objects: Vec::new(),
            collision_regions: Vec::new(),
            coverage_left: Coverage {
                explored: 2,
                unreachable: 0,
                total: 1000,
            },
            coverage_right: Coverage {
                explored: 0,
                unreachable: 0,
                total: 1000,
            },
        }),
        phase: MissionPhase::Classifying,
        coverage: PerHand::new(0.1, 0.0),
        pushes: 1,
    }
}

fn report(classifier: String, sim_time_s: f64) -> MissionReport {
    MissionReport {
        mission: "recording_test".into(),
        seed: 7,
        outcome: MissionOutcome::NotFound,
        reason: "every voxel explored".into(),
        target: ClassName {
            object: "class_3".into(),
            weight: "light".into(),
        },
        classifier,
        evidence_policy: "max_confidence".into(),
        identified: None,
        contacts: Vec::new(),
        coverage: PerArm::default(),
        coverage_total: 1.0,
        sim_time_s,
        wall_time_s: 0.0,
        path_length_m: PerArm::default(),
        paths_m: Vec::new(),
        peak_skin_cell_force_n: 0.0,
        peak_wrist_force_n: 0.0,
        grip_force_n: PerArm::default(),
        lift_height_m: 0.0,
        hold_time_s: 0.0,
        carried_load_n: None,
        notes: Vec::new(),
        ground_truth: None,
    }
}

/// A seeded, untrained classifier saved in `dir` (normalisation fitted on
/// the push's own windows).
fn saved_model(dir: &Path, frames: &[Observation], config: &PerceptionConfig) -> LearnedClassifier {
    let (features, mask) = push_features(frames, config);
    let windows: Vec<Window> = config
        .windowing
        .windows(&features)
        .map(|w| Window::from_frames(w, mask, Availability::all()).unwrap())
        .collect();
    let stats = NormalisationStats::fit(&windows).unwrap();
    let mut model = LearnedClassifier::new(LearnedConfig::default(), stats, 11).unwrap();
    // Trained (here: seeded) on the representation the missions use.
    model.set_representation(
        handsight_perception::PerceptionConfig::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/configs/perception.toml"
        )))
        .unwrap()
        .representation,
    );
    model.save(dir).unwrap();
    LearnedClassifier::load(dir).unwrap()
}

fn push_features(
    frames: &[Observation],
    config: &PerceptionConfig,
) -> (Vec<handsight_perception::FrameFeatures>, [bool; 88]) {
    hands_features(frames, config, &[Hand::Left])
}

fn hands_features(
    frames: &[Observation],
    config: &PerceptionConfig,
    hands: &[Hand],
) -> (Vec<handsight_perception::FrameFeatures>, [bool; 88]) {
    let mut mask = [false; 88];
    let features = frames
        .iter()
        .map(|o| {
            let active = PerHand::from_fn(|h| hands.contains(&h).then(|| &o.hands[h]));
            let (f, m) = frame_features(active, &config.representation).unwrap();
            mask = m;
            f
        })
        .collect();
    (features, mask)
}

/// The belief of `hands`' frames `range` with `classifier` (push
/// `push_index`, 0: verification), its object decision shifted by `tamper`.
fn belief(
    classifier: &mut LearnedClassifier,
    frames: &[Observation],
    range: std::ops::Range<usize>,
    hands: &[Hand],
    push_index: u32,
    tamper: usize,
) -> BeliefEvent {
    let spec = spec();
    let (features, mask) = hands_features(&frames[range.clone()], &spec.perception, hands);
    let push = classify_push(
        classifier,
        &features,
        mask,
        Availability::all(),
        &spec.perception.windowing,
        &spec.perception.contact,
    )
    .unwrap();
    let VoteOutcome::Decided(vote) = push.vote else {
        panic!("a 150-frame push has windows")
    };
    let decision = Label::new(
        (vote.object.class + tamper) % OBJECT_CLASSES,
        WeightClass::from_index(vote.weight.class).unwrap(),
    )
    .unwrap();
    BeliefEvent {
        contact_id: 1,
        push_index,
        stage: if push_index == 0 {
            BeliefStage::Verification
        } else {
            BeliefStage::SingleHand
        },
        hands: hands.to_vec(),
        start_time_s: frames[range.start].time_s,
        end_time_s: frames[range.end - 1].time_s,
        windows: push.posteriors.len(),
        posterior: push.posteriors[0].clone(),
        decision,
        object_confidence: vote.object.confidence,
        weight_confidence: vote.weight.confidence,
        combined: decision,
        combined_confidence: vote.object.confidence,
    }
}

/// Records 200 cycles: the left hand's push over frames 20..=169 is
/// classified with `classifier` and its belief recorded at cycle 170, its
/// object decision shifted by `tamper` classes; a verification of both
/// hands over frames 40..=189 is recorded at cycle 190.
fn record_mission(
    path: &Path,
    classifier: &mut LearnedClassifier,
    classifier_name: &str,
    tamper: usize,
) -> Vec<Observation> {
    record_mission_with(path, classifier, classifier_name, tamper, &mut |o| o)
}

/// As [`record_mission`], the push classified from the frames after
/// `correct` (the mission's skin baseline), the raw frames recorded.
fn record_mission_with(
    path: &Path,
    classifier: &mut LearnedClassifier,
    classifier_name: &str,
    tamper: usize,
    correct: &mut dyn FnMut(Observation) -> Observation,
) -> Vec<Observation> {
    let spec = spec();
    let layout = SkinLayout::tomm_hand();
    let frames: Vec<Observation> = (0..200).map(|i| observation(i, &layout)).collect();
    let corrected: Vec<Observation> = frames.iter().cloned().map(correct).collect();
    let single = belief(classifier, &corrected, 20..170, &[Hand::Left], 1, tamper);
    let verification = belief(classifier, &corrected, 40..190, &Hand::BOTH, 0, 0);
    let mut recording =
        MissionRecording::create(path, "name = \"recording_test\"\n", &spec).unwrap();
    for (i, obs) in frames.iter().enumerate() {
        let mut cycle = cycle_record(i, obs.clone(), &spec.perception);
        if i == 170 {
            cycle.beliefs.push(single.clone());
        }
        if i == 190 {
            cycle.beliefs.push(verification.clone());
        }
        recording.write_cycle(&cycle).unwrap();
    }
    let count = recording
        .finish(&report(classifier_name.into(), 2.0))
        .unwrap();
    // Per cycle: /tf, 4 per hand (pose, velocity, wrench, skin), 2
    // commands, 3 per hand (cloud, 2 virtual wrenches) = 17; once: 2 cell
    // frame arrays, 1 transition, 4 belief messages, 1 outcome; 3 maps.
    assert_eq!(count, 200 * 17 + 2 + 1 + 4 + 1 + 3);
    frames
}

#[test]
fn a_recorded_mission_reads_back_whole() {
    let dir = temp_dir("whole");
    let config = PerceptionConfig::default();
    let layout = SkinLayout::tomm_hand();
    let frames: Vec<Observation> = (0..200).map(|i| observation(i, &layout)).collect();
    let mut classifier = saved_model(&dir.join("model"), &frames[20..170], &config);
    let path = dir.join("recording.mcap");
    let written = record_mission(&path, &mut classifier, "learned:somewhere", 0);

    let summary = summarize(&path).unwrap();
    assert!(summary.stop.is_none());
    let count = |topic: &str| {
        summary
            .topics
            .iter()
            .find(|t| t.topic == topic)
            .map_or(0, |t| t.count)
    };
    for topic in [
        "/left/skin/cloud",
        "/right/virtual_wrench/force",
        "/tf",
        "/left/cmd_twist",
    ] {
        assert_eq!(count(topic), 200, "{topic}");
    }
    // Maps came every 0.5 s: recorded at 0 and 1 s (1 s apart at least),
    // and the last one (1.5 s) at the end.
    assert_eq!(count("/map/voxels"), 3);
    assert_eq!(count("/perception/beliefs"), 4);
    assert_eq!(count("/tree/transitions"), 1);
    let outcome = summary
        .mission_outcome
        .as_ref()
        .expect("the outcome is recorded");
    assert_eq!(outcome.result, "failed");

    let mut reader = ObservationReader::open(&path).unwrap();
    let read: Vec<Observation> = reader.by_ref().map(Result::unwrap).collect();
    assert_eq!(read.len(), written.len());
    for (back, obs) in read.iter().zip(&written) {
        assert_eq!(back.hands, obs.hands);
        assert!((back.time_s - obs.time_s).abs() <= 0.5e-9);
    }

    let mut all = RecordingReader::open(&path).unwrap();
    let beliefs: Vec<_> = all
        .by_ref()
        .filter(|m| &*m.topic == "/perception/beliefs")
        .collect();
    let object: ClassifierBelief = beliefs[0].decode().unwrap();
    let weight: ClassifierBelief = beliefs[1].decode().unwrap();
    let belief = recorded_belief(&object, &weight, beliefs[0].log_time_ns).unwrap();
    assert_eq!((belief.contact_id, belief.push_index), (1, 1));
    assert_eq!(belief.hands, vec![Hand::Left]);
    assert_eq!(belief.start_ns, 200_000_000);
    assert_eq!(belief.end_ns, 1_690_000_000);
    let metadata = RecordingMetadata::from_records(all.metadata(), "recording.mcap").unwrap();
    assert_eq!(metadata.perception, config);
    assert_eq!(metadata.class_names, spec().class_names);
    assert_eq!(metadata.classifier.as_deref(), Some("learned:somewhere"));
    let config = &all.metadata()[0].1;
    assert_eq!(config["mission_toml"], "name = \"recording_test\"\n");
    assert_eq!(
        metadata.runtime_number("rate_hz"),
        Some(RuntimeConfig::default().rate_hz)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_rerun_reproduces_recorded_beliefs_and_reports_a_tampered_one() {
    let dir = temp_dir("rerun");
    let config = PerceptionConfig::default();
    let layout = SkinLayout::tomm_hand();
    let frames: Vec<Observation> = (0..200).map(|i| observation(i, &layout)).collect();
    let model = dir.join("model");
    let mut classifier = saved_model(&model, &frames[20..170], &config);
    let name = format!("learned:{}", model.display());

    let honest = dir.join("honest.mcap");
    record_mission(&honest, &mut classifier, &name, 0);
    let tampered = dir.join("tampered.mcap");
    record_mission(&tampered, &mut classifier, &name, 1);

    for (path, expect_reproduced) in [(&honest, true), (&tampered, false)] {
        let mut probe = RecordingReader::open(path).unwrap();
        for _ in probe.by_ref() {}
        let metadata = RecordingMetadata::from_records(probe.metadata(), "test").unwrap();
        let mut loaded = classifier_for(&metadata, None, "test").unwrap();
        let mut reader = RecordingReader::open(path).unwrap();
        let report = rerun_beliefs(&mut reader, &metadata, &mut loaded, &mut |o| o).unwrap();
        assert_eq!(report.checks.len(), 2);
        assert_eq!(report.frames, 200);
        // The bimanual verification is reproduced in both files.
        let both = &report.checks[1];
        assert_eq!(both.belief.hands, Hand::BOTH.to_vec());
        assert_eq!(both.belief.stage, "verification");
        assert!(both.differences.is_empty(), "{both}");
        let check = &report.checks[0];
        assert_eq!(check.frames, 150);
        let text = check.to_string();
        if expect_reproduced {
            assert!(check.differences.is_empty(), "{text}");
            assert!(text.contains("reproduced"), "{text}");
        } else {
            assert_eq!(check.differences.len(), 1, "{text}");
            assert!(
                text.contains("object class") && text.contains("contact 1 push 1"),
                "{text}"
            );
            assert!(text.contains("t = 1.700 s"), "{text}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_calibrated_recording_cannot_be_rerun() {
    let mut config = spec();
    config.perception.classifier = handsight_perception::ClassifierKind::Calibrated;
    let metadata = RecordingMetadata {
        mission: "m".into(),
        class_names: config.class_names.clone(),
        perception: config.perception.clone(),
        runtime: toml::Table::new(),
        classifier: Some("calibrated".into()),
        mission_classifier_kind: None,
    };
    let error = classifier_for(&metadata, None, "run.mcap")
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("calibrated") && error.contains("ground truth"),
        "{error}"
    );
    let unnamed = RecordingMetadata {
        classifier: None,
        perception: PerceptionConfig::default(),
        ..metadata
    };
    let error = classifier_for(&unnamed, None, "run.mcap")
        .unwrap_err()
        .to_string();
    assert!(error.contains("--model DIR"), "{error}");
    // A crashed calibrated run (no result record) is known by its mission
    // file, even when a model is given.
    let crashed = RecordingMetadata {
        mission_classifier_kind: Some("calibrated".into()),
        ..unnamed
    };
    let error = classifier_for(&crashed, Some(Path::new("models/x")), "run.mcap")
        .unwrap_err()
        .to_string();
    assert!(error.contains("calibrated"), "{error}");
}

#[test]
fn the_rerun_applies_the_skin_baseline_the_mission_classified_with() {
    let dir = temp_dir("baseline");
    let config = PerceptionConfig::default();
    let layout = SkinLayout::tomm_hand();
    let frames: Vec<Observation> = (0..200).map(|i| observation(i, &layout)).collect();
    let model = dir.join("model");
    let mut classifier = saved_model(&model, &frames[20..170], &config);
    let name = format!("learned:{}", model.display());
    let baseline = |tau_s: f64| {
        let mut filter = SensorBaseline::new(BaselineSettings::defaults_with_tau(tau_s));
        move |obs: Observation| {
            let mut out = Observation::default();
            filter.correct(&obs, 0.01, &mut out);
            out
        }
    };
    let path = dir.join("baseline.mcap");
    record_mission_with(&path, &mut classifier, &name, 0, &mut baseline(2.0));
    let rerun = |correct: &mut dyn FnMut(Observation) -> Observation| {
        let mut probe = RecordingReader::open(&path).unwrap();
        for _ in probe.by_ref() {}
        let metadata = RecordingMetadata::from_records(probe.metadata(), "test").unwrap();
        let mut loaded = classifier_for(&metadata, None, "test").unwrap();
        let mut reader = RecordingReader::open(&path).unwrap();
        rerun_beliefs(&mut reader, &metadata, &mut loaded, correct).unwrap()
    };
    let same = rerun(&mut baseline(2.0));
    assert_eq!(same.differing(), 0, "{}", same.checks[0]);
    // Without it (or with another one) the classifier sees other forces.
    let raw = rerun(&mut |o| o);
    assert_eq!(raw.differing(), 2, "{}", raw.checks[0]);
    assert!(
        raw.checks[0].to_string().contains("confidence"),
        "{}",
        raw.checks[0]
    );
    std::fs::remove_dir_all(&dir).ok();
}
