//! A classifier with known, configurable errors, for controlled-error tests
//! of the mission logic: it samples predictions from the ground truth.
//!
//! Only the simulator backend knows the truth, so only it can drive this
//! classifier: the mission code hands the truth of the object being pushed
//! to [`CalibratedClassifier::set_truth`], which starts a trial, and every
//! window classified until the next trial gets the same sampled prediction.
//! Rates therefore hold per trial (per push or per verification), as the
//! paper's online figures are per trial: object 78.6 %, weight 75.7 %,
//! joint 61.4 % (Table III, n = 70).
//!
//! Sampling, per trial: the object is right with probability `a_o`. The
//! weight is right with probability `a_j / a_o` when the object is right and
//! `(a_w - a_j) / (1 - a_o)` when it is wrong, which gives weight accuracy
//! `a_w` and joint accuracy `a_j` exactly. A wrong object is the true
//! object's look-alike (bowl for cup, one box for another) with probability
//! `lookalike_share` when it has one, otherwise uniform over the other
//! classes; a wrong weight is uniform over the other weight classes. The
//! predicted class gets a probability drawn uniformly from the configured
//! confidence range (one range for right, one for wrong predictions); when
//! the prediction is wrong half the rest goes to the true class, and the
//! remainder is spread evenly, so the predicted class is always the argmax.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::bad_config;
use crate::{
    Label, ObjectClassifier, PerceptionError, Posterior, Window, OBJECT_CLASSES, WEIGHT_CLASSES,
};

/// The calibrated classifier's error model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibratedConfig {
    /// Probability the object is right, `a_o` (paper online: 0.786).
    pub object_accuracy: f64,
    /// Probability the weight is right, `a_w` (paper online: 0.757).
    pub weight_accuracy: f64,
    /// Probability both are right, `a_j` (paper online: 0.614); must lie in
    /// `[max(0, a_o + a_w - 1), min(a_o, a_w)]`.
    pub joint_accuracy: f64,
    /// Pairs of object class indices that look alike to touch (bowl/cup,
    /// box/box); a wrong object is the partner with `lookalike_share`.
    pub lookalike_pairs: Vec<[usize; 2]>,
    /// Share of object errors that go to the look-alike partner, `[0, 1]`.
    pub lookalike_share: f64,
    /// Range of the predicted class's probability when it is right, within
    /// `(1/3, 1]`.
    pub confidence_right: [f64; 2],
    /// Range of the predicted class's probability when it is wrong.
    pub confidence_wrong: [f64; 2],
}

impl Default for CalibratedConfig {
    fn default() -> Self {
        Self {
            object_accuracy: 0.786,
            weight_accuracy: 0.757,
            joint_accuracy: 0.614,
            // Indices in configs/objects.toml's order: cracker_box/sugar_box
            // and gelatin_box/pudding_box (boxes of one shape family),
            // bowl/plastic_cup (tapered round vessels), tennis_ball/baseball
            // (balls within 5 mm of radius).
            lookalike_pairs: vec![[4, 5], [12, 8], [21, 22], [19, 27]],
            lookalike_share: 0.5,
            confidence_right: [0.85, 1.0],
            confidence_wrong: [0.5, 0.95],
        }
    }
}

impl CalibratedConfig {
    /// Checks every rate and range, naming the bad field.
    pub fn validate(&self) -> Result<(), PerceptionError> {
        for (field, v) in [
            ("calibrated.object_accuracy", self.object_accuracy),
            ("calibrated.weight_accuracy", self.weight_accuracy),
            ("calibrated.joint_accuracy", self.joint_accuracy),
            ("calibrated.lookalike_share", self.lookalike_share),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(bad_config(field, v, "[0, 1]"));
            }
        }
        let lo = (self.object_accuracy + self.weight_accuracy - 1.0).max(0.0);
        let hi = self.object_accuracy.min(self.weight_accuracy);
        if !(lo - 1e-12..=hi + 1e-12).contains(&self.joint_accuracy) {
            return Err(bad_config(
                "calibrated.joint_accuracy",
                self.joint_accuracy,
                &format!("[{lo}, {hi}] (max(0, a_o + a_w - 1) to min(a_o, a_w))"),
            ));
        }
        for (i, [a, b]) in self.lookalike_pairs.iter().enumerate() {
            if *a >= OBJECT_CLASSES || *b >= OBJECT_CLASSES || a == b {
                return Err(bad_config(
                    &format!("calibrated.lookalike_pairs[{i}]"),
                    format!("[{a}, {b}]"),
                    "two different object indices in [0, 33]",
                ));
            }
        }
        for (field, [lo, hi]) in [
            ("calibrated.confidence_right", self.confidence_right),
            ("calibrated.confidence_wrong", self.confidence_wrong),
        ] {
            if !(lo > 1.0 / 3.0 && lo <= hi && hi <= 1.0) {
                return Err(bad_config(
                    field,
                    format!("[{lo}, {hi}]"),
                    "1/3 < low <= high <= 1",
                ));
            }
        }
        Ok(())
    }

    fn lookalike_of(&self, object: usize) -> Option<usize> {
        self.lookalike_pairs.iter().find_map(|[a, b]| {
            if *a == object {
                Some(*b)
            } else if *b == object {
                Some(*a)
            } else {
                None
            }
        })
    }
}

