//! `handsight dataset generate`, `train classifier` and `eval classifier`
//! end to end through the binary, on a tiny data set (two objects, one
//! recording per split).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn handsight(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_handsight"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run handsight")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "handsight-dataset-cli-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn ok(out: &Output) -> String {
    assert_eq!(
        out.status.code(),
        Some(0),
        "stdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn failed(out: &Output) -> String {
    assert_eq!(out.status.code(), Some(2), "expected a clean failure");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn generate(out: &Path) {
    ok(&handsight(&[
        "dataset",
        "generate",
        "tests/fixtures/dataset/tiny_dataset.toml",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]));
}

fn recordings(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "mcap"))
        .collect();
    v.sort();
    v
}

#[test]
fn generate_train_and_eval_a_tiny_data_set() {
    let base = temp_dir("full");
    let data = base.join("data");
    generate(&data);
    let files = recordings(&data);
    assert_eq!(files.len(), 4, "one recording per seed: {files:?}");
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        assert!(bytes.starts_with(b"\x89MCAP0\r\n"), "{f:?} is MCAP");
    }
    // One seed, one recording, byte for byte.
    let again = base.join("again");
    generate(&again);
    for (a, b) in files.iter().zip(recordings(&again)) {
        assert!(
            std::fs::read(a).unwrap() == std::fs::read(&b).unwrap(),
            "{a:?} and {b:?} differ"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["recordings"], 4);
    assert_eq!(summary["categories"], 7, "2 objects x 3 weights + negative");
    let segments: u64 = summary["segments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert!(segments >= 4, "{summary}");

    // Train two epochs.
    let model = base.join("model");
    let text = std::fs::read_to_string("tests/fixtures/dataset/tiny_training.toml")
        .unwrap()
        .replacen("REPLACED", data.to_str().unwrap(), 1)
        .replacen("REPLACED", model.to_str().unwrap(), 1);
    let config = base.join("training.toml");
    std::fs::write(&config, text).unwrap();
    let stdout = ok(&handsight(&[
        "train",
        "classifier",
        config.to_str().unwrap(),
        "--quiet",
    ]));
    assert!(stdout.contains("Weight precision"), "{stdout}");
    for f in [
        "classifier.safetensors",
        "classifier.json",
        "normalisation.json",
        "report.json",
        "confusion_object.svg",
        "confusion_weight.svg",
        "MODEL_CARD.md",
        "training_history.json",
    ] {
        assert!(model.join(f).is_file(), "{f} written");
    }
    let history: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(model.join("training_history.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(history.as_array().unwrap().len(), 2);

    // The training windows' class prior is saved with the model, and
    // `train prior` writes the same one into a model that lacks it.
    let arch_path = model.join("classifier.json");
    let read_arch = || -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(&arch_path).unwrap()).unwrap()
    };
    let arch = read_arch();
    let prior = arch["training_prior"].clone();
    let object: Vec<f64> = serde_json::from_value(prior["object"].clone()).unwrap();
    assert_eq!(object.len(), 34);
    assert!((object.iter().sum::<f64>() - 1.0).abs() < 1e-9, "{prior}");
    let mut bare = arch.clone();
    bare.as_object_mut().unwrap().remove("training_prior");
    std::fs::write(&arch_path, bare.to_string()).unwrap();
    let weights_before = std::fs::read(model.join("classifier.safetensors")).unwrap();
    ok(&handsight(&["train", "prior", config.to_str().unwrap()]));
    assert_eq!(read_arch()["training_prior"], prior);
    assert_eq!(
        std::fs::read(model.join("classifier.safetensors")).unwrap(),
        weights_before,
        "weights untouched"
    );
    let card = std::fs::read_to_string(model.join("MODEL_CARD.md")).unwrap();
    assert!(card.contains("training_prior"), "{card}");

    // Eval reproduces the training report's figures.
    let eval_out = base.join("eval");
    ok(&handsight(&[
        "eval",
        "classifier",
        model.to_str().unwrap(),
        data.to_str().unwrap(),
        "--ablation",
        "M1,M12345",
        "--out",
        eval_out.to_str().unwrap(),
    ]));
    let a: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(model.join("report.json")).unwrap()).unwrap();
    let b: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(eval_out.join("report.json")).unwrap())
            .unwrap();
    assert_eq!(a, b, "eval reproduces the training report");

    // A damaged model: a missing normalisation file is named.
    std::fs::remove_file(model.join("normalisation.json")).unwrap();
    let err = failed(&handsight(&[
        "eval",
        "classifier",
        model.to_str().unwrap(),
        data.to_str().unwrap(),
    ]));
    assert!(err.contains("normalisation.json"), "{err}");
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn bad_inputs_are_named() {
    let base = temp_dir("bad");
    let err = failed(&handsight(&[
        "eval",
        "classifier",
        base.join("no-model").to_str().unwrap(),
        base.to_str().unwrap(),
    ]));
    assert!(
        err.contains("no-model") && err.contains("does not exist"),
        "{err}"
    );
    let bad = base.join("bad_dataset.toml");
    std::fs::write(&bad, "train_seeds = [0, 10]\nvalidation_seeds = [5, 12]\n").unwrap();
    let err = failed(&handsight(&["dataset", "generate", bad.to_str().unwrap()]));
    assert!(
        err.contains("validation_seeds") && err.contains("overlap"),
        "{err}"
    );
    std::fs::write(&bad, "sweep_speed_m_per_s = nan\n").unwrap();
    let err = failed(&handsight(&["dataset", "generate", bad.to_str().unwrap()]));
    assert!(err.contains("sweep_speed_m_per_s"), "{err}");
    std::fs::write(&bad, "objects = [\"unicorn\"]\n").unwrap();
    let err = failed(&handsight(&["dataset", "generate", bad.to_str().unwrap()]));
    assert!(err.contains("unicorn"), "{err}");
    std::fs::write(&bad, "colour = 3\n").unwrap();
    let err = failed(&handsight(&["dataset", "generate", bad.to_str().unwrap()]));
    assert!(err.contains("colour"), "{err}");
    // A data folder without recordings, and a file that is not a recording.
    let empty = base.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let model = base.join("model");
    let training = std::fs::read_to_string("tests/fixtures/dataset/tiny_training.toml")
        .unwrap()
        .replacen("REPLACED", empty.to_str().unwrap(), 1)
        .replacen("REPLACED", model.to_str().unwrap(), 1);
    let config = base.join("training.toml");
    std::fs::write(&config, &training).unwrap();
    let err = failed(&handsight(&[
        "train",
        "classifier",
        config.to_str().unwrap(),
    ]));
    assert!(err.contains("no .mcap recording"), "{err}");
    std::fs::write(empty.join("seed_000000.mcap"), b"not an mcap file").unwrap();
    let err = failed(&handsight(&[
        "train",
        "classifier",
        config.to_str().unwrap(),
    ]));
    assert!(err.contains("seed_000000.mcap"), "{err}");
    std::fs::write(
        &config,
        training.replace("max_epochs = 2", "max_epochs = 0"),
    )
    .unwrap();
    let err = failed(&handsight(&[
        "train",
        "classifier",
        config.to_str().unwrap(),
    ]));
    assert!(err.contains("training.max_epochs"), "{err}");
    let _ = std::fs::remove_dir_all(&base);
}

