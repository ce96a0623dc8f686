//! The end-effector pose: position and orientation of a hand in the world.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::check_finite;
use crate::RobotError;

/// A hand's pose in the world frame (z up, origin at the workspace's table
/// corner as the backend documents it): the hand frame's origin in metres and
/// its orientation as a unit quaternion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EePose {
    /// Position of the hand frame's origin, metres, world frame.
    pub position_m: Vector3<f64>,
    /// Orientation of the hand frame in the world frame.
    pub orientation: UnitQuaternion<f64>,
}

impl Default for EePose {
    fn default() -> Self {
        Self::identity()
    }
}

impl EePose {
    /// The world origin with the world's orientation.
    pub fn identity() -> Self {
        Self {
            position_m: Vector3::zeros(),
            orientation: UnitQuaternion::identity(),
        }
    }

    /// A pose from a position (m) and an orientation.
    pub fn new(position_m: Vector3<f64>, orientation: UnitQuaternion<f64>) -> Self {
        Self {
            position_m,
            orientation,
        }
    }

    /// The same pose as an isometry (hand frame to world frame).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.position_m), self.orientation)
    }

    /// A pose from an isometry (hand frame to world frame).
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        Self {
            position_m: iso.translation.vector,
            orientation: iso.rotation,
        }
    }

    /// The paper's 7-D pose `[x, y, z, qx, qy, qz, qw]` (m, unit quaternion).
    pub fn to_array(&self) -> [f64; 7] {
        let q = self.orientation.quaternion();
        [
            self.position_m.x,
            self.position_m.y,
            self.position_m.z,
            q.i,
            q.j,
            q.k,
            q.w,
        ]
    }

    /// A pose from `[x, y, z, qx, qy, qz, qw]`. The quaternion is normalised;
    /// it must be finite and its norm within `[0.9, 1.1]` (anything further
    /// from unit length is a corrupted pose, not rounding).
    pub fn from_array(v: &[f64; 7]) -> Result<Self, RobotError> {
        const FIELDS: [&str; 7] = ["x", "y", "z", "qx", "qy", "qz", "qw"];
        for (value, name) in v.iter().zip(FIELDS) {
            check_finite(|| format!("pose.{name}"), *value)?;
        }
        let q = Quaternion::new(v[6], v[3], v[4], v[5]);
        let norm = q.norm();
        if !(0.9..=1.1).contains(&norm) {
            return Err(RobotError::OutOfRange {
                what: "pose quaternion norm".into(),
                value: norm,
                range: "[0.9, 1.1]",
            });
        }
        Ok(Self {
            position_m: Vector3::new(v[0], v[1], v[2]),
            orientation: UnitQuaternion::from_quaternion(q),
        })
    }

    /// Checks that every number is finite and the quaternion has unit norm
    /// (within 1e-6); `what` names the pose in the message.
    pub fn validate(&self, what: &str) -> Result<(), RobotError> {
        let a = self.to_array();
        const FIELDS: [&str; 7] = ["x", "y", "z", "qx", "qy", "qz", "qw"];
        for (value, name) in a.iter().zip(FIELDS) {
            check_finite(|| format!("{what}.{name}"), *value)?;
        }
        let norm = self.orientation.quaternion().norm();
        if (norm - 1.0).abs() > 1e-6 {
            return Err(RobotError::OutOfRange {
                what: format!("{what} quaternion norm"),
                value: norm,
                range: "1 +- 1e-6",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_round_trip_and_bad_quaternions() {
        let p = EePose::new(
            Vector3::new(0.1, -0.2, 0.3),
            UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
        );
        let back = EePose::from_array(&p.to_array()).unwrap();
        assert!((back.position_m - p.position_m).norm() < 1e-15);
        assert!(back.orientation.angle_to(&p.orientation) < 1e-12);
        assert!(p.validate("left.pose").is_ok());
        let mut a = p.to_array();
        a[6] = 3.0;
        assert!(matches!(
            EePose::from_array(&a),
            Err(RobotError::OutOfRange { .. })
        ));
        a[6] = f64::NAN;
        let err = EePose::from_array(&a).unwrap_err();
        assert!(err.to_string().contains("pose.qw"), "{err}");
    }
}
