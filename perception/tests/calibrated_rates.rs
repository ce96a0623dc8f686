//! The calibrated classifier reproduces its configured rates.

use handsight_perception::{
    Availability, CalibratedClassifier, CalibratedConfig, FrameFeatures, Label, ObjectClassifier,
    PerceptionError, WeightClass, Window, CELLS, OBJECT_CLASSES,
};

fn window() -> Window {
    Window::from_frames(
        &vec![FrameFeatures::default(); 3],
        [true; CELLS],
        Availability::all(),
    )
    .unwrap()
}

fn rates(config: CalibratedConfig, seed: u64, draws: usize) -> (f64, f64, f64, usize, usize) {
    let mut c = CalibratedClassifier::new(config.clone(), seed).unwrap();
    let w = window();
    let (mut obj, mut wt, mut joint, mut lookalike, mut wrong_on_paired) = (0, 0, 0, 0, 0);
    for i in 0..draws {
        let truth = Label::new(i % OBJECT_CLASSES, WeightClass::ALL[i % 4]).unwrap();
        c.set_truth(truth).unwrap();
        let p = c.classify(&w).unwrap();
        let o = p.object_argmax();
        let k = p.weight_argmax();
        let range = |right: bool| {
            if right {
                config.confidence_right
            } else {
                config.confidence_wrong
            }
        };
        let ro = range(o.class == truth.object);
        assert!(o.confidence >= ro[0] && o.confidence <= ro[1], "{o:?}");
        let ok_o = o.class == truth.object;
        let ok_w = k.class == truth.weight.index();
        obj += ok_o as usize;
        wt += ok_w as usize;
        joint += (ok_o && ok_w) as usize;
        // Bowl (12) pairs with the plastic cup (8) in the default config.
        if truth.object == 12 && !ok_o {
            wrong_on_paired += 1;
            lookalike += (o.class == 8) as usize;
        }
    }
    let n = draws as f64;
    (
        obj as f64 / n,
        wt as f64 / n,
        joint as f64 / n,
        lookalike,
        wrong_on_paired,
    )
}

#[test]
fn default_rates_are_the_papers_online_rates_within_one_percent() {
    let config = CalibratedConfig::default();
    for seed in [1, 2, 3] {
        let (o, w, j, _, _) = rates(config.clone(), seed, 10_000);
        assert!((o - 0.786).abs() < 0.01, "object {o}");
        assert!((w - 0.757).abs() < 0.01, "weight {w}");
        assert!((j - 0.614).abs() < 0.01, "joint {j}");
    }
}

#[test]
fn other_rates_and_lookalikes_follow_the_config() {
    let config = CalibratedConfig {
        object_accuracy: 0.5,
        weight_accuracy: 0.9,
        joint_accuracy: 0.45,
        lookalike_share: 1.0,
        ..CalibratedConfig::default()
    };
    let (o, w, j, lookalike, wrong) = rates(config, 7, 20_000);
    assert!((o - 0.5).abs() < 0.01, "object {o}");
    assert!((w - 0.9).abs() < 0.01, "weight {w}");
    assert!((j - 0.45).abs() < 0.01, "joint {j}");
    assert!(wrong > 100);
    assert_eq!(
        lookalike, wrong,
        "every error on a paired object goes to its partner"
    );
}

#[test]
fn one_seed_one_sequence_and_no_truth_is_an_error() {
    let w = window();
    let mut a = CalibratedClassifier::new(CalibratedConfig::default(), 42).unwrap();
    let mut b = CalibratedClassifier::new(CalibratedConfig::default(), 42).unwrap();
    assert!(matches!(
        a.classify(&w),
        Err(PerceptionError::NoGroundTruth)
    ));
    for i in 0..50 {
        let t = Label::new(i % 34, WeightClass::Light).unwrap();
        a.set_truth(t).unwrap();
        b.set_truth(t).unwrap();
        let pa = a.classify(&w).unwrap();
        assert_eq!(pa, b.classify(&w).unwrap());
        // Within a trial every window gets the same prediction.
        assert_eq!(pa, a.classify(&w).unwrap());
    }
}

#[test]
fn impossible_rates_are_rejected_by_name() {
    let bad = CalibratedConfig {
        joint_accuracy: 0.9,
        ..CalibratedConfig::default()
    };
    let e = CalibratedClassifier::new(bad, 0).unwrap_err().to_string();
    assert!(e.contains("calibrated.joint_accuracy"), "{e}");
    let bad = CalibratedConfig {
        confidence_wrong: [0.2, 0.9],
        ..CalibratedConfig::default()
    };
    assert!(CalibratedClassifier::new(bad, 0)
        .unwrap_err()
        .to_string()
        .contains("confidence_wrong"));
}
