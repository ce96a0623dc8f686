//! The frames a push or a squeeze records for classification (eq. 1 per
//! frame), with the hand mask and the time span.

use handsight_perception::{frame_features, FrameFeatures, RepresentationConfig, CELLS};
use handsight_robot::{Hand, Observation, PerHand};

use crate::mission::MissionError;

/// A recorded trajectory of one hand (a push) or both (verification).
#[derive(Clone, Debug)]
pub struct Trajectory {
    hands: PerHand<bool>,
    frames: Vec<FrameFeatures>,
    mask: [bool; CELLS],
    start_time_s: Option<f64>,
    end_time_s: f64,
}

impl Trajectory {
    /// An empty trajectory of the hands marked `true`.
    pub fn new(hands: PerHand<bool>) -> Self {
        Self {
            hands,
            frames: Vec::new(),
            mask: [false; CELLS],
            start_time_s: None,
            end_time_s: 0.0,
        }
    }

    /// Appends one frame.
    pub fn record(
        &mut self,
        obs: &Observation,
        representation: &RepresentationConfig,
    ) -> Result<(), MissionError> {
        let hands = PerHand::from_fn(|h| self.hands[h].then(|| &obs.hands[h]));
        let (features, mask) = frame_features(hands, representation)?;
        self.frames.push(features);
        self.mask = mask;
        self.start_time_s.get_or_insert(obs.time_s);
        self.end_time_s = obs.time_s;
        Ok(())
    }

    /// The frames, oldest first.
    pub fn frames(&self) -> &[FrameFeatures] {
        &self.frames
    }

    /// Which of the 88 points are active (the recorded hands' 44 each).
    pub fn hand_mask(&self) -> [bool; CELLS] {
        self.mask
    }

    /// The recorded hands, in order.
    pub fn hands(&self) -> Vec<Hand> {
        Hand::BOTH.into_iter().filter(|h| self.hands[*h]).collect()
    }

    /// Observation time of the first frame, s (0 when empty).
    pub fn start_time_s(&self) -> f64 {
        self.start_time_s.unwrap_or(0.0)
    }

    /// Observation time of the last frame, s.
    pub fn end_time_s(&self) -> f64 {
        self.end_time_s
    }
}
