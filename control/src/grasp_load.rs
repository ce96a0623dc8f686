//! The external wrench a grasp must resist, from the predicted weight class.

use handsight_robot::Wrench;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::{Contact, ControlError, FrictionModel, GraspProblem, Objective};

/// The weight classes of the retrieval paper (003): light 0-150 g, medium
/// 150-300 g, heavy > 300 g, or none.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WeightClass {
    /// No weight (no object, or the classifier's `none`).
    None,
    /// 0-150 g.
    Light,
    /// 150-300 g.
    Medium,
    /// More than 300 g.
    Heavy,
}

/// How a weight class becomes the wrench the grasp must hold.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GraspLoadConfig {
    /// Mass assumed for `none`, kg.
    pub none_mass_kg: f64,
    /// Mass assumed for `light`, kg: the class's upper edge, 150 g (paper 003).
    pub light_mass_kg: f64,
    /// Mass assumed for `medium`, kg: the class's upper edge, 300 g (paper 003).
    pub medium_mass_kg: f64,
    /// Mass assumed for `heavy`, kg. The paper gives no upper edge; 0.6 kg
    /// covers the heaviest YCB item of its kind the paper's set draws on
    /// (the mustard bottle, 603 g).
    pub heavy_mass_kg: f64,
    /// Factor on the weight, >= 1 (not in the papers: 1.5 is a common
    /// grasp safety margin).
    pub safety_factor: f64,
    /// Extra force along gravity for lift accelerations and bumps, N
    /// (not in the papers).
    pub disturbance_margin_n: f64,
    /// Gravitational acceleration, m/s^2.
    pub gravity_m_per_s2: f64,
    /// Lower bound on each contact's normal force, N (0: the friction cone
    /// alone keeps it pushing).
    pub min_normal_force_n: f64,
    /// Upper bound on each contact's normal force, N: the 25 N maximum
    /// grasping force of paper 004's gripper.
    pub max_normal_force_n: f64,
}

impl Default for GraspLoadConfig {
    fn default() -> Self {
        Self {
            none_mass_kg: 0.0,
            light_mass_kg: 0.150,
            medium_mass_kg: 0.300,
            heavy_mass_kg: 0.600,
            safety_factor: 1.5,
            disturbance_margin_n: 0.5,
            gravity_m_per_s2: 9.81,
            min_normal_force_n: 0.0,
            max_normal_force_n: 25.0,
        }
    }
}

impl GraspLoadConfig {
    /// Checks every field; `prefix` names the config section.
    pub fn validate(&self, prefix: &str) -> Result<(), ControlError> {
        for (name, value) in [
            ("none_mass_kg", self.none_mass_kg),
            ("light_mass_kg", self.light_mass_kg),
            ("medium_mass_kg", self.medium_mass_kg),
            ("heavy_mass_kg", self.heavy_mass_kg),
            ("disturbance_margin_n", self.disturbance_margin_n),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlError::invalid(
                    format!("{prefix}.{name}"),
                    value,
                    "finite and >= 0",
                ));
            }
        }
        if !(self.safety_factor.is_finite() && self.safety_factor >= 1.0) {
            return Err(ControlError::invalid(
                format!("{prefix}.safety_factor"),
                self.safety_factor,
                "finite and >= 1",
            ));
        }
        if !(self.gravity_m_per_s2.is_finite() && self.gravity_m_per_s2 > 0.0) {
            return Err(ControlError::invalid(
                format!("{prefix}.gravity_m_per_s2"),
                self.gravity_m_per_s2,
                "finite and > 0",
            ));
        }
        crate::grasp_problem::validate_bounds(self.min_normal_force_n, self.max_normal_force_n)
            .map_err(|e| match e {
                ControlError::InvalidField {
                    field,
                    value,
                    expected,
                } => ControlError::InvalidField {
                    field: format!("{prefix}.{field}"),
                    value,
                    expected,
                },
                other => other,
            })
    }

    /// The allocation problem of holding an object of `class` with
    /// `contacts`, gravity along `down`, with this config's bounds.
    pub fn problem(
        &self,
        contacts: Vec<Contact>,
        object_centre_m: Vector3<f64>,
        class: WeightClass,
        down: Vector3<f64>,
        objective: Objective,
    ) -> GraspProblem {
        GraspProblem {
            contacts,
            object_centre_m,
            external_wrench: self.external_wrench(class, down),
            min_normal_force_n: self.min_normal_force_n,
            max_normal_force_n: self.max_normal_force_n,
            objective,
            friction_model: FrictionModel::Cone,
        }
    }

    /// The mass assumed for `class`, kg.
    pub fn mass_kg(&self, class: WeightClass) -> f64 {
        match class {
            WeightClass::None => self.none_mass_kg,
            WeightClass::Light => self.light_mass_kg,
            WeightClass::Medium => self.medium_mass_kg,
            WeightClass::Heavy => self.heavy_mass_kg,
        }
    }

    /// The external wrench on an object of `class`, about its centre of
    /// mass: `(safety_factor * m * g + disturbance_margin_n)` along
    /// `down` (normalised; world `-z` when lifting upright).
    pub fn external_wrench(&self, class: WeightClass, down: Vector3<f64>) -> Wrench {
        let magnitude_n = self.safety_factor * self.mass_kg(class) * self.gravity_m_per_s2
            + self.disturbance_margin_n;
        Wrench::new(down.normalize() * magnitude_n, Vector3::zeros())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medium_object_weighs_its_upper_edge_times_the_safety_factor() {
        let config = GraspLoadConfig::default();
        let w = config.external_wrench(WeightClass::Medium, -Vector3::z() * 3.0);
        let expected = 1.5 * 0.3 * 9.81 + 0.5;
        assert!((w.force - Vector3::new(0.0, 0.0, -expected)).norm() < 1e-12);
        assert_eq!(w.torque, Vector3::zeros());
    }

    #[test]
    fn a_safety_factor_below_one_is_refused() {
        let config = GraspLoadConfig {
            safety_factor: 0.9,
            ..Default::default()
        };
        let err = config.validate("grasp_load").unwrap_err().to_string();
        assert!(err.contains("grasp_load.safety_factor"), "{err}");
    }
}
