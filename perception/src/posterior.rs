//! One window's classifier output: a distribution over objects and one over
//! weights.

use crate::{PerceptionError, OBJECT_CLASSES, WEIGHT_CLASSES};

/// The two distributions a classifier gives for one window (softmax of the
/// two heads).
#[derive(Clone, Debug, PartialEq)]
pub struct Posterior {
    /// Probability of each object class, sums to 1.
    pub object: [f64; OBJECT_CLASSES],
    /// Probability of each weight class (index order of
    /// [`WeightClass::ALL`](crate::WeightClass::ALL)), sums to 1.
    pub weight: [f64; WEIGHT_CLASSES],
}

/// The most probable class of a distribution and its probability, the
/// paper's confidence (maximum softmax probability).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArgMax {
    /// Class index; on equal probabilities, the lowest index.
    pub class: usize,
    /// Its probability.
    pub confidence: f64,
}

/// The argmax of `p` (lowest index on ties); `p` is one of the crate's
/// fixed-size distributions, never empty.
pub(crate) fn argmax(p: &[f64]) -> ArgMax {
    let mut best = ArgMax {
        class: 0,
        confidence: p[0],
    };
    for (i, &v) in p.iter().enumerate().skip(1) {
        if v > best.confidence {
            best = ArgMax {
                class: i,
                confidence: v,
            };
        }
    }
    best
}

impl Posterior {
    /// A posterior from two probability vectors, checking that each is
    /// finite, non-negative and sums to 1 within 1e-6.
    pub fn new(
        object: [f64; OBJECT_CLASSES],
        weight: [f64; WEIGHT_CLASSES],
    ) -> Result<Self, PerceptionError> {
        check_distribution("posterior.object", &object)?;
        check_distribution("posterior.weight", &weight)?;
        Ok(Self { object, weight })
    }

    /// A posterior from the two heads' logits (softmax of each).
    pub fn from_logits(object: &[f32], weight: &[f32]) -> Result<Self, PerceptionError> {
        let mut o = [0.0; OBJECT_CLASSES];
        let mut w = [0.0; WEIGHT_CLASSES];
        softmax_into("object logits", object, &mut o)?;
        softmax_into("weight logits", weight, &mut w)?;
        Ok(Self {
            object: o,
            weight: w,
        })
    }

    /// The most probable object and its probability.
    pub fn object_argmax(&self) -> ArgMax {
        argmax(&self.object)
    }

    /// The most probable weight class index and its probability.
    pub fn weight_argmax(&self) -> ArgMax {
        argmax(&self.weight)
    }
}

fn softmax_into(what: &str, logits: &[f32], out: &mut [f64]) -> Result<(), PerceptionError> {
    crate::error::check_slice(what, logits, out.len())?;
    let max = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64;
    let mut sum = 0.0;
    for (o, &l) in out.iter_mut().zip(logits) {
        *o = (l as f64 - max).exp();
        sum += *o;
    }
    for o in out.iter_mut() {
        *o /= sum;
    }
    Ok(())
}

pub(crate) fn check_distribution(what: &str, p: &[f64]) -> Result<(), PerceptionError> {
    for (i, &v) in p.iter().enumerate() {
        crate::error::check_finite(|| format!("{what}[{i}]"), v)?;
        if v < 0.0 {
            return Err(PerceptionError::BadInput {
                what: format!("{what}[{i}]"),
                reason: format!("probability {v} is negative"),
            });
        }
    }
    let s: f64 = p.iter().sum();
    if (s - 1.0).abs() > 1e-6 {
        return Err(PerceptionError::BadInput {
            what: what.to_string(),
            reason: format!("probabilities sum to {s}, not 1"),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn softmax_of_logits_and_argmax_ties() {
        let mut o = [0.0f32; OBJECT_CLASSES];
        o[3] = 2.0;
        let w = [0.0f32, 1.0, 1.0, 0.0];
        let p = Posterior::from_logits(&o, &w).unwrap();
        let e2 = 2f64.exp();
        assert!((p.object[3] - e2 / (e2 + 33.0)).abs() < 1e-12);
        assert_eq!(p.object_argmax().class, 3);
        // Equal probabilities: the lowest index wins.
        assert_eq!(p.weight_argmax().class, 1);
        let mut bad = w;
        bad[0] = f32::NAN;
        assert!(matches!(
            Posterior::from_logits(&o, &bad),
            Err(PerceptionError::NonFinite { .. })
        ));
        assert!(matches!(
            Posterior::from_logits(&o[..5], &w),
            Err(PerceptionError::WrongShape { .. })
        ));
    }
}
