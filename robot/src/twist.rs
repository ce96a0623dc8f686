//! A 6-D twist: a linear and an angular velocity, in one frame.

use std::ops::{Add, Mul, Neg, Sub};

use nalgebra::{Rotation3, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// A linear velocity (m/s) and an angular velocity (rad/s) of a body,
/// expressed in one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Twist {
    /// Linear velocity in metres per second.
    pub linear: Vector3<f64>,
    /// Angular velocity in radians per second.
    pub angular: Vector3<f64>,
}

impl Twist {
    /// The zero twist (at rest).
    pub fn zero() -> Self {
        Self::default()
    }

    /// A twist from its linear (m/s) and angular (rad/s) parts.
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    /// The same twist expressed in a frame rotated by `rotation`.
    pub fn rotated(&self, rotation: &Rotation3<f64>) -> Self {
        Self {
            linear: rotation * self.linear,
            angular: rotation * self.angular,
        }
    }

    /// The six components `[vx, vy, vz, wx, wy, wz]`.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        )
    }

    /// A twist from the six components `[vx, vy, vz, wx, wy, wz]`.
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self {
            linear: Vector3::new(v[0], v[1], v[2]),
            angular: Vector3::new(v[3], v[4], v[5]),
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.linear
            .iter()
            .chain(self.angular.iter())
            .all(|c| c.is_finite())
    }
}

impl Add for Twist {
    type Output = Twist;
    fn add(self, rhs: Twist) -> Twist {
        Twist::new(self.linear + rhs.linear, self.angular + rhs.angular)
    }
}

impl Sub for Twist {
    type Output = Twist;
    fn sub(self, rhs: Twist) -> Twist {
        Twist::new(self.linear - rhs.linear, self.angular - rhs.angular)
    }
}

impl Neg for Twist {
    type Output = Twist;
    fn neg(self) -> Twist {
        Twist::new(-self.linear, -self.angular)
    }
}

impl Mul<f64> for Twist {
    type Output = Twist;
    fn mul(self, scale: f64) -> Twist {
        Twist::new(self.linear * scale, self.angular * scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vector_round_trip_and_rotation() {
        let t = Twist::new(Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 2.0));
        assert_eq!(Twist::from_vector(&t.to_vector()), t);
        let quarter = Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
        let r = t.rotated(&quarter);
        assert!((r.linear - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
        assert_eq!(r.angular, t.angular);
        assert_eq!(t - t, Twist::zero());
    }
}
