//! Majority vote over the windows of one push (paper Sec. III-B b).
//!
//! Each window votes for its most probable object and, separately, its most
//! probable weight class (the two heads are voted independently). The class
//! with the most votes wins. **Ties**: among the classes with the most
//! votes, the one whose voters are more confident on average wins; if that
//! is equal too, the lowest class index. The vote's confidence is the mean
//! maximum softmax probability of the windows that voted for the winner, so
//! a 2-to-1 vote of two 0.95 windows has confidence 0.95, not 2/3.

use crate::posterior::argmax;
use crate::{Posterior, OBJECT_CLASSES, WEIGHT_CLASSES};

/// The outcome of one head's vote.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClassVote {
    /// The winning class index.
    pub class: usize,
    /// Mean maximum softmax probability of the windows that voted for it.
    pub confidence: f64,
    /// How many windows voted for it.
    pub votes: usize,
    /// How many windows voted in all.
    pub windows: usize,
}

/// Both heads' votes for one push.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vote {
    /// The object vote.
    pub object: ClassVote,
    /// The weight vote (index order of [`crate::WeightClass::ALL`]).
    pub weight: ClassVote,
}

/// What a push's windows give.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VoteOutcome {
    /// The trajectory was shorter than one window: nothing to vote on.
    NoWindows,
    /// The vote.
    Decided(Vote),
}

impl VoteOutcome {
    /// The vote, if there was one.
    pub fn vote(&self) -> Option<&Vote> {
        match self {
            Self::NoWindows => None,
            Self::Decided(v) => Some(v),
        }
    }
}

/// The majority vote of the windows' posteriors (see the module doc for the
/// tie rule and the confidence).
pub fn majority_vote(posteriors: &[Posterior]) -> VoteOutcome {
    if posteriors.is_empty() {
        return VoteOutcome::NoWindows;
    }
    let object = vote_head::<OBJECT_CLASSES>(posteriors.iter().map(|p| &p.object[..]));
    let weight = vote_head::<WEIGHT_CLASSES>(posteriors.iter().map(|p| &p.weight[..]));
    VoteOutcome::Decided(Vote { object, weight })
}

fn vote_head<'a, const K: usize>(dists: impl Iterator<Item = &'a [f64]>) -> ClassVote {
    let mut votes = [0usize; K];
    let mut confidence_sum = [0.0f64; K];
    let mut windows = 0;
    for d in dists {
        let a = argmax(d);
        votes[a.class] += 1;
        confidence_sum[a.class] += a.confidence;
        windows += 1;
    }
    let mut best = 0;
    for c in 1..K {
        let better = votes[c] > votes[best]
            || (votes[c] == votes[best]
                && votes[c] > 0
                && confidence_sum[c] / votes[c] as f64 > confidence_sum[best] / votes[best] as f64);
        if better {
            best = c;
        }
    }
    ClassVote {
        class: best,
        confidence: confidence_sum[best] / votes[best] as f64,
        votes: votes[best],
        windows,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A posterior with `p_obj` on object `o` and `p_w` on weight `w`, the
    /// rest spread evenly.
    fn post(o: usize, p_obj: f64, w: usize, p_w: f64) -> Posterior {
        let mut object = [(1.0 - p_obj) / (OBJECT_CLASSES - 1) as f64; OBJECT_CLASSES];
        object[o] = p_obj;
        let mut weight = [(1.0 - p_w) / (WEIGHT_CLASSES - 1) as f64; WEIGHT_CLASSES];
        weight[w] = p_w;
        Posterior::new(object, weight).unwrap()
    }

    #[test]
    fn no_windows_no_vote() {
        assert_eq!(majority_vote(&[]), VoteOutcome::NoWindows);
        assert!(majority_vote(&[]).vote().is_none());
    }

    #[test]
    fn one_window_is_its_own_vote() {
        let v = *majority_vote(&[post(5, 0.8, 2, 0.6)]).vote().unwrap();
        assert_eq!(v.object.class, 5);
        assert!((v.object.confidence - 0.8).abs() < 1e-12);
        assert_eq!((v.object.votes, v.object.windows), (1, 1));
        assert_eq!(v.weight.class, 2);
        assert!((v.weight.confidence - 0.6).abs() < 1e-12);
    }

    #[test]
    fn majority_wins_and_keeps_its_own_confidence() {
        let v = *majority_vote(&[
            post(5, 0.9, 1, 0.7),
            post(7, 0.99, 1, 0.5),
            post(5, 0.7, 3, 0.9),
        ])
        .vote()
        .unwrap();
        assert_eq!(v.object.class, 5);
        assert!(
            (v.object.confidence - 0.8).abs() < 1e-12,
            "mean of 0.9 and 0.7"
        );
        assert_eq!((v.object.votes, v.object.windows), (2, 3));
        assert_eq!(v.weight.class, 1);
        assert!((v.weight.confidence - 0.6).abs() < 1e-12);
    }

    #[test]
    fn ties_go_to_the_more_confident_then_the_lower_index() {
        let v = *majority_vote(&[post(9, 0.6, 0, 0.5), post(4, 0.9, 2, 0.5)])
            .vote()
            .unwrap();
        assert_eq!(v.object.class, 4, "1-1 tie: higher mean confidence");
        assert_eq!(
            v.weight.class, 0,
            "1-1 tie at equal confidence: lower index"
        );
        let v = *majority_vote(&[post(9, 0.6, 3, 0.8), post(4, 0.6, 1, 0.8)])
            .vote()
            .unwrap();
        assert_eq!(v.object.class, 4);
        assert_eq!(v.weight.class, 1);
    }
}