/// The calibrated classifier: seeded, deterministic, driven by the truth.
#[derive(Clone, Debug)]
pub struct CalibratedClassifier {
    config: CalibratedConfig,
    rng: ChaCha8Rng,
    trial: Option<Posterior>,
}

impl CalibratedClassifier {
    /// A classifier with `config`, drawing from a generator seeded by `seed`.
    pub fn new(config: CalibratedConfig, seed: u64) -> Result<Self, PerceptionError> {
        config.validate()?;
        Ok(Self {
            config,
            rng: ChaCha8Rng::seed_from_u64(seed),
            trial: None,
        })
    }

    /// Starts a trial on an object whose truth is `truth` (only the simulator
    /// backend can know it): draws the trial's prediction, which every window
    /// until the next call gets.
    pub fn set_truth(&mut self, truth: Label) -> Result<(), PerceptionError> {
        let truth = Label::new(truth.object, truth.weight)?;
        self.trial = Some(self.draw(truth));
        Ok(())
    }

    /// Draws one prediction for an object whose truth is `truth` (checked by
    /// the caller).
    fn draw(&mut self, truth: Label) -> Posterior {
        let c = &self.config;
        let object_right = self.rng.random::<f64>() < c.object_accuracy;
        let weight_right_p = if object_right {
            if c.object_accuracy > 0.0 {
                c.joint_accuracy / c.object_accuracy
            } else {
                0.0
            }
        } else if c.object_accuracy < 1.0 {
            (c.weight_accuracy - c.joint_accuracy) / (1.0 - c.object_accuracy)
        } else {
            0.0
        };
        let weight_right = self.rng.random::<f64>() < weight_right_p.clamp(0.0, 1.0);
        let object_pred = if object_right {
            truth.object
        } else {
            match c.lookalike_of(truth.object) {
                Some(partner) if self.rng.random::<f64>() < c.lookalike_share => partner,
                _ => other_than(&mut self.rng, truth.object, OBJECT_CLASSES),
            }
        };
        let true_w = truth.weight.index();
        let weight_pred = if weight_right {
            true_w
        } else {
            other_than(&mut self.rng, true_w, WEIGHT_CLASSES)
        };
        let mut object = [0.0; OBJECT_CLASSES];
        let mut weight = [0.0; WEIGHT_CLASSES];
        let range_o = if object_right {
            c.confidence_right
        } else {
            c.confidence_wrong
        };
        let range_w = if weight_right {
            c.confidence_right
        } else {
            c.confidence_wrong
        };
        let conf_o = uniform(&mut self.rng, range_o);
        let conf_w = uniform(&mut self.rng, range_w);
        spread(&mut object, object_pred, truth.object, conf_o);
        spread(&mut weight, weight_pred, true_w, conf_w);
        Posterior { object, weight }
    }
}

impl ObjectClassifier for CalibratedClassifier {
    /// The current trial's prediction, whatever the window holds (its shape
    /// is still checked); an error before the first [`set_truth`](Self::set_truth).
    fn classify(&mut self, window: &Window) -> Result<Posterior, PerceptionError> {
        window.validate()?;
        self.trial.clone().ok_or(PerceptionError::NoGroundTruth)
    }
}

fn uniform(rng: &mut ChaCha8Rng, [lo, hi]: [f64; 2]) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

fn other_than(rng: &mut ChaCha8Rng, class: usize, k: usize) -> usize {
    let r = rng.random_range(0..k - 1);
    if r >= class {
        r + 1
    } else {
        r
    }
}

/// `confidence` on `predicted`; if it differs from `truth`, half the rest on
/// `truth`; the remainder spread evenly over the other classes.
fn spread(p: &mut [f64], predicted: usize, truth: usize, confidence: f64) {
    let k = p.len();
    let rest = 1.0 - confidence;
    if predicted == truth {
        p.fill(rest / (k - 1) as f64);
    } else {
        p.fill(rest / 2.0 / (k - 2) as f64);
        p[truth] = rest / 2.0;
    }
    p[predicted] = confidence;
}
