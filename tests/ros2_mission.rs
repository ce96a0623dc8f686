//! `handsight run MISSION.toml --robot ros2` against `handsight sim-node`
//! in another process, over DDS on loopback, with the `[ros2]` table of one
//! mission file read by both. The node is killed in the middle of the
//! mission: the mission must halt safely and say so in its report. Own ROS
//! domain id (46), every wait bounded.
//!
//! The stale-sensor test's classifier is an untrained network: the node
//! dies during the first seconds of exploration, before any push asks the
//! classifier anything. The retrieval test uses the committed model and
//! its own domain id (47).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command as Process, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use handsight_perception::{
    LearnedClassifier, LearnedConfig, NormalisationStats, POINT_FEATURES, SKIN_WRENCH_FEATURES,
    WRIST_WRENCH_FEATURES,
};

const DOMAIN_ID: i64 = 46;

/// A child process, killed when dropped so a failing test leaves nothing.
struct Running(Child);

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn temp_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("handsight-ros2-mission-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn untrained_model(dir: &Path) {
    let stats = NormalisationStats {
        point_min: [0.0; POINT_FEATURES],
        point_max: [1.0; POINT_FEATURES],
        raw_skin_mean: [0.0; 3],
        raw_skin_std: [1.0; 3],
        skin_wrench_mean: [0.0; SKIN_WRENCH_FEATURES],
        skin_wrench_std: [1.0; SKIN_WRENCH_FEATURES],
        wrist_wrench_mean: [0.0; WRIST_WRENCH_FEATURES],
        wrist_wrench_std: [1.0; WRIST_WRENCH_FEATURES],
        translation_min_m: [0.0, -0.4, 0.0],
        translation_max_m: [0.6, 0.4, 0.3],
    };
    let mut model = LearnedClassifier::new(LearnedConfig::default(), stats, 1).unwrap();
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

/// The demo mission with absolute paths, the given model, its own domain
/// and a 120 s time limit.
fn mission_file(dir: &Path, model: &Path) -> PathBuf {
    mission_file_for(dir, model, None)
}

/// As [`mission_file`], on `scene` (a path under `configs/`) with `target`
/// (object, weight) instead of the demo's.
fn mission_file_for(
    dir: &Path,
    model: &Path,
    scene_target: Option<(&str, (&str, &str))>,
) -> PathBuf {
    let missions = root().join("configs/missions");
    let text = std::fs::read_to_string(missions.join("retrieve_demo.toml")).unwrap();
    let mut m: toml::Table = text.parse().unwrap();
    let tree = missions.join(m["tree"].as_str().unwrap());
    m["tree"] = toml::Value::String(tree.display().to_string());
    m.remove("output_dir");
    let scene = m["scene"].as_table_mut().unwrap();
    scene["file"] = toml::Value::String(
        missions
            .join(scene["file"].as_str().unwrap())
            .display()
            .to_string(),
    );
    if let Some((scene_file, (object, weight))) = scene_target {
        m["scene"].as_table_mut().unwrap()["file"] = toml::Value::String(
            root()
                .join("configs")
                .join(scene_file)
                .display()
                .to_string(),
        );
        let target = m["target"].as_table_mut().unwrap();
        target["object"] = toml::Value::String(object.into());
        target["weight"] = toml::Value::String(weight.into());
    }
    m["classifier"].as_table_mut().unwrap()["model"] =
        toml::Value::String(model.display().to_string());
    let configs = m["configs"].as_table_mut().unwrap();
    for (_, v) in configs.iter_mut() {
        *v = toml::Value::String(missions.join(v.as_str().unwrap()).display().to_string());
    }
    m["limits"].as_table_mut().unwrap()["time_limit_s"] = toml::Value::Float(120.0);
    let mut ros2 = toml::Table::new();
    ros2.insert("domain_id".into(), toml::Value::Integer(DOMAIN_ID));
    // Generous sensor ages: a loaded CI machine may stall a process for a
    // while; the killed node is still caught within a second.
    let mut watchdog = toml::Table::new();
    for field in [
        "wrench_max_age_ms",
        "pose_max_age_ms",
        "twist_max_age_ms",
        "skin_max_age_ms",
    ] {
        watchdog.insert(field.into(), toml::Value::Float(500.0));
    }
    ros2.insert("watchdog".into(), toml::Value::Table(watchdog));
    m.insert("ros2".into(), toml::Value::Table(ros2));
    let path = dir.join("mission.toml");
    std::fs::write(&path, toml::to_string(&m).unwrap()).unwrap();
    path
}

fn handsight() -> Process {
    let mut p = Process::new(env!("CARGO_BIN_EXE_handsight"));
    p.current_dir(root());
    p
}

#[test]
fn killing_the_node_mid_mission_halts_it_with_the_stale_sensor_in_the_report() {
    // Its own folder: the retrieval test of this file runs beside it.
    let dir = temp_dir().join("stale");
    std::fs::create_dir_all(&dir).unwrap();
    let model = dir.join("model");
    untrained_model(&model);
    let mission = mission_file(&dir, &model);
    let out = dir.join("run");

    let mut node = Running(
        handsight()
            .args([
                "sim-node",
                "configs/scenes/retrieval_demo.toml",
                "--duration-s",
                "90",
            ])
            .arg("--ros2")
            .arg(&mission)
            .stdout(Stdio::null())
            .stderr(Stdio::inherit())
            .spawn()
            .unwrap(),
    );
    let mut run = Running(
        handsight()
            .arg("run")
            .arg(&mission)
            .args(["--robot", "ros2", "--progress", "--out"])
            .arg(&out)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
    );
    // The status line (stderr) says when the mission is exploring; keep
    // everything it writes for the failure message.
    let stderr = Arc::new(Mutex::new(String::new()));
    let mut pipe = run.0.stderr.take().unwrap();
    let sink = stderr.clone();
    let reader = std::thread::spawn(move || {
        let mut buf = [0u8; 4096];
        while let Ok(n) = pipe.read(&mut buf) {
            if n == 0 {
                break;
            }
            sink.lock()
                .unwrap()
                .push_str(&String::from_utf8_lossy(&buf[..n]));
        }
    });
    let deadline = Instant::now() + Duration::from_secs(60);
    while !stderr.lock().unwrap().contains("exploring") {
        assert!(
            Instant::now() < deadline && run.0.try_wait().unwrap().is_none(),
            "the mission never started exploring: {}",
            stderr.lock().unwrap()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // Let it explore for a while, then take the robot away.
    std::thread::sleep(Duration::from_secs(3));
    assert!(
        run.0.try_wait().unwrap().is_none(),
        "the mission ended before the node was stopped: {}",
        stderr.lock().unwrap()
    );
    node.0.kill().unwrap();
    node.0.wait().unwrap();

    let deadline = Instant::now() + Duration::from_secs(60);
    let status = loop {
        if let Some(s) = run.0.try_wait().unwrap() {
            break s;
        }
        assert!(
            Instant::now() < deadline,
            "the mission did not end 60 s after the node died"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    reader.join().unwrap();
    let stderr = stderr.lock().unwrap().clone();
    let report = std::fs::read_to_string(out.join("report.json"))
        .unwrap_or_else(|e| panic!("no report.json ({e}); exit {status:?}, stderr:\n{stderr}"));
    let report: serde_json::Value = serde_json::from_str(&report).unwrap();
    assert_eq!(report["outcome"], "aborted", "{report:#}");
    let reason = report["reason"].as_str().unwrap();
    assert!(reason.contains("stale"), "{reason}");
    assert!(
        reason.contains("/left/") || reason.contains("/right/"),
        "{reason}"
    );
    // It had been running, on the wall clock, before the node went away,
    // and it moved the hands over DDS.
    assert!(report["sim_time_s"].as_f64().unwrap() > 2.0, "{report:#}");
    let path = &report["path_length_m"];
    assert!(path["left"].as_f64().unwrap() > 0.05, "{report:#}");
    assert!(path["right"].as_f64().unwrap() > 0.05, "{report:#}");
    // Passed: the recording is tens of MB, and CI has little disk.
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_short_mission_over_ros2_retrieves_the_target_as_in_process() {
    let model = root().join("models/classifier");
    assert!(
        model.join("classifier.safetensors").exists(),
        "no trained model in {}",
        model.display()
    );
    let dir = temp_dir().join("retrieve");
    std::fs::create_dir_all(&dir).unwrap();
    // One light can 30 cm ahead of the left hand, the fused evidence policy:
    // the committed model retrieves it in process in 47 s simulated with
    // one push (2026-12-22; over DDS in about 48 s of test time, three
    // runs of three).
    let scene = "tests/missions/scenes/lone_target.toml";
    let mission = mission_file_for(
        &dir,
        &model,
        Some((&format!("../{scene}"), ("tomato_soup_can", "light"))),
    );
    let text = std::fs::read_to_string(&mission).unwrap();
    let mut m: toml::Table = text.parse().unwrap();
    m.insert(
        "evidence_policy".into(),
        toml::Value::String("fused".into()),
    );
    // The seed of tests/missions/lone_target.toml (with the demo's seed 1
    // the fused pushes never name the can).
    m.insert("seed".into(), toml::Value::Integer(7));
    // Its own domain: the stale-sensor test of this file runs beside it.
    m["ros2"].as_table_mut().unwrap()["domain_id"] = toml::Value::Integer(DOMAIN_ID + 1);
    // Over DDS the frames arrive at wall-clock rate, not in lockstep, so
    // the same scene can take other pushes (measured: the first push voted
    // 0.47 over DDS against 0.55 in process, and the can was taken at a
    // later contact): room for that.
    m["limits"].as_table_mut().unwrap()["time_limit_s"] = toml::Value::Float(450.0);
    std::fs::write(&mission, toml::to_string(&m).unwrap()).unwrap();
    let read_report = |out: &Path| -> serde_json::Value {
        let text = std::fs::read_to_string(out.join("report.json")).unwrap();
        serde_json::from_str(&text).unwrap()
    };

    let in_process = dir.join("sim");
    let status = handsight()
        .arg("run")
        .arg(&mission)
        .arg("--out")
        .arg(&in_process)
        .stdout(Stdio::null())
        .status()
        .unwrap();
    let expected = read_report(&in_process);
    assert_eq!(
        expected["outcome"], "retrieved",
        "in process ({status}): {expected:#}"
    );

    let _node = Running(
        handsight()
            .args(["sim-node", scene, "--duration-s", "400"])
            .arg("--ros2")
            .arg(&mission)
            .stdout(Stdio::null())
            .spawn()
            .unwrap(),
    );
    let over_dds = dir.join("ros2");
    let mut run = Running(
        handsight()
            .arg("run")
            .arg(&mission)
            .args(["--robot", "ros2", "--out"])
            .arg(&over_dds)
            .stdout(Stdio::null())
            .spawn()
            .unwrap(),
    );
    let deadline = Instant::now() + Duration::from_secs(360);
    while run.0.try_wait().unwrap().is_none() {
        assert!(
            Instant::now() < deadline,
            "the ROS 2 mission took over 360 s"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    let report = read_report(&over_dds);
    assert_eq!(report["outcome"], "retrieved", "over ROS 2: {report:#}");
    // The same decision (object and weight after verification); the
    // confidences and the contact's number need not match.
    let decision = |r: &serde_json::Value| r["identified"]["verification"]["label"].clone();
    assert_eq!(decision(&report), decision(&expected), "{report:#}");
    std::fs::remove_dir_all(&dir).ok();
}
