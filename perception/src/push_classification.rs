//! One push, end to end: cut its frames into windows from the contact
//! onset, classify each, vote.

use crate::{
    contact_onset, majority_vote, Availability, ContactConfig, FrameFeatures, ObjectClassifier,
    PerceptionError, Posterior, VoteOutcome, Window, WindowingConfig, CELLS,
};

/// What one push gives: every window's posterior, in order, and their vote.
#[derive(Clone, Debug, PartialEq)]
pub struct PushClassification {
    /// One posterior per window (empty when the push was shorter than `T`).
    pub posteriors: Vec<Posterior>,
    /// Their majority vote.
    pub vote: VoteOutcome,
}

/// Classifies the frames of one push with `classifier`: windows of
/// `windowing` from the contact onset ([`contact_onset`] with `contact`),
/// each with `hand_mask` and `availability`, then the majority vote. A push
/// shorter than one window from its onset gives [`VoteOutcome::NoWindows`].
pub fn classify_push(
    classifier: &mut dyn ObjectClassifier,
    frames: &[FrameFeatures],
    hand_mask: [bool; CELLS],
    availability: Availability,
    windowing: &WindowingConfig,
    contact: &ContactConfig,
) -> Result<PushClassification, PerceptionError> {
    windowing.validate()?;
    let frames = &frames[contact_onset(frames, contact)..];
    let windows = windowing
        .windows(frames)
        .map(|w| Window::from_frames(w, hand_mask, availability))
        .collect::<Result<Vec<_>, _>>()?;
    let posteriors = classifier.classify_all(&windows)?;
    let vote = majority_vote(&posteriors);
    Ok(PushClassification { posteriors, vote })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CalibratedClassifier, CalibratedConfig, Label, WeightClass};

    /// `frames` of every cell, all modalities, the default windowing and
    /// contact thresholds, through `classifier`.
    fn classify(c: &mut CalibratedClassifier, frames: &[FrameFeatures]) -> PushClassification {
        classify_push(
            c,
            frames,
            [true; CELLS],
            Availability::all(),
            &WindowingConfig::default(),
            &ContactConfig::default(),
        )
        .unwrap()
    }

    #[test]
    fn a_push_is_windowed_classified_and_voted() {
        let mut c = CalibratedClassifier::new(CalibratedConfig::default(), 1).unwrap();
        c.set_truth(Label::new(5, WeightClass::Medium).unwrap())
            .unwrap();
        let frames = vec![FrameFeatures::default(); 200];
        let r = classify(&mut c, &frames);
        assert_eq!(r.posteriors.len(), 3);
        let v = r.vote.vote().unwrap();
        assert_eq!((v.object.votes, v.object.windows), (3, 3));
        let short = classify(&mut c, &frames[..99]);
        assert_eq!(short.vote, VoteOutcome::NoWindows);
        assert!(short.posteriors.is_empty());
        // 200 frames, the skin first feels something at frame 120: the 80
        // frames from there are shorter than a window.
        let mut late = frames.clone();
        late[120].raw_skin[CELLS] = 1.0;
        let r = classify(&mut c, &late);
        assert_eq!(r.vote, VoteOutcome::NoWindows, "windows start at the onset");
    }
}
