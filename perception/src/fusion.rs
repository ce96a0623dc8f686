//! Combining the evidence of several pushes at one object.
//!
//! Two rules, chosen by value ([`FusionRule`]):
//! - [`FusionRule::MaxConfidence`], the paper's: keep the push whose vote is
//!   most confident (object confidence; on equal confidence the earlier push);
//! - [`FusionRule::Fused`]: treat the given posteriors as independent
//!   evidence and multiply them (the mission gives one per push, the mean
//!   of its windows': the overlapping windows of one push are not
//!   independent). With `p_i(c)` posterior `i` of
//!   `n` and `pi(c)` the class prior the classifier was trained under,
//!   `p(c | all) ~ pi(c)^(1 - n) * prod_i p_i(c)` (each window's posterior is
//!   `~ pi(c) p(x_i | c)`; the prior is counted once). Probabilities are
//!   floored at `probability_floor` first, so that one window's near-zero
//!   cannot veto a class all the others support.

use serde::{Deserialize, Serialize};

use crate::error::bad_config;
use crate::posterior::check_distribution;
use crate::{ArgMax, Label, PerceptionError, Posterior, Vote, OBJECT_CLASSES, WEIGHT_CLASSES};

/// Which rule combines several pushes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FusionRule {
    /// The paper's rule: the most confident push's vote.
    MaxConfidence,
    /// The product of independent posteriors (see the module doc).
    Fused,
}

/// Parameters of the fused rule.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FusionConfig {
    /// The rule the mission uses.
    pub rule: FusionRule,
    /// Probabilities below this are raised to it before multiplying, in
    /// `(0, 0.01]`.
    pub probability_floor: f64,
    /// Object class prior the classifier was trained under; empty means
    /// the learned model's saved training prior (its `classifier.json`,
    /// [`FusionConfig::adopt_training_prior`]) or, without one, uniform.
    #[serde(default)]
    pub object_prior: Vec<f64>,
    /// Weight class prior; empty as for `object_prior`.
    #[serde(default)]
    pub weight_prior: Vec<f64>,
}

impl Default for FusionConfig {
    fn default() -> Self {
        Self {
            rule: FusionRule::MaxConfidence,
            probability_floor: 1e-4,
            object_prior: Vec::new(),
            weight_prior: Vec::new(),
        }
    }
}

impl FusionConfig {
    /// Takes `prior` as the classes' training prior for each head whose
    /// configured prior is empty (a configured prior is kept: it was
    /// written on purpose).
    pub fn adopt_training_prior(&mut self, prior: &ClassPrior) {
        if self.object_prior.is_empty() {
            self.object_prior = prior.object.clone();
        }
        if self.weight_prior.is_empty() {
            self.weight_prior = prior.weight.clone();
        }
    }

    /// Checks the floor and that each prior is empty or a distribution of the
    /// right length.
    pub fn validate(&self) -> Result<(), PerceptionError> {
        if !(self.probability_floor > 0.0 && self.probability_floor <= 0.01) {
            return Err(bad_config(
                "fusion.probability_floor",
                self.probability_floor,
                "(0, 0.01]",
            ));
        }
        for (field, prior, k) in [
            ("fusion.object_prior", &self.object_prior, OBJECT_CLASSES),
            ("fusion.weight_prior", &self.weight_prior, WEIGHT_CLASSES),
        ] {
            if !prior.is_empty() {
                check_prior(field, prior, k, &format!("empty or {k} entries"))?;
            }
        }
        Ok(())
    }
}

/// Checks that `prior` is a distribution over `k` classes, every entry
/// above zero; `field` names it in errors, `allowed` the lengths allowed.
fn check_prior(field: &str, prior: &[f64], k: usize, allowed: &str) -> Result<(), PerceptionError> {
    if prior.len() != k {
        return Err(bad_config(
            field,
            format!("{} entries", prior.len()),
            allowed,
        ));
    }
    check_distribution(field, prior)?;
    if prior.iter().any(|&p| p <= 0.0) {
        return Err(bad_config(field, "an entry <= 0", "every entry > 0"));
    }
    Ok(())
}

