//! Training the learned classifier over in-memory windows: AdamW, loss
//! `1.0 * CE_obj + 0.5 * CE_w` (eq. 17), augmentation, per-epoch
//! validation and early stopping on the validation loss (the best epoch's
//! weights are kept).

use candle_core::{Tensor, Var};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::bad_config;
use crate::{
    AugmentationConfig, Batch, Label, LearnedClassifier, LearnedConfig, NormalisationStats,
    PerceptionError, Window,
};

/// Optimiser and schedule.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainingConfig {
    /// Most epochs to run.
    pub max_epochs: usize,
    /// Windows per optimiser step.
    pub batch_size: usize,
    /// AdamW learning rate (the peak of a cosine schedule).
    pub learning_rate: f64,
    /// With a cosine schedule, the rate the last epoch ends at (the rate
    /// falls from `learning_rate` along half a cosine over `max_epochs`);
    /// absent, the rate is constant.
    #[serde(default)]
    pub final_learning_rate: Option<f64>,
    /// AdamW decoupled weight decay.
    pub weight_decay: f64,
    /// Stop after this many epochs without a lower validation loss.
    pub patience_epochs: usize,
    /// Weight of the object cross-entropy, `lambda_obj` (paper: 1.0).
    pub object_loss_weight: f64,
    /// Weight of the weight-class cross-entropy, `lambda_w` (paper: 0.5).
    pub weight_loss_weight: f64,
    /// Seed of the initial weights, the shuffling and the augmentations.
    pub seed: u64,
}

impl Default for TrainingConfig {
    fn default() -> Self {
        Self {
            max_epochs: 60,
            batch_size: 32,
            learning_rate: 1e-3,
            final_learning_rate: None,
            weight_decay: 1e-2,
            patience_epochs: 8,
            object_loss_weight: 1.0,
            weight_loss_weight: 0.5,
            seed: 0,
        }
    }
}

impl TrainingConfig {
    /// Checks every field, naming the bad one.
    pub fn validate(&self) -> Result<(), PerceptionError> {
        if !(1..=100_000).contains(&self.max_epochs) {
            return Err(bad_config(
                "training.max_epochs",
                self.max_epochs,
                "[1, 100000]",
            ));
        }
        if !(1..=4096).contains(&self.batch_size) {
            return Err(bad_config(
                "training.batch_size",
                self.batch_size,
                "[1, 4096]",
            ));
        }
        if !(self.learning_rate > 0.0 && self.learning_rate <= 1.0) {
            return Err(bad_config(
                "training.learning_rate",
                self.learning_rate,
                "(0, 1]",
            ));
        }
        if let Some(lr) = self.final_learning_rate {
            if !(lr > 0.0 && lr <= self.learning_rate) {
                return Err(bad_config(
                    "training.final_learning_rate",
                    lr,
                    "(0, training.learning_rate]",
                ));
            }
        }
        if !(0.0..=1.0).contains(&self.weight_decay) {
            return Err(bad_config(
                "training.weight_decay",
                self.weight_decay,
                "[0, 1]",
            ));
        }
        if self.patience_epochs == 0 {
            return Err(bad_config(
                "training.patience_epochs",
                self.patience_epochs,
                "[1, inf)",
            ));
        }
        for (field, v) in [
            ("training.object_loss_weight", self.object_loss_weight),
            ("training.weight_loss_weight", self.weight_loss_weight),
        ] {
            if !(0.0..=100.0).contains(&v) {
                return Err(bad_config(field, v, "[0, 100]"));
            }
        }
        Ok(())
    }

    /// The learning rate of `epoch` (1-based): constant, or on the cosine
    /// from `learning_rate` at epoch 1 to `final_learning_rate` at
    /// `max_epochs`.
    pub fn learning_rate_at(&self, epoch: usize) -> f64 {
        match self.final_learning_rate {
            None => self.learning_rate,
            Some(end) if self.max_epochs > 1 => {
                let progress =
                    (epoch.clamp(1, self.max_epochs) - 1) as f64 / (self.max_epochs - 1) as f64;
                end + 0.5
                    * (self.learning_rate - end)
                    * (1.0 + (std::f64::consts::PI * progress).cos())
            }
            Some(_) => self.learning_rate,
        }
    }
}

/// A labelled window.
#[derive(Clone, Debug, PartialEq)]
pub struct Example {
    /// The window (raw, not normalised).
    pub window: Window,
    /// Its truth.
    pub label: Label,
}

/// Loss and accuracies over a data set.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Mean weighted loss per window.
    pub loss: f64,
    /// Share of windows whose object is right.
    pub object_accuracy: f64,
    /// Share whose weight class is right.
    pub weight_accuracy: f64,
    /// Share with both right.
    pub joint_accuracy: f64,
    /// How many windows.
    pub windows: usize,
}

