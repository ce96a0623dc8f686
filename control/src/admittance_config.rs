//! Parameters of the 6-D admittance law.

use serde::{Deserialize, Serialize};

use crate::{ControlError, ToolGravity};

/// Which measured wrench drives the admittance.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WrenchSource {
    /// The wrist force/torque sensor, tool gravity removed.
    #[default]
    WristFt,
    /// The skin's force virtual wrench (paper 003, eq. 7-10).
    Skin,
    /// `(1 - skin_weight) * wrist + skin_weight * skin`.
    Blend {
        /// Weight of the skin wrench, in [0, 1].
        skin_weight: f64,
    },
}

/// The admittance `M a + D v + K (x - x_ref) = w_ext - w_ref`, per axis of
/// the task frame (three translations, then three rotations).
///
/// Damping is `D = max(2 zeta sqrt(M K), D_min)`: with `K = 0` the ratio
/// means nothing and the floor `D_min` (> 0) damps the axis, giving a
/// velocity time constant `M / D_min`. For a fixed damping `D`, set the
/// ratio to 0 and the floor to `D`.
///
/// The papers give none of these numbers (paper 003 cites an admittance
/// framework without its gains); the defaults describe a soft, well-damped
/// hand for a 100 Hz loop (see [`AdmittanceConfig::default`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AdmittanceConfig {
    /// Virtual mass per translation axis, kg.
    pub mass_kg: [f64; 3],
    /// Virtual inertia per rotation axis, kg m^2.
    pub inertia_kg_m2: [f64; 3],
    /// Stiffness per translation axis, N/m (0 = no spring back).
    pub stiffness_n_per_m: [f64; 3],
    /// Stiffness per rotation axis, N m/rad.
    pub stiffness_nm_per_rad: [f64; 3],
    /// Damping ratio per axis (translations, then rotations).
    pub damping_ratio: [f64; 6],
    /// Damping floor per translation axis, N s/m (> 0).
    pub min_damping_n_s_per_m: [f64; 3],
    /// Damping floor per rotation axis, N m s/rad (> 0).
    pub min_damping_nm_s_per_rad: [f64; 3],
    /// Axes that yield to the measured wrench; an unselected axis ignores
    /// the wrench and relaxes back under its own spring and damper.
    pub selected_axes: [bool; 6],
    /// Limit on the commanded linear speed, m/s.
    pub max_linear_speed_m_per_s: f64,
    /// Limit on the commanded angular speed, rad/s.
    pub max_angular_speed_rad_per_s: f64,
    /// Limit on the commanded linear acceleration, m/s^2.
    pub max_linear_acceleration_m_per_s2: f64,
    /// Limit on the commanded angular acceleration, rad/s^2.
    pub max_angular_acceleration_rad_per_s2: f64,
    /// Which measured wrench drives the law.
    pub wrench_source: WrenchSource,
    /// Low-pass cutoff on the wrench, Hz (`inf` = no filter).
    pub filter_cutoff_hz: f64,
    /// The tool's weight, removed from the wrist F/T.
    pub tool_gravity: ToolGravity,
}

impl Default for AdmittanceConfig {
    /// The free-motion configuration (search along a path, compliant to
    /// unexpected contact): 2 kg and 0.05 kg m^2; springs of 100 N/m and
    /// 2 N m/rad back to the path; damping ratio 1 with floors of 40 N s/m
    /// and 1 N m s/rad (velocity time constants 0.05 s without a spring);
    /// 0.1 m/s, 0.5 rad/s, 1 m/s^2, 5 rad/s^2; the wrist F/T filtered at
    /// 10 Hz (the skin covers only the hands; the F/T also feels contact
    /// on the wrist). Not from the papers.
    fn default() -> Self {
        Self {
            mass_kg: [2.0; 3],
            inertia_kg_m2: [0.05; 3],
            stiffness_n_per_m: [100.0; 3],
            stiffness_nm_per_rad: [2.0; 3],
            damping_ratio: [1.0; 6],
            min_damping_n_s_per_m: [40.0; 3],
            min_damping_nm_s_per_rad: [1.0; 3],
            selected_axes: [true; 6],
            max_linear_speed_m_per_s: 0.1,
            max_angular_speed_rad_per_s: 0.5,
            max_linear_acceleration_m_per_s2: 1.0,
            max_angular_acceleration_rad_per_s2: 5.0,
            wrench_source: WrenchSource::WristFt,
            filter_cutoff_hz: 10.0,
            tool_gravity: ToolGravity::default(),
        }
    }
}

