//! A 6-D wrench: a force and a torque about a stated point, in one frame.

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

use nalgebra::{Rotation3, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// A force (N) and a torque (N m) acting on a body, expressed in one frame and
/// taken about that frame's origin unless the owner says otherwise.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wrench {
    /// Force in newtons.
    pub force: Vector3<f64>,
    /// Torque in newton metres.
    pub torque: Vector3<f64>,
}

impl Wrench {
    /// The zero wrench.
    pub fn zero() -> Self {
        Self::default()
    }

    /// A wrench from its force (N) and torque (N m).
    pub fn new(force: Vector3<f64>, torque: Vector3<f64>) -> Self {
        Self { force, torque }
    }

    /// A pure force (N) applied at `point_m` (m), taken about the origin:
    /// the torque is `point_m x force`.
    pub fn from_force_at(force: Vector3<f64>, point_m: Vector3<f64>) -> Self {
        Self {
            force,
            torque: point_m.cross(&force),
        }
    }

    /// The same wrench taken about `point_m` instead of the origin
    /// (`torque' = torque - point_m x force`).
    pub fn about(&self, point_m: Vector3<f64>) -> Self {
        Self {
            force: self.force,
            torque: self.torque - point_m.cross(&self.force),
        }
    }

    /// The same wrench expressed in a frame rotated by `rotation`
    /// (both vectors rotated, the reference point unchanged).
    pub fn rotated(&self, rotation: &Rotation3<f64>) -> Self {
        Self {
            force: rotation * self.force,
            torque: rotation * self.torque,
        }
    }

    /// The six components `[fx, fy, fz, tx, ty, tz]`.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.force.x,
            self.force.y,
            self.force.z,
            self.torque.x,
            self.torque.y,
            self.torque.z,
        )
    }

    /// A wrench from the six components `[fx, fy, fz, tx, ty, tz]`.
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self {
            force: Vector3::new(v[0], v[1], v[2]),
            torque: Vector3::new(v[3], v[4], v[5]),
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.force
            .iter()
            .chain(self.torque.iter())
            .all(|c| c.is_finite())
    }
}

impl Add for Wrench {
    type Output = Wrench;
    fn add(self, rhs: Wrench) -> Wrench {
        Wrench::new(self.force + rhs.force, self.torque + rhs.torque)
    }
}

impl AddAssign for Wrench {
    fn add_assign(&mut self, rhs: Wrench) {
        self.force += rhs.force;
        self.torque += rhs.torque;
    }
}

impl Sub for Wrench {
    type Output = Wrench;
    fn sub(self, rhs: Wrench) -> Wrench {
        Wrench::new(self.force - rhs.force, self.torque - rhs.torque)
    }
}

impl SubAssign for Wrench {
    fn sub_assign(&mut self, rhs: Wrench) {
        self.force -= rhs.force;
        self.torque -= rhs.torque;
    }
}

impl Neg for Wrench {
    type Output = Wrench;
    fn neg(self) -> Wrench {
        Wrench::new(-self.force, -self.torque)
    }
}

impl Mul<f64> for Wrench {
    type Output = Wrench;
    fn mul(self, scale: f64) -> Wrench {
        Wrench::new(self.force * scale, self.torque * scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_at_a_point_has_the_lever_arm_torque() {
        let w = Wrench::from_force_at(Vector3::new(0.0, 0.0, -2.0), Vector3::new(0.5, 0.0, 0.0));
        assert_eq!(w.torque, Vector3::new(0.0, 1.0, 0.0));
        // About its own point of application the torque vanishes.
        assert_eq!(
            w.about(Vector3::new(0.5, 0.0, 0.0)).torque,
            Vector3::zeros()
        );
    }

    #[test]
    fn vector_round_trip_and_arithmetic() {
        let a = Wrench::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(4.0, 5.0, 6.0));
        assert_eq!(Wrench::from_vector(&a.to_vector()), a);
        assert_eq!(a + (-a), Wrench::zero());
        assert_eq!((a * 2.0 - a), a);
        assert!(a.is_finite());
        assert!(!Wrench::new(Vector3::new(f64::NAN, 0.0, 0.0), Vector3::zeros()).is_finite());
    }
}
