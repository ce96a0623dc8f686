//! Everything the robot reports in one frame.

use serde::{Deserialize, Serialize};

use crate::error::check_finite;
use crate::{GripperObservation, HandObservation, PerHand, RobotError};

/// One frame of the robot's sensors (100 Hz on the paper's robot).
///
/// Devices that not every robot carries are `Option`s; later devices (the
/// wrist camera, the soft fingers) are added the same way, as new `Option`
/// fields, which is why the struct is `#[non_exhaustive]`: build it with
/// [`Observation::new`] and set the optional fields after.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct Observation {
    /// Time of the frame on the backend's clock, s (the simulation's time,
    /// or the real robot's since its start).
    pub time_s: f64,
    /// Both hands.
    pub hands: PerHand<HandObservation>,
    /// The parallel gripper, when the robot has one.
    #[serde(default)]
    pub gripper: Option<GripperObservation>,
}

impl Observation {
    /// A frame at `time_s` with both hands and no optional devices.
    pub fn new(time_s: f64, hands: PerHand<HandObservation>) -> Self {
        Self {
            time_s,
            hands,
            gripper: None,
        }
    }

    /// Checks every number and both skins' sizes (`cells_per_hand` each),
    /// naming the first bad field, e.g. `right.skin.cells[12].distance_m`.
    pub fn validate(&self, cells_per_hand: usize) -> Result<(), RobotError> {
        check_finite(|| "time_s".into(), self.time_s)?;
        for (hand, obs) in self.hands.iter() {
            obs.validate(hand.name(), cells_per_hand)?;
        }
        if let Some(g) = &self.gripper {
            check_finite(|| "gripper.width_m".into(), g.width_m)?;
            check_finite(|| "gripper.force_n".into(), g.force_n)?;
            if g.width_m < 0.0 {
                return Err(RobotError::OutOfRange {
                    what: "gripper.width_m".into(),
                    value: g.width_m,
                    range: "[0, inf) m",
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{EePose, SkinLayout};

    #[test]
    fn validation_names_hand_and_field() {
        let layout = SkinLayout::tomm_hand();
        let hand = HandObservation::idle(EePose::identity(), &layout);
        let mut obs = Observation::new(0.01, PerHand::new(hand.clone(), hand));
        obs.validate(44).unwrap();
        obs.hands.right.skin.cells[12].distance_m = Some(f64::INFINITY);
        let e = obs.validate(44).unwrap_err().to_string();
        assert!(e.contains("right.skin.cells[12].distance_m"), "{e}");
        obs.hands.right.skin.cells[12].distance_m = None;
        obs.hands.left.wrist_wrench.torque.y = f64::NAN;
        let e = obs.validate(44).unwrap_err().to_string();
        assert!(e.contains("left.wrist_wrench[4]"), "{e}");
        obs.hands.left.wrist_wrench.torque.y = 0.0;
        obs.gripper = Some(GripperObservation {
            width_m: -0.01,
            force_n: 0.0,
        });
        assert!(obs.validate(44).is_err());
        assert!(obs.validate(43).is_err());
    }
}