/// The class frequencies a classifier was trained under: its posteriors
/// carry them, `p(c | x) ~ pi(c) p(x | c)`, so the fused rule must count
/// them once and not once per push ([`fuse`]). Saved with a learned model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassPrior {
    /// Share of the training windows of each object class (34).
    pub object: Vec<f64>,
    /// Share of each weight class (4).
    pub weight: Vec<f64>,
}

impl ClassPrior {
    /// The frequencies of `labels` (one per training window), each class
    /// counted once more than it occurs (add-one smoothing: a class the
    /// training set lacks keeps a prior above zero). `None` for no labels.
    pub fn of_labels<'a>(labels: impl IntoIterator<Item = &'a Label>) -> Option<Self> {
        let mut object = vec![1.0; OBJECT_CLASSES];
        let mut weight = vec![1.0; WEIGHT_CLASSES];
        let mut n = 0usize;
        for l in labels {
            object[l.object] += 1.0;
            weight[l.weight.index()] += 1.0;
            n += 1;
        }
        if n == 0 {
            return None;
        }
        let normalise = |v: &mut Vec<f64>| {
            let sum: f64 = v.iter().sum();
            v.iter_mut().for_each(|x| *x /= sum);
        };
        normalise(&mut object);
        normalise(&mut weight);
        Some(Self { object, weight })
    }

    /// Checks both heads' lengths and that each is a distribution with
    /// every entry above zero; `what` names the field in errors
    /// (`what.object`, `what.weight`).
    pub fn validate(&self, what: &str) -> Result<(), PerceptionError> {
        let allowed = |k: usize| format!("{k} entries");
        check_prior(
            &format!("{what}.object"),
            &self.object,
            OBJECT_CLASSES,
            &allowed(OBJECT_CLASSES),
        )?;
        check_prior(
            &format!("{what}.weight"),
            &self.weight,
            WEIGHT_CLASSES,
            &allowed(WEIGHT_CLASSES),
        )
    }
}

/// The fused estimate over all windows of all pushes.
#[derive(Clone, Debug, PartialEq)]
pub struct FusedEstimate {
    /// The fused distributions.
    pub posterior: Posterior,
    /// The most probable object and its fused probability.
    pub object: ArgMax,
    /// The most probable weight class and its fused probability.
    pub weight: ArgMax,
    /// How many windows went in.
    pub windows: usize,
}

/// The paper's rule: the vote with the highest object confidence (the
/// earlier one on equal confidence); `None` when there is no vote.
pub fn max_confidence(votes: &[Vote]) -> Option<Vote> {
    let mut best: Option<Vote> = None;
    for v in votes {
        if best.is_none_or(|b| v.object.confidence > b.object.confidence) {
            best = Some(*v);
        }
    }
    best
}

/// The fused rule over independent posteriors (the mission: one per push);
/// `None` when there is none.
pub fn fuse(
    posteriors: &[Posterior],
    config: &FusionConfig,
) -> Result<Option<FusedEstimate>, PerceptionError> {
    config.validate()?;
    for (i, p) in posteriors.iter().enumerate() {
        check_distribution(&format!("posteriors[{i}].object"), &p.object)?;
        check_distribution(&format!("posteriors[{i}].weight"), &p.weight)?;
    }
    if posteriors.is_empty() {
        return Ok(None);
    }
    let mut object = [0.0; OBJECT_CLASSES];
    let mut weight = [0.0; WEIGHT_CLASSES];
    fuse_head(
        posteriors.iter().map(|p| &p.object[..]),
        &config.object_prior,
        config.probability_floor,
        &mut object,
    );
    fuse_head(
        posteriors.iter().map(|p| &p.weight[..]),
        &config.weight_prior,
        config.probability_floor,
        &mut weight,
    );
    let posterior = Posterior { object, weight };
    Ok(Some(FusedEstimate {
        object: posterior.object_argmax(),
        weight: posterior.weight_argmax(),
        posterior,
        windows: posteriors.len(),
    }))
}

