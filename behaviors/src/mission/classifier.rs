//! Which classifier a mission uses, and ground truth for the calibrated one.

use handsight_perception::{
    classify_push, Availability, CalibratedClassifier, ContactConfig, Label, LearnedClassifier,
    PushClassification, WindowingConfig,
};

use super::{BeliefStage, MissionError};
use crate::skills::Trajectory;

/// Ground truth for the calibrated classifier: the true label of the object
/// nearest `point_m` (within `radius_m` of its surface), or the negative
/// class with weight none. Implemented over the simulator only.
pub trait TruthSource<R> {
    /// The true label near `point_m`.
    fn label_near(&self, robot: &R, point_m: [f64; 3], radius_m: f64) -> Label;
}

/// Which classifier a mission uses. Calibrated is for controlled-error
/// tests in simulation only.
#[allow(clippy::large_enum_variant)] // the contract's shape; one per mission
pub enum MissionClassifier<R> {
    /// The trained network; `model` names it for reports (e.g.
    /// "learned:models/classifier").
    Learned {
        /// The network.
        classifier: LearnedClassifier,
        /// Its name in reports.
        model: String,
    },
    /// Samples from ground truth with configured confusion; separate
    /// configs for the single-hand stage and the bimanual verification
    /// stage (so tests can force single-hand errors that verification
    /// corrects).
    Calibrated {
        /// The single-hand (push) stage.
        single_hand: CalibratedClassifier,
        /// The verification stage.
        verification: CalibratedClassifier,
        /// Where the truth comes from.
        truth: Box<dyn TruthSource<R>>,
    },
}

/// How far from a contact point the calibrated classifier looks for the
/// object it is touching, m.
pub const TRUTH_RADIUS_M: f64 = 0.05;

impl<R> MissionClassifier<R> {
    /// Its name in reports.
    pub fn name(&self) -> String {
        match self {
            MissionClassifier::Learned { model, .. } => model.clone(),
            MissionClassifier::Calibrated { .. } => "calibrated".to_string(),
        }
    }

    /// Classifies a recorded trajectory: windows from the contact onset,
    /// classify, vote. The
    /// calibrated classifier first draws its posterior for the object
    /// touched near `point_m`.
    pub fn classify(
        &mut self,
        robot: &R,
        stage: BeliefStage,
        trajectory: &Trajectory,
        point_m: [f64; 3],
        windowing: &WindowingConfig,
        contact: &ContactConfig,
    ) -> Result<PushClassification, MissionError> {
        let classifier: &mut dyn handsight_perception::ObjectClassifier = match self {
            MissionClassifier::Learned { classifier, .. } => classifier,
            MissionClassifier::Calibrated {
                single_hand,
                verification,
                truth,
            } => {
                let c = match stage {
                    BeliefStage::SingleHand => single_hand,
                    BeliefStage::Verification => verification,
                };
                c.set_truth(truth.label_near(robot, point_m, TRUTH_RADIUS_M))?;
                c
            }
        };
        Ok(classify_push(
            classifier,
            trajectory.frames(),
            trajectory.hand_mask(),
            Availability::all(),
            windowing,
            contact,
        )?)
    }
}
