//! Everything one hand reports in one frame.

use serde::{Deserialize, Serialize};

use crate::{EePose, RobotError, SkinFrame, SkinLayout, Twist, Wrench};

/// One hand's observation: its skin, its wrist force/torque sensor and the
/// controller's estimate of its pose.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandObservation {
    /// The hand's pose in the world frame (the paper's 7-D `q_t`).
    pub pose: EePose,
    /// The hand's measured velocity in the world frame, at the hand origin.
    pub twist: Twist,
    /// The wrist F/T sensor (the paper's `W_ft`, N and N m): the sum of the
    /// external wrenches on the hand (contacts and the hand's own weight,
    /// which a real sensor cannot tell apart), in the hand frame, about the
    /// hand origin; noise and bias included as the sensor has them.
    pub wrist_wrench: Wrench,
    /// The skin readings, in the order of the hand's layout.
    pub skin: SkinFrame,
}

impl HandObservation {
    /// An observation of a hand at `pose` at rest, touching nothing.
    pub fn idle(pose: EePose, layout: &SkinLayout) -> Self {
        Self {
            pose,
            twist: Twist::zero(),
            wrist_wrench: Wrench::zero(),
            skin: SkinFrame::idle(layout),
        }
    }

    /// Checks every number and the skin's size; `what` names the hand.
    pub fn validate(&self, what: &str, expected_cells: usize) -> Result<(), RobotError> {
        self.pose.validate(&format!("{what}.pose"))?;
        let tw = self.twist.to_vector();
        let ww = self.wrist_wrench.to_vector();
        for (i, v) in tw.iter().enumerate() {
            crate::error::check_finite(|| format!("{what}.twist[{i}]"), *v)?;
        }
        for (i, v) in ww.iter().enumerate() {
            crate::error::check_finite(|| format!("{what}.wrist_wrench[{i}]"), *v)?;
        }
        self.skin.validate(&format!("{what}.skin"), expected_cells)
    }
}