fn fuse_head<'a>(
    dists: impl Iterator<Item = &'a [f64]>,
    prior: &[f64],
    floor: f64,
    out: &mut [f64],
) {
    let k = out.len();
    let mut n = 0usize;
    let mut log = vec![0.0; k];
    for d in dists {
        for (l, &p) in log.iter_mut().zip(d) {
            *l += p.max(floor).ln();
        }
        n += 1;
    }
    if !prior.is_empty() {
        for (l, &p) in log.iter_mut().zip(prior) {
            *l += (1.0 - n as f64) * p.ln();
        }
    }
    let max = log.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut sum = 0.0;
    for (o, l) in out.iter_mut().zip(&log) {
        *o = (l - max).exp();
        sum += *o;
    }
    for o in out.iter_mut() {
        *o /= sum;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{majority_vote, VoteOutcome};

    fn post(o: usize, p_obj: f64) -> Posterior {
        let mut object = [(1.0 - p_obj) / (OBJECT_CLASSES - 1) as f64; OBJECT_CLASSES];
        object[o] = p_obj;
        Posterior::new(object, [0.25; WEIGHT_CLASSES]).unwrap()
    }

    #[test]
    fn max_confidence_keeps_the_most_confident_push() {
        let votes: Vec<Vote> = [post(1, 0.6), post(2, 0.95), post(3, 0.95)]
            .iter()
            .map(|p| match majority_vote(std::slice::from_ref(p)) {
                VoteOutcome::Decided(v) => v,
                VoteOutcome::NoWindows => unreachable!(),
            })
            .collect();
        assert_eq!(
            max_confidence(&votes).unwrap().object.class,
            2,
            "earlier on ties"
        );
        assert!(max_confidence(&[]).is_none());
    }

    #[test]
    fn product_of_posteriors_by_hand() {
        // Two classes carry the mass; everything else equal. Windows say
        // (0.6 on 1) and (0.5 on 2); with a uniform prior the fused odds of
        // class 1 over class 2 are (0.6 * r2) / (r1 * 0.5) where r are the
        // off-class shares.
        let a = post(1, 0.6);
        let b = post(2, 0.5);
        let f = fuse(&[a.clone(), b.clone()], &FusionConfig::default())
            .unwrap()
            .unwrap();
        let expected_ratio = (a.object[1] * b.object[1]) / (a.object[2] * b.object[2]);
        assert!((f.posterior.object[1] / f.posterior.object[2] - expected_ratio).abs() < 1e-9);
        assert_eq!(f.object.class, 1);
        assert_eq!(f.windows, 2);
        let s: f64 = f.posterior.object.iter().sum();
        assert!((s - 1.0).abs() < 1e-12);
        // Repeated weak evidence accumulates: three 0.3 windows fuse to more than 0.3.
        let f = fuse(
            &[post(7, 0.3), post(7, 0.3), post(7, 0.3)],
            &FusionConfig::default(),
        )
        .unwrap()
        .unwrap();
        let r: f64 = 0.3 / (0.7 / 33.0);
        let expected = r.powi(3) / (r.powi(3) + 33.0);
        assert!(
            (f.object.confidence - expected).abs() < 1e-9,
            "{}",
            f.object.confidence
        );
        assert!(f.object.confidence > 0.98);
        assert!(fuse(&[], &FusionConfig::default()).unwrap().is_none());
    }

    #[test]
    fn the_training_prior_is_the_smoothed_label_frequencies() {
        use crate::WeightClass;
        let can = Label::new(3, WeightClass::Light).unwrap();
        let mug = Label::new(5, WeightClass::Heavy).unwrap();
        let prior = ClassPrior::of_labels(&[can, can, can, mug]).unwrap();
        // 34 + 4 object counts: class 3 has 1 + 3, class 5 has 1 + 1.
        assert!((prior.object[3] - 4.0 / 38.0).abs() < 1e-12);
        assert!((prior.object[5] - 2.0 / 38.0).abs() < 1e-12);
        assert!((prior.object[0] - 1.0 / 38.0).abs() < 1e-12);
        // 4 + 4 weight counts: light 1 + 3, heavy 1 + 1, none 1.
        assert!((prior.weight[WeightClass::Light.index()] - 4.0 / 8.0).abs() < 1e-12);
        assert!((prior.weight[WeightClass::Heavy.index()] - 2.0 / 8.0).abs() < 1e-12);
        prior.validate("training_prior").unwrap();
        assert!(ClassPrior::of_labels(&[]).is_none());
        let short = ClassPrior {
            object: vec![1.0],
            weight: prior.weight.clone(),
        };
        assert!(short
            .validate("training_prior")
            .unwrap_err()
            .to_string()
            .contains("training_prior"));
        // A configured prior wins over the model's; an empty one adopts it.
        let mut config = FusionConfig {
            weight_prior: vec![0.25; WEIGHT_CLASSES],
            ..FusionConfig::default()
        };
        config.adopt_training_prior(&prior);
        assert_eq!(config.object_prior, prior.object);
        assert_eq!(config.weight_prior, vec![0.25; WEIGHT_CLASSES]);
    }

    #[test]
    fn a_prior_the_pushes_share_is_not_multiplied_by_their_number() {
        // The can is 30 % of the training windows, the other 33 classes
        // share the rest. Six pushes each give the can and the mug 0.3:
        // the can's 0.3 is no more than its prior share, the mug's is 14
        // times its. Assuming a uniform prior (the prior counted once per
        // push) the two stay level; with the training prior counted once
        // the mug wins.
        let mut prior = vec![0.7 / 33.0; OBJECT_CLASSES];
        prior[3] = 0.3;
        let mut p = [0.4 / 32.0; OBJECT_CLASSES];
        p[3] = 0.3;
        p[5] = 0.3;
        let push = Posterior::new(p, [0.25; WEIGHT_CLASSES]).unwrap();
        let pushes = vec![push; 6];
        let uniform = fuse(&pushes, &FusionConfig::default()).unwrap().unwrap();
        assert!((uniform.posterior.object[3] - uniform.posterior.object[5]).abs() < 1e-12);
        let config = FusionConfig {
            object_prior: prior.clone(),
            ..FusionConfig::default()
        };
        let f = fuse(&pushes, &config).unwrap().unwrap();
        assert_eq!(f.object.class, 5);
        // Odds mug : can = (pi_mug / pi_can)^(1 - n) = (pi_can / pi_mug)^5.
        let odds = f.posterior.object[5] / f.posterior.object[3];
        assert!((odds - (prior[3] / prior[5]).powi(5)).abs() / odds < 1e-9);
    }

    #[test]
    fn a_non_uniform_prior_is_counted_once() {
        let mut prior = vec![0.5 / 33.0; OBJECT_CLASSES];
        prior[0] = 0.5;
        let config = FusionConfig {
            rule: FusionRule::Fused,
            object_prior: prior,
            ..FusionConfig::default()
        };
        config.validate().unwrap();
        // One window: the fused posterior is the window's posterior itself.
        let p = post(4, 0.7);
        let f = fuse(std::slice::from_ref(&p), &config).unwrap().unwrap();
        for (x, y) in f.posterior.object.iter().zip(&p.object) {
            assert!((x - y).abs() < 1e-12);
        }
        let bad = FusionConfig {
            object_prior: vec![1.0],
            ..FusionConfig::default()
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("fusion.object_prior"));
    }
}
