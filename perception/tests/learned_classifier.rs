//! The learned classifier: training reduces the loss, saving and loading
//! keeps the logits bit for bit, mismatched or missing files and bad
//! windows are errors.

use std::path::PathBuf;

use handsight_perception::{
    evaluate, train, AugmentationConfig, Availability, ClassPrior, Example, FrameFeatures, Label,
    LearnedClassifier, LearnedConfig, NormalisationStats, ObjectClassifier, PerceptionError,
    TrainingConfig, WeightClass, Window, ARCHITECTURE_FILE, CELLS, NORMALISATION_FILE,
    WEIGHTS_FILE,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn tiny() -> LearnedConfig {
    LearnedConfig {
        d_model: 8,
        heads: 2,
        fusion_layers: 1,
        stream_layers: 1,
        conv_kernel_frames: 5,
        conv_stride_frames: 4,
        point_cloud_frame_stride: 10,
        window_frames: 20,
    }
}

/// A window of class `k` (0 or 1): class 1 pushes harder (force colour,
/// skin forces, wrenches) and sits further along x; both with noise.
fn window(k: usize, frames: usize, rng: &mut ChaCha8Rng) -> Window {
    let level = k as f32;
    let mut out = Vec::with_capacity(frames);
    for t in 0..frames {
        let mut f = FrameFeatures::default();
        for (c, p) in f.point_cloud.iter_mut().enumerate().take(44) {
            let n = rng.random::<f32>() * 0.1;
            *p = [
                0.01 * c as f32 + 0.05 * level,
                0.02,
                0.1,
                0.5 + n,
                0.3,
                0.2 + 0.6 * level + n,
            ];
        }
        for v in f.raw_skin.iter_mut().skip(88).take(44) {
            *v = level * 2.0 + rng.random::<f32>();
        }
        f.skin_wrenches[2] = 3.0 * level + rng.random::<f32>();
        f.wrist_wrench[2] = -2.0 * level + rng.random::<f32>();
        f.pose = [0.3 + 0.001 * t as f32, 0.1 * level, 0.2, 0.0, 0.0, 0.0, 1.0];
        out.push(f);
    }
    let mut mask = [false; CELLS];
    mask[..44].fill(true);
    Window::from_frames(&out, mask, Availability::all()).unwrap()
}

fn data(n: usize, seed: u64) -> Vec<Example> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|i| {
            let k = i % 2;
            let label = Label::new(
                if k == 0 { 3 } else { 17 },
                if k == 0 {
                    WeightClass::Light
                } else {
                    WeightClass::Heavy
                },
            )
            .unwrap();
            Example {
                window: window(k, 20, &mut rng),
                label,
            }
        })
        .collect()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hs-perception-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn a_few_steps_on_a_tiny_set_reduce_the_loss() {
    let train_set = data(16, 1);
    let validation = data(8, 2);
    let config = TrainingConfig {
        max_epochs: 20,
        batch_size: 4,
        learning_rate: 1e-2,
        patience_epochs: 20,
        seed: 7,
        ..TrainingConfig::default()
    };
    let stats = NormalisationStats::fit(train_set.iter().map(|e| &e.window)).unwrap();
    let untrained = LearnedClassifier::new(tiny(), stats, config.seed).unwrap();
    let before = evaluate(&untrained, &validation, &config).unwrap();
    let mut seen = 0;
    let outcome = train(
        &tiny(),
        &AugmentationConfig::default(),
        &config,
        &train_set,
        &validation,
        |_| seen += 1,
    )
    .unwrap();
    assert_eq!(seen, outcome.epochs.len());
    let after = evaluate(&outcome.classifier, &validation, &config).unwrap();
    assert!(
        after.loss < 0.5 * before.loss,
        "validation loss {} -> {}",
        before.loss,
        after.loss
    );
    assert!(outcome.epochs.last().unwrap().train_loss < outcome.epochs[0].train_loss);
    assert!(after.joint_accuracy > 0.9, "{after:?}");
    // Same seed, same training, bit for bit.
    let again = train(
        &tiny(),
        &AugmentationConfig::default(),
        &config,
        &train_set,
        &validation,
        |_| {},
    )
    .unwrap();
    let w: Vec<&Window> = validation.iter().map(|e| &e.window).collect();
    assert_eq!(
        outcome.classifier.logits(&w).unwrap(),
        again.classifier.logits(&w).unwrap()
    );
}

