//! One grasp force allocation problem: contacts, object, load and bounds.

use handsight_robot::Wrench;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::{Contact, ControlError};

/// What the allocation minimises.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// `sum_i ||f_i||^2`: the gentlest grasp overall.
    #[default]
    MinSumSquares,
    /// The largest normal force, through an epigraph variable `t >= f_n,i`;
    /// a small `sum ||f_i||^2` term (weight
    /// [`crate::AllocationConfig::min_max_tie_break_per_n`]) makes the
    /// optimum unique.
    MinMaxNormal,
}

/// How friction is modelled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionModel {
    /// The exact Coulomb cone `||f_t|| <= mu f_n` as a second-order cone.
    #[default]
    Cone,
    /// A linearised pyramid of `sides` faces inscribed in the cone (each
    /// face a linear inequality). Conservative; kept to measure what the
    /// exact cone costs.
    Pyramid {
        /// Number of faces, >= 3.
        sides: usize,
    },
}

/// A grasp force allocation problem, in the world frame.
///
/// Find contact forces `f_i` with `G f = -w_ext`, each `f_i` inside its
/// friction cone and `min_normal_force_n <= f_n,i <= max_normal_force_n`
/// (and the contact's own limit).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspProblem {
    /// The contacts, at least one.
    pub contacts: Vec<Contact>,
    /// The point the external wrench's torque is taken about, in metres
    /// (the object's centre of mass).
    pub object_centre_m: Vector3<f64>,
    /// The wrench the contacts must resist (gravity and disturbances), about
    /// `object_centre_m`, in N and N m.
    pub external_wrench: Wrench,
    /// Lower bound on every normal force, N, >= 0.
    pub min_normal_force_n: f64,
    /// Upper bound on every normal force, N, > `min_normal_force_n`.
    pub max_normal_force_n: f64,
    /// What to minimise.
    #[serde(default)]
    pub objective: Objective,
    /// Exact cones (the default) or a linearised pyramid.
    #[serde(default)]
    pub friction_model: FrictionModel,
}

impl GraspProblem {
    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), ControlError> {
        if self.contacts.is_empty() {
            return Err(ControlError::NoContacts);
        }
        for (i, contact) in self.contacts.iter().enumerate() {
            contact.validate(&format!("contacts[{i}]"))?;
        }
        if !self.object_centre_m.iter().all(|c| c.is_finite()) {
            return Err(ControlError::invalid(
                "object_centre_m",
                format!("{:?}", self.object_centre_m.as_slice()),
                "three finite numbers",
            ));
        }
        if !self.external_wrench.is_finite() {
            return Err(ControlError::invalid(
                "external_wrench",
                format!("{:?}", self.external_wrench),
                "finite force and torque",
            ));
        }
        validate_bounds(self.min_normal_force_n, self.max_normal_force_n)?;
        for (i, contact) in self.contacts.iter().enumerate() {
            if let Some(limit) = contact.max_normal_force_n {
                if limit < self.min_normal_force_n {
                    return Err(ControlError::invalid(
                        format!("contacts[{i}].max_normal_force_n"),
                        limit,
                        format!(">= min_normal_force_n ({} N)", self.min_normal_force_n),
                    ));
                }
            }
        }
        if let FrictionModel::Pyramid { sides } = self.friction_model {
            if sides < 3 {
                return Err(ControlError::invalid(
                    "friction_model.pyramid.sides",
                    sides,
                    ">= 3",
                ));
            }
        }
        Ok(())
    }

    /// The upper normal-force bound of contact `i`: the tighter of the
    /// problem's and the contact's own.
    pub fn contact_max_normal_force_n(&self, i: usize) -> f64 {
        self.contacts[i]
            .max_normal_force_n
            .map_or(self.max_normal_force_n, |limit| {
                limit.min(self.max_normal_force_n)
            })
    }
}

/// Checks a pair of normal-force bounds.
pub(crate) fn validate_bounds(min_n: f64, max_n: f64) -> Result<(), ControlError> {
    if !(min_n.is_finite() && min_n >= 0.0) {
        return Err(ControlError::invalid(
            "min_normal_force_n",
            min_n,
            "finite and >= 0 N",
        ));
    }
    if !(max_n.is_finite() && max_n > min_n) {
        return Err(ControlError::invalid(
            "max_normal_force_n",
            max_n,
            format!("finite and > min_normal_force_n ({min_n} N)"),
        ));
    }
    Ok(())
}