/// `campaign --harvest`: each mission's classified pushes and squeezes come
/// out as a data-set recording, labelled from the simulator with objects
/// the mission really met, split as asked, and the classifier's report
/// scores them as mission recordings.
#[test]
fn a_campaign_harvests_its_classifications_with_true_labels() {
    let base = temp_dir("harvest");
    let (harvest, campaign, eval) = (base.join("h"), base.join("c"), base.join("e"));
    let stdout = ok(&handsight(&[
        "campaign",
        "tests/missions/campaign_small.toml",
        "--runs",
        "2",
        "--seed",
        "9",
        "--jobs",
        "2",
        "--summaries",
        "--out",
        campaign.to_str().unwrap(),
        "--harvest",
        harvest.to_str().unwrap(),
        "--harvest-split",
        "test",
    ]));
    assert!(stdout.contains("harvested "), "{stdout}");
    let files = recordings(&harvest);
    assert_eq!(files.len(), 2, "one recording per mission: {files:?}");
    let mut segments = 0;
    for index in ["000", "001"] {
        let report: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(campaign.join("missions").join(index).join("report.json"))
                .unwrap(),
        )
        .unwrap();
        let seed = report["seed"].as_u64().unwrap();
        let path = harvest.join(format!("mission_{seed:016x}.mcap"));
        let mut reader = handsight_bridge::mcap::RecordingReader::open(&path).unwrap();
        for m in reader.by_ref() {
            let _ = m;
        }
        assert!(reader.stop().is_none(), "{path:?} read to its end");
        let labels: serde_json::Value = reader
            .metadata()
            .iter()
            .find(|(name, _)| name == "handsight.dataset_labels")
            .map(|(_, m)| serde_json::from_str(&m["labels"]).unwrap())
            .expect("labels record");
        assert_eq!(labels["source"], "mission");
        assert_eq!(labels["split"], "test");
        assert_eq!(labels["seed"].as_u64(), Some(seed));
        let met: Vec<&str> = report["ground_truth"]["contacts"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c[1]["object"].as_str().unwrap())
            .collect();
        for s in labels["segments"].as_array().unwrap() {
            let name = s["object_name"].as_str().unwrap();
            assert!(met.contains(&name), "{name} not among {met:?}");
            assert!(s["start_ns"].as_u64() < s["end_ns"].as_u64());
            segments += 1;
        }
    }
    assert!(segments >= 2, "{segments} segments harvested");
    let out = ok(&handsight(&[
        "eval",
        "classifier",
        "models/classifier",
        harvest.to_str().unwrap(),
        "--ablation",
        "M12345",
        "--out",
        eval.to_str().unwrap(),
    ]));
    assert!(out.contains("windows from mission recordings"), "{out}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(eval.join("report.json")).unwrap()).unwrap();
    let windows = report["windows"]["count"].as_u64().unwrap();
    assert!(windows > 0);
    assert_eq!(
        report["by_source"]["mission"]["windows"]["count"].as_u64(),
        Some(windows)
    );
    assert!(report["by_source"].get("generated").is_none());
    let _ = std::fs::remove_dir_all(&base);
}