#[test]
fn save_and_load_give_bit_identical_logits() {
    let set = data(6, 3);
    let stats = NormalisationStats::fit(set.iter().map(|e| &e.window)).unwrap();
    let model = LearnedClassifier::new(tiny(), stats, 11).unwrap();
    let dir = scratch("roundtrip");
    model.save(&dir).unwrap();
    let loaded = LearnedClassifier::load(&dir).unwrap();
    let w: Vec<&Window> = set.iter().map(|e| &e.window).collect();
    let a = model.logits(&w).unwrap();
    let b = loaded.logits(&w).unwrap();
    let bits = |v: &Vec<(Vec<f32>, Vec<f32>)>| -> Vec<u32> {
        v.iter()
            .flat_map(|(o, k)| o.iter().chain(k).map(|x| x.to_bits()))
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    // A different seed gives different weights (the test can fail).
    let other = LearnedClassifier::new(tiny(), loaded.stats().clone(), 12).unwrap();
    assert_ne!(bits(&other.logits(&w).unwrap()), bits(&a));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_training_prior_is_saved_with_the_model_and_a_bad_one_is_refused() {
    let set = data(6, 6);
    let stats = NormalisationStats::fit(set.iter().map(|e| &e.window)).unwrap();
    let mut model = LearnedClassifier::new(tiny(), stats, 2).unwrap();
    let dir = scratch("prior");
    model.save(&dir).unwrap();
    assert!(LearnedClassifier::load(&dir)
        .unwrap()
        .training_prior()
        .is_none());
    let prior = ClassPrior::of_labels(set.iter().map(|e| &e.label)).unwrap();
    model.set_training_prior(prior.clone());
    model.save_architecture(&dir).unwrap();
    let loaded = LearnedClassifier::load(&dir).unwrap();
    assert_eq!(loaded.training_prior(), Some(&prior));
    // A hand-edited prior that is not a distribution names the file.
    let path = dir.join(ARCHITECTURE_FILE);
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    json["training_prior"]["weight"] = serde_json::json!([0.5, 0.5, 0.5, 0.5]);
    std::fs::write(&path, json.to_string()).unwrap();
    let e = LearnedClassifier::load(&dir).unwrap_err().to_string();
    assert!(
        e.contains(ARCHITECTURE_FILE) && e.contains("training_prior"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mismatched_architecture_and_missing_files_are_clear_errors() {
    let set = data(2, 4);
    let stats = NormalisationStats::fit(set.iter().map(|e| &e.window)).unwrap();
    let small = LearnedClassifier::new(tiny(), stats.clone(), 1).unwrap();
    let wider = LearnedClassifier::new(
        LearnedConfig {
            d_model: 16,
            ..tiny()
        },
        stats,
        1,
    )
    .unwrap();
    let dir = scratch("mismatch");
    small.save(&dir).unwrap();
    let e = wider.load_weights(&dir.join(WEIGHTS_FILE)).unwrap_err();
    assert!(
        matches!(e, PerceptionError::ArchitectureMismatch { .. }),
        "{e}"
    );
    assert!(e.to_string().contains("needs"), "{e}");
    std::fs::remove_file(dir.join(NORMALISATION_FILE)).unwrap();
    let e = LearnedClassifier::load(&dir).unwrap_err();
    assert!(
        matches!(e, PerceptionError::Io { .. }) && e.to_string().contains(NORMALISATION_FILE),
        "{e}"
    );
    let e = LearnedClassifier::load(&scratch("nothing-here")).unwrap_err();
    assert!(matches!(e, PerceptionError::Io { .. }), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_windows_are_errors_not_panics() {
    let set = data(2, 5);
    let stats = NormalisationStats::fit(set.iter().map(|e| &e.window)).unwrap();
    let mut model = LearnedClassifier::new(tiny(), stats, 1).unwrap();
    let good = set[0].window.clone();
    model.classify(&good).unwrap();
    // Wrong window length for the architecture.
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let e = model.classify(&window(0, 19, &mut rng)).unwrap_err();
    assert!(
        matches!(
            e,
            PerceptionError::WrongShape {
                expected: 20,
                actual: 19,
                ..
            }
        ),
        "{e}"
    );
    // Wrong modality width.
    let mut bad = good.clone();
    bad.wrist_wrench.truncate(10);
    assert!(matches!(
        model.classify(&bad),
        Err(PerceptionError::WrongShape { .. })
    ));
    // NaN.
    let mut bad = good.clone();
    bad.skin_wrenches[5] = f32::NAN;
    let e = model.classify(&bad).unwrap_err();
    assert!(
        matches!(e, PerceptionError::NonFinite { .. })
            && e.to_string().contains("skin_wrenches[5]"),
        "{e}"
    );
    // A zero quaternion cannot be normalised.
    let mut bad = good.clone();
    bad.pose[3..7].fill(0.0);
    assert!(matches!(
        model.classify(&bad),
        Err(PerceptionError::BadInput { .. })
    ));
}

#[test]
fn a_missing_modality_is_allowed_and_masked_out() {
    let set = data(2, 6);
    let stats = NormalisationStats::fit(set.iter().map(|e| &e.window)).unwrap();
    let model = LearnedClassifier::new(tiny(), stats, 1).unwrap();
    let mut a = set[0].window.clone();
    a.availability = Availability::from_subset("M123").unwrap();
    let mut b = a.clone();
    // What an unavailable modality holds does not change the output.
    b.wrist_wrench.iter_mut().for_each(|v| *v = 100.0);
    b.pose.iter_mut().step_by(7).for_each(|v| *v = -5.0);
    let la = model.logits(&[&a]).unwrap();
    let lb = model.logits(&[&b]).unwrap();
    assert_eq!(la, lb);
    let full = model.logits(&[&set[0].window]).unwrap();
    assert_ne!(la, full);
    // No point cloud and no active point (e.g. a wrist-only window): the
    // token is masked and the output is still a distribution.
    let mut c = set[0].window.clone();
    c.availability = Availability::from_subset("M2345").unwrap();
    c.hand_mask = [false; CELLS];
    let (o, w) = model.logits(&[&c]).unwrap().remove(0);
    assert!(o.iter().chain(&w).all(|v| v.is_finite()));
}

/// The point-cloud encoder leaves out points inactive in every window of a
/// batch (the idle hand of single-hand windows). A left-hand and a
/// right-hand window classified together (nothing left out) and each alone
/// (the other hand's points left out) give the same logits.
#[test]
fn leaving_out_the_idle_hands_points_does_not_change_the_logits() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let one_hand = |right: bool, rng: &mut ChaCha8Rng| {
        let frames: Vec<FrameFeatures> = (0..20)
            .map(|_| {
                let mut f = FrameFeatures::default();
                let cells = if right { 44..88 } else { 0..44 };
                for c in cells {
                    f.point_cloud[c] = std::array::from_fn(|_| rng.random::<f32>());
                    f.raw_skin[CELLS + c] = rng.random::<f32>();
                }
                f.pose = [0.3, 0.1, 0.2, 0.0, 0.0, 0.0, 1.0];
                f
            })
            .collect();
        let mut mask = [false; CELLS];
        mask[if right { 44..88 } else { 0..44 }].fill(true);
        Window::from_frames(&frames, mask, Availability::all()).unwrap()
    };
    let left = one_hand(false, &mut rng);
    let right = one_hand(true, &mut rng);
    let stats = NormalisationStats::fit([&left, &right]).unwrap();
    let model = LearnedClassifier::new(tiny(), stats, 5).unwrap();
    let together = model.logits(&[&left, &right]).unwrap();
    let alone = [
        model.logits(&[&left]).unwrap(),
        model.logits(&[&right]).unwrap(),
    ];
    for (t, a) in together.iter().zip(alone.iter().map(|v| &v[0])) {
        for (x, y) in t.0.iter().chain(&t.1).zip(a.0.iter().chain(&a.1)) {
            assert!((x - y).abs() <= 1e-5 * (1.0 + x.abs()), "{x} vs {y}");
        }
    }
}
