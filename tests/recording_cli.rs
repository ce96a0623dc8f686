//! A mission's `recording.mcap` through the binary: one seed gives one
//! recording, message for message; and `replay --rerun-perception`
//! reproduces the beliefs of a learned-classifier mission (seeded weights)
//! and exits non-zero when the frames are not classified as the mission
//! classified them (another skin baseline).

mod common;

use std::path::Path;

use common::{handsight, out_dir};
use handsight_bridge::mcap::topics::MISSION_CONFIG_METADATA;
use handsight_bridge::mcap::RecordingReader;
use handsight_perception::{
    frame_features, Availability, LearnedClassifier, LearnedConfig, NormalisationStats,
    RepresentationConfig, Window, WindowingConfig,
};
use handsight_robot::{EePose, HandObservation, PerHand, SkinLayout};
use nalgebra::{UnitQuaternion, Vector3};

/// Every message of a recording (topic, log time, bytes) and its mission
/// configuration record.
fn messages(path: &Path) -> (Vec<(String, u64, Vec<u8>)>, String) {
    let mut reader = RecordingReader::open(path).unwrap();
    let all = reader
        .by_ref()
        .map(|m| (m.topic.to_string(), m.log_time_ns, m.data))
        .collect();
    assert!(reader.stop().is_none(), "{:?}", reader.stop());
    let config = reader
        .metadata()
        .iter()
        .find(|(name, _)| name == MISSION_CONFIG_METADATA)
        .map(|(_, entries)| format!("{entries:?}"))
        .expect("the mission configuration is recorded");
    (all, config)
}

#[test]
fn one_seed_gives_one_recording() {
    let mut runs = Vec::new();
    for k in 0..2 {
        let dir = out_dir(&format!("recording-determinism-{k}"));
        let out = handsight(&[
            "run",
            "tests/missions/lone_target.toml",
            "--out",
            dir.to_str().unwrap(),
            "--interrupt-at-s",
            "8",
        ]);
        assert!(
            dir.join("recording.mcap").is_file(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        runs.push(messages(&dir.join("recording.mcap")));
        std::fs::remove_dir_all(&dir).ok();
    }
    let (a, config_a) = &runs[0];
    let (b, config_b) = &runs[1];
    assert!(a.len() > 800 * 17, "{} messages", a.len());
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x, y, "first difference on {} at {} ns", x.0, x.1);
    }
    assert_eq!(config_a, config_b);
}

/// A seeded, untrained model in `dir`, normalised on made-up skin frames.
fn seeded_model(dir: &Path) {
    let layout = SkinLayout::tomm_hand();
    let representation = RepresentationConfig::default();
    let frames: Vec<_> = (0..140)
        .map(|i| {
            let s = i as f64 * 0.01;
            let pose = EePose::new(
                Vector3::new(0.3 + 0.02 * s, 0.2, 0.05),
                UnitQuaternion::identity(),
            );
            let mut hand = HandObservation::idle(pose, &layout);
            hand.wrist_wrench.force = Vector3::new(0.2 * s, -0.1, 4.0 + s.sin());
            for (k, cell) in hand.skin.cells.iter_mut().enumerate() {
                let phase = 0.3 * k as f64 + 3.0 * s;
                cell.proximity_raw = 0.5 + 0.5 * phase.sin();
                cell.distance_m = (k % 2 == 0).then(|| 0.015 + 0.01 * phase.cos());
                cell.forces_n = [0.1 * (1.0 + phase.sin()), 0.05, 0.0];
            }
            frame_features(PerHand::new(Some(&hand), None), &representation).unwrap()
        })
        .collect();
    let mask = frames[0].1;
    let features: Vec<_> = frames.into_iter().map(|(f, _)| f).collect();
    let windows: Vec<Window> = WindowingConfig::default()
        .windows(&features)
        .map(|w| Window::from_frames(w, mask, Availability::all()).unwrap())
        .collect();
    let stats = NormalisationStats::fit(&windows).unwrap();
    let mut model = LearnedClassifier::new(LearnedConfig::default(), stats, 5).unwrap();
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
}

#[test]
fn rerun_perception_reproduces_a_learned_missions_beliefs() {
    let dir = out_dir("recording-rerun");
    let model = dir.join("model");
    seeded_model(&model);
    // The lone-target mission with the seeded network instead of the
    // calibrated classifier: paths made absolute, as the file moves.
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(Path::new(root).join("tests/missions/lone_target.toml"))
        .unwrap()
        .replace("\"../../configs/", &format!("\"{root}/configs/"))
        .replace("\"scenes/", &format!("\"{root}/tests/missions/scenes/"));
    let start = text.find("[classifier]").unwrap();
    let end = text.find("[configs]").unwrap();
    let mission = format!(
        "{}[classifier]\nkind = \"learned\"\nmodel = \"{}\"\n\n{}",
        &text[..start],
        model.display(),
        &text[end..]
    );
    let mission_path = dir.join("learned.toml");
    std::fs::write(&mission_path, mission).unwrap();
    let run_dir = dir.join("run");
    let out = handsight(&[
        "run",
        mission_path.to_str().unwrap(),
        "--out",
        run_dir.to_str().unwrap(),
        "--interrupt-at-s",
        "45",
    ]);
    let recording = run_dir.join("recording.mcap");
    assert!(
        recording.is_file(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let recording = recording.to_str().unwrap();

    // As the mission: its skin force baseline subtracted, with the time
    // constant of the recorded runtime configuration.
    let out = handsight(&["replay", recording, "--rerun-perception"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reproduced = stdout
        .lines()
        .filter(|l| l.contains(": reproduced ("))
        .count();
    assert!(reproduced >= 1, "{stdout}");
    assert!(stdout.contains("skin force baseline tau"), "{stdout}");
    assert!(!stdout.contains("DIFFERENT"), "{stdout}");
    assert!(
        stdout.contains(&format!("{reproduced} of {reproduced} beliefs reproduced")),
        "{stdout}"
    );

    // With another baseline the network sees other forces: every
    // difference is reported with its time and contact, and the exit
    // status says so.
    let out = handsight(&[
        "replay",
        recording,
        "--rerun-perception",
        "--skin-baseline-tau-s",
        "0.05",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("DIFFERENT") && stdout.contains("contact "),
        "{stdout}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