/// One epoch's figures.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochReport {
    /// Epoch number, from 1.
    pub epoch: usize,
    /// Mean training loss over the epoch's steps (augmented data).
    pub train_loss: f64,
    /// Validation figures after the epoch.
    pub validation: Metrics,
}

/// What training gives.
#[derive(Debug)]
pub struct TrainingOutcome {
    /// The classifier with the best epoch's weights.
    pub classifier: LearnedClassifier,
    /// Every epoch run.
    pub epochs: Vec<EpochReport>,
    /// The epoch whose weights were kept.
    pub best_epoch: usize,
}

/// The weighted loss of a batch's logits against `labels`.
fn loss(
    classifier: &LearnedClassifier,
    batch: &Batch,
    labels: &[Label],
    config: &TrainingConfig,
) -> Result<(Tensor, Tensor, Tensor), PerceptionError> {
    let logits = classifier.forward(batch)?;
    let device = logits.object.device();
    let objects: Vec<u32> = labels.iter().map(|l| l.object as u32).collect();
    let weights: Vec<u32> = labels.iter().map(|l| l.weight.index() as u32).collect();
    let objects = Tensor::from_vec(objects, labels.len(), device)?;
    let weights = Tensor::from_vec(weights, labels.len(), device)?;
    let ce_object = candle_nn::loss::cross_entropy(&logits.object, &objects)?;
    let ce_weight = candle_nn::loss::cross_entropy(&logits.weight, &weights)?;
    let total =
        ((&ce_object * config.object_loss_weight)? + (&ce_weight * config.weight_loss_weight)?)?;
    Ok((total, logits.object, logits.weight))
}

/// Loss and accuracies of `classifier` on `data` (no augmentation), in
/// batches of `config.batch_size`.
pub fn evaluate(
    classifier: &LearnedClassifier,
    data: &[Example],
    config: &TrainingConfig,
) -> Result<Metrics, PerceptionError> {
    let mut sum_loss = 0.0;
    let (mut object, mut weight, mut joint) = (0usize, 0usize, 0usize);
    for chunk in data.chunks(config.batch_size.max(1)) {
        let windows: Vec<&Window> = chunk.iter().map(|e| &e.window).collect();
        let labels: Vec<Label> = chunk.iter().map(|e| e.label).collect();
        let batch = classifier.batch(&windows)?;
        let (total, o, w) = loss(classifier, &batch, &labels, config)?;
        sum_loss += total.to_scalar::<f32>()? as f64 * chunk.len() as f64;
        let o = o.argmax(1)?.to_vec1::<u32>()?;
        let w = w.argmax(1)?.to_vec1::<u32>()?;
        for ((po, pw), l) in o.iter().zip(&w).zip(&labels) {
            let ok_o = *po as usize == l.object;
            let ok_w = *pw as usize == l.weight.index();
            object += ok_o as usize;
            weight += ok_w as usize;
            joint += (ok_o && ok_w) as usize;
        }
    }
    let n = data.len().max(1) as f64;
    Ok(Metrics {
        loss: sum_loss / n,
        object_accuracy: object as f64 / n,
        weight_accuracy: weight as f64 / n,
        joint_accuracy: joint as f64 / n,
        windows: data.len(),
    })
}

/// Trains a classifier of architecture `architecture` on `train`,
/// validating on `validation` after every epoch and stopping when the
/// validation loss has not improved for `patience_epochs`. The
/// normalisation statistics are fitted on `train`. `on_epoch` sees each
/// epoch's report (progress bars, logs).
pub fn train(
    architecture: &LearnedConfig,
    augmentation: &AugmentationConfig,
    config: &TrainingConfig,
    train: &[Example],
    validation: &[Example],
    mut on_epoch: impl FnMut(&EpochReport),
) -> Result<TrainingOutcome, PerceptionError> {
    train_with_checkpoints(
        architecture,
        augmentation,
        config,
        train.to_vec(),
        validation,
        |report, _| on_epoch(report),
    )
}