impl AdmittanceConfig {
    /// The base of the push and grasp-closing configurations, in a task
    /// frame whose x axis is the push or closing direction: no spring along
    /// x (velocity or force reference there), 100 N/m across it; a lighter
    /// 1 kg, 60 N s/m along x and the wrench filtered at 20 Hz, so that the
    /// loop through a contact of up to 2000 N/m stays stable at 100 Hz.
    /// Driven by the skin's force virtual wrench, as paper 003's pushes
    /// and grasps are. The gains are not from the papers.
    pub fn contact() -> Self {
        Self {
            wrench_source: WrenchSource::Skin,
            mass_kg: [1.0, 2.0, 2.0],
            stiffness_n_per_m: [0.0, 100.0, 100.0],
            min_damping_n_s_per_m: [60.0, 40.0, 40.0],
            filter_cutoff_hz: 20.0,
            ..Self::default()
        }
    }

    /// Checks every field; `prefix` names the config section.
    pub fn validate(&self, prefix: &str) -> Result<(), ControlError> {
        let positive = |name: &str, values: &[f64]| -> Result<(), ControlError> {
            for (i, v) in values.iter().enumerate() {
                if !(v.is_finite() && *v > 0.0) {
                    return Err(ControlError::invalid(
                        format!("{prefix}.{name}[{i}]"),
                        v,
                        "finite and > 0",
                    ));
                }
            }
            Ok(())
        };
        let nonnegative = |name: &str, values: &[f64]| -> Result<(), ControlError> {
            for (i, v) in values.iter().enumerate() {
                if !(v.is_finite() && *v >= 0.0) {
                    return Err(ControlError::invalid(
                        format!("{prefix}.{name}[{i}]"),
                        v,
                        "finite and >= 0",
                    ));
                }
            }
            Ok(())
        };
        positive("mass_kg", &self.mass_kg)?;
        positive("inertia_kg_m2", &self.inertia_kg_m2)?;
        nonnegative("stiffness_n_per_m", &self.stiffness_n_per_m)?;
        nonnegative("stiffness_nm_per_rad", &self.stiffness_nm_per_rad)?;
        nonnegative("damping_ratio", &self.damping_ratio)?;
        positive("min_damping_n_s_per_m", &self.min_damping_n_s_per_m)?;
        positive("min_damping_nm_s_per_rad", &self.min_damping_nm_s_per_rad)?;
        positive("max_linear_speed_m_per_s", &[self.max_linear_speed_m_per_s])?;
        positive(
            "max_angular_speed_rad_per_s",
            &[self.max_angular_speed_rad_per_s],
        )?;
        positive(
            "max_linear_acceleration_m_per_s2",
            &[self.max_linear_acceleration_m_per_s2],
        )?;
        positive(
            "max_angular_acceleration_rad_per_s2",
            &[self.max_angular_acceleration_rad_per_s2],
        )?;
        if self.filter_cutoff_hz.is_nan() || self.filter_cutoff_hz <= 0.0 {
            return Err(ControlError::invalid(
                format!("{prefix}.filter_cutoff_hz"),
                self.filter_cutoff_hz,
                "> 0 Hz (inf for no filter)",
            ));
        }
        if let WrenchSource::Blend { skin_weight } = self.wrench_source {
            if !(0.0..=1.0).contains(&skin_weight) {
                return Err(ControlError::invalid(
                    format!("{prefix}.wrench_source.blend.skin_weight"),
                    skin_weight,
                    "in [0, 1]",
                ));
            }
        }
        self.tool_gravity
            .validate(&format!("{prefix}.tool_gravity"))
    }

    /// Per-axis mass (kg or kg m^2), damping and stiffness, in task-frame
    /// axis order.
    pub fn axis_coefficients(&self) -> [(f64, f64, f64); 6] {
        std::array::from_fn(|axis| {
            let (mass, stiffness, floor) = if axis < 3 {
                (
                    self.mass_kg[axis],
                    self.stiffness_n_per_m[axis],
                    self.min_damping_n_s_per_m[axis],
                )
            } else {
                (
                    self.inertia_kg_m2[axis - 3],
                    self.stiffness_nm_per_rad[axis - 3],
                    self.min_damping_nm_s_per_rad[axis - 3],
                )
            };
            let damping = (2.0 * self.damping_ratio[axis] * (mass * stiffness).sqrt()).max(floor);
            (mass, damping, stiffness)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_stiffness_is_damped_by_the_floor() {
        let config = AdmittanceConfig {
            stiffness_n_per_m: [0.0; 3],
            ..Default::default()
        };
        let coefficients = config.axis_coefficients();
        assert_eq!(coefficients[0], (2.0, 40.0, 0.0));
        // With a spring, critical damping 2 sqrt(M K) = 28.3 is below the floor of 40.
        let coefficients = AdmittanceConfig::default().axis_coefficients();
        assert_eq!(coefficients[1].1, 40.0);
    }

    #[test]
    fn bad_fields_are_named_with_their_index() {
        let config = AdmittanceConfig {
            min_damping_n_s_per_m: [1.0, 0.0, 1.0],
            ..Default::default()
        };
        let err = config.validate("admittance").unwrap_err().to_string();
        assert!(err.contains("admittance.min_damping_n_s_per_m[1]"), "{err}");
    }
}
