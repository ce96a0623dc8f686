//! A point contact with friction between a hand and a grasped object.

use handsight_robot::Hand;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::ControlError;

/// A point contact with Coulomb friction, in the world frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// Contact point on the object, in metres.
    pub position_m: Vector3<f64>,
    /// Normal pointing into the object (the direction the hand pushes).
    /// Any nonzero length; it is normalised.
    pub inward_normal: Vector3<f64>,
    /// Coulomb friction coefficient, > 0.
    pub friction_coefficient: f64,
    /// Optional limit on this contact's normal force in newtons (e.g. a
    /// skin cell's range); the problem-wide `max_normal_force_n` applies too.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_normal_force_n: Option<f64>,
    /// Which hand touches here.
    pub hand: Hand,
}

impl Contact {
    /// A contact of `hand` at `position_m` with inward normal `inward_normal`
    /// and friction coefficient `friction_coefficient`, with no own limit.
    pub fn new(
        position_m: Vector3<f64>,
        inward_normal: Vector3<f64>,
        friction_coefficient: f64,
        hand: Hand,
    ) -> Self {
        Self {
            position_m,
            inward_normal,
            friction_coefficient,
            max_normal_force_n: None,
            hand,
        }
    }

    /// Checks the contact; `field` prefixes the names in the error
    /// (e.g. `contacts[3]`).
    pub fn validate(&self, field: &str) -> Result<(), ControlError> {
        if !self.position_m.iter().all(|c| c.is_finite()) {
            return Err(ControlError::invalid(
                format!("{field}.position_m"),
                format!("{:?}", self.position_m.as_slice()),
                "three finite numbers",
            ));
        }
        let norm = self.inward_normal.norm();
        if !norm.is_finite() || norm < 1e-9 {
            return Err(ControlError::invalid(
                format!("{field}.inward_normal"),
                format!("{:?}", self.inward_normal.as_slice()),
                "a finite nonzero vector",
            ));
        }
        if !(self.friction_coefficient.is_finite() && self.friction_coefficient > 0.0) {
            return Err(ControlError::invalid(
                format!("{field}.friction_coefficient"),
                self.friction_coefficient,
                "finite and > 0",
            ));
        }
        if let Some(limit) = self.max_normal_force_n {
            if !(limit.is_finite() && limit > 0.0) {
                return Err(ControlError::invalid(
                    format!("{field}.max_normal_force_n"),
                    limit,
                    "finite and > 0 N",
                ));
            }
        }
        Ok(())
    }

    /// The contact frame as the columns `[n, t1, t2]`: the unit inward
    /// normal and two unit tangents, right-handed. Deterministic in the
    /// normal alone.
    pub fn frame(&self) -> Matrix3<f64> {
        let n = self.inward_normal.normalize();
        // Cross with the world axis least aligned with n: never degenerate.
        let axis = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
            Vector3::x()
        } else if n.y.abs() <= n.z.abs() {
            Vector3::y()
        } else {
            Vector3::z()
        };
        let t1 = n.cross(&axis).normalize();
        let t2 = n.cross(&t1);
        Matrix3::from_columns(&[n, t1, t2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_and_right_handed() {
        for n in [
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(1.0, 2.0, -3.0),
            Vector3::new(-1.0, 0.0, 0.0),
            Vector3::new(0.0, 1e-3, 0.0),
        ] {
            let frame = Contact::new(Vector3::zeros(), n, 0.5, Hand::Left).frame();
            assert!((frame.transpose() * frame - Matrix3::identity()).norm() < 1e-12);
            assert!((frame.determinant() - 1.0).abs() < 1e-12);
            assert!((frame.column(0) - n.normalize()).norm() < 1e-12);
        }
    }

    #[test]
    fn bad_fields_are_named() {
        let mut c = Contact::new(Vector3::zeros(), Vector3::zeros(), 0.5, Hand::Left);
        let err = c.validate("contacts[2]").unwrap_err().to_string();
        assert!(err.contains("contacts[2].inward_normal"), "{err}");
        c.inward_normal = Vector3::z();
        c.friction_coefficient = 0.0;
        let err = c.validate("contacts[2]").unwrap_err().to_string();
        assert!(err.contains("friction_coefficient"), "{err}");
    }
}