/// [`train`], with `on_epoch` also seeing the classifier as it is after
/// each epoch (to save a checkpoint when the validation loss improved). It
/// takes the training examples and normalises them in place, so a large set
/// is held once, not twice (raw and normalised).
pub fn train_with_checkpoints(
    architecture: &LearnedConfig,
    augmentation: &AugmentationConfig,
    config: &TrainingConfig,
    mut train: Vec<Example>,
    validation: &[Example],
    mut on_epoch: impl FnMut(&EpochReport, &LearnedClassifier),
) -> Result<TrainingOutcome, PerceptionError> {
    config.validate()?;
    augmentation.validate()?;
    architecture.validate()?;
    if train.is_empty() || validation.is_empty() {
        return Err(PerceptionError::BadInput {
            what: "training data".into(),
            reason: format!(
                "{} training and {} validation windows; both must be non-empty",
                train.len(),
                validation.len()
            ),
        });
    }
    let stats = NormalisationStats::fit(train.iter().map(|e| &e.window))?;
    let classifier = LearnedClassifier::new(architecture.clone(), stats.clone(), config.seed)?;
    for e in &mut train {
        e.window = stats.apply(&e.window)?;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed ^ 0x5eed_a11f_8fdf_a142);
    let vars: Vec<Var> = sorted_vars(&classifier);
    let mut optimiser = AdamW::new(
        vars.clone(),
        ParamsAdamW {
            lr: config.learning_rate,
            weight_decay: config.weight_decay,
            ..ParamsAdamW::default()
        },
    )?;
    let mut epochs = Vec::new();
    let mut best: Option<(f64, usize, Vec<Tensor>)> = None;
    let mut order: Vec<usize> = (0..train.len()).collect();
    for epoch in 1..=config.max_epochs {
        optimiser.set_learning_rate(config.learning_rate_at(epoch));
        for i in (1..order.len()).rev() {
            order.swap(i, rng.random_range(0..=i));
        }
        let mut loss_sum = 0.0;
        let mut steps = 0;
        for chunk in order.chunks(config.batch_size) {
            let mut windows: Vec<Window> = chunk.iter().map(|&i| train[i].window.clone()).collect();
            for w in &mut windows {
                augmentation.apply(w, &mut rng);
            }
            let refs: Vec<&Window> = windows.iter().collect();
            let labels: Vec<Label> = chunk.iter().map(|&i| train[i].label).collect();
            let batch = Batch::new(&refs, architecture, &candle_core::Device::Cpu)?;
            let (total, _, _) = loss(&classifier, &batch, &labels, config)?;
            optimiser.backward_step(&total)?;
            loss_sum += total.to_scalar::<f32>()? as f64;
            steps += 1;
        }
        let validation = evaluate(&classifier, validation, config)?;
        let report = EpochReport {
            epoch,
            train_loss: loss_sum / steps as f64,
            validation,
        };
        on_epoch(&report, &classifier);
        epochs.push(report);
        let improved = best.as_ref().is_none_or(|(l, _, _)| validation.loss < *l);
        if improved {
            let snapshot = vars
                .iter()
                .map(|v| v.as_tensor().copy())
                .collect::<Result<Vec<_>, _>>()?;
            best = Some((validation.loss, epoch, snapshot));
        } else if best
            .as_ref()
            .is_some_and(|(_, e, _)| epoch - e >= config.patience_epochs)
        {
            break;
        }
    }
    let (_, best_epoch, snapshot) = best.expect("at least one epoch ran");
    for (v, t) in vars.iter().zip(snapshot) {
        v.set(&t)?;
    }
    Ok(TrainingOutcome {
        classifier,
        epochs,
        best_epoch,
    })
}

/// The classifier's variables in name order, so that the optimiser's
/// bookkeeping does not depend on hash-map order.
fn sorted_vars(classifier: &LearnedClassifier) -> Vec<Var> {
    let data = classifier
        .varmap()
        .data()
        .lock()
        .expect("variable map lock");
    let mut named: Vec<(&String, &Var)> = data.iter().collect();
    named.sort_by(|a, b| a.0.cmp(b.0));
    named.into_iter().map(|(_, v)| v.clone()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cosine_schedule_runs_from_the_peak_to_the_final_rate() {
        let config = TrainingConfig {
            max_epochs: 5,
            learning_rate: 3e-3,
            final_learning_rate: Some(1e-4),
            ..TrainingConfig::default()
        };
        config.validate().unwrap();
        let rates: Vec<f64> = (1..=5).map(|e| config.learning_rate_at(e)).collect();
        assert_eq!(rates[0], 3e-3);
        assert!((rates[4] - 1e-4).abs() < 1e-12, "{rates:?}");
        // Halfway along the cosine: the mean of the two.
        assert!((rates[2] - 0.5 * (3e-3 + 1e-4)).abs() < 1e-12, "{rates:?}");
        assert!(rates.windows(2).all(|w| w[1] < w[0]), "{rates:?}");
        let constant = TrainingConfig::default();
        assert_eq!(constant.learning_rate_at(7), constant.learning_rate);
        let bad = TrainingConfig {
            final_learning_rate: Some(1.0),
            ..TrainingConfig::default()
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("training.final_learning_rate"), "{e}");
    }
}
