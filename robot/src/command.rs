//! What the robot is told to do in one cycle.

use serde::{Deserialize, Serialize};

use crate::error::check_finite;
use crate::{EePose, PerHand, RobotError, Twist};

/// What one hand is told to do.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HandCommand {
    /// Stay put: the hand's set-point stops where it is (a compliant backend
    /// then settles there; the hand does not drift under load).
    #[default]
    Hold,
    /// Move with this twist, world frame, at the hand origin (m/s, rad/s),
    /// until the next command.
    Twist(Twist),
    /// Go to this pose (world frame); the backend limits the speed.
    Pose(EePose),
}

impl HandCommand {
    /// Checks every number; `what` names the command.
    pub fn validate(&self, what: &str) -> Result<(), RobotError> {
        match self {
            HandCommand::Hold => Ok(()),
            HandCommand::Twist(t) => {
                for (i, v) in t.to_vector().iter().enumerate() {
                    check_finite(|| format!("{what}.twist[{i}]"), *v)?;
                }
                Ok(())
            }
            HandCommand::Pose(p) => p.validate(&format!("{what}.pose")),
        }
    }
}

/// One cycle's command to the whole robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Command {
    /// Each hand's command.
    pub hands: PerHand<HandCommand>,
    /// Target opening of the parallel gripper, m; `None` leaves it as it is.
    #[serde(default)]
    pub gripper_width_m: Option<f64>,
}

impl Command {
    /// Both hands hold, the gripper is left alone.
    pub fn hold() -> Self {
        Self::default()
    }

    /// Checks every number; a gripper width must be in `[0, 1] m`.
    pub fn validate(&self) -> Result<(), RobotError> {
        for (hand, c) in self.hands.iter() {
            c.validate(&format!("command.{}", hand.name()))?;
        }
        if let Some(w) = self.gripper_width_m {
            check_finite(|| "command.gripper_width_m".into(), w)?;
            if !(0.0..=1.0).contains(&w) {
                return Err(RobotError::OutOfRange {
                    what: "command.gripper_width_m".into(),
                    value: w,
                    range: "[0, 1] m",
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn bad_commands_are_named() {
        let mut c = Command::hold();
        c.validate().unwrap();
        c.hands.right = HandCommand::Twist(Twist::new(
            Vector3::new(0.0, f64::NAN, 0.0),
            Vector3::zeros(),
        ));
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("command.right.twist[1]"), "{e}");
        c.hands.right = HandCommand::Hold;
        c.gripper_width_m = Some(2.0);
        assert!(c.validate().unwrap_err().to_string().contains("[0, 1] m"));
    }
}
