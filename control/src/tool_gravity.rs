//! Tool gravity compensation for a wrist force/torque sensor.

use handsight_robot::Wrench;
use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::ControlError;

/// The tool (hand) hanging below a wrist F/T sensor: its weight is in every
/// reading and is subtracted before the admittance law sees the wrench.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ToolGravity {
    /// Mass of everything beyond the sensor, kg.
    pub mass_kg: f64,
    /// Its centre of mass in the sensor frame, m.
    pub centre_of_mass_m: [f64; 3],
    /// World gravity vector, m/s^2.
    pub gravity_m_per_s2: [f64; 3],
}

impl Default for ToolGravity {
    /// Not in the papers: a skin-covered hand of about 0.8 kg, its centre
    /// 8 cm along the sensor's z; identify the real value on the robot.
    fn default() -> Self {
        Self {
            mass_kg: 0.8,
            centre_of_mass_m: [0.0, 0.0, 0.08],
            gravity_m_per_s2: [0.0, 0.0, -9.81],
        }
    }
}

impl ToolGravity {
    /// Checks every field; `prefix` names the config section.
    pub fn validate(&self, prefix: &str) -> Result<(), ControlError> {
        if !(self.mass_kg.is_finite() && self.mass_kg >= 0.0) {
            return Err(ControlError::invalid(
                format!("{prefix}.mass_kg"),
                self.mass_kg,
                "finite and >= 0",
            ));
        }
        for (name, v) in [
            ("centre_of_mass_m", self.centre_of_mass_m),
            ("gravity_m_per_s2", self.gravity_m_per_s2),
        ] {
            if !v.iter().all(|c| c.is_finite()) {
                return Err(ControlError::invalid(
                    format!("{prefix}.{name}"),
                    format!("{v:?}"),
                    "three finite numbers",
                ));
            }
        }
        Ok(())
    }

    /// The tool's weight as the sensor reads it, in the sensor frame, for a
    /// sensor with orientation `world_from_sensor`.
    pub fn wrench_in_sensor(&self, world_from_sensor: &UnitQuaternion<f64>) -> Wrench {
        let weight_world = Vector3::from(self.gravity_m_per_s2) * self.mass_kg;
        let weight_sensor = world_from_sensor.inverse_transform_vector(&weight_world);
        Wrench::from_force_at(weight_sensor, Vector3::from(self.centre_of_mass_m))
    }

    /// A sensor reading with the tool's weight removed: the contact wrench,
    /// still in the sensor frame.
    pub fn compensate(&self, reading: Wrench, world_from_sensor: &UnitQuaternion<f64>) -> Wrench {
        reading - self.wrench_in_sensor(world_from_sensor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_weight_alone_compensates_to_zero_in_any_orientation() {
        let tool = ToolGravity::default();
        for angle in [0.0, 0.7, 1.9, 3.1] {
            let q = UnitQuaternion::from_euler_angles(angle, -0.5 * angle, 0.3);
            let reading = tool.wrench_in_sensor(&q);
            assert!(reading.force.norm() > 7.8 && reading.force.norm() < 7.9);
            let rest = tool.compensate(reading, &q);
            assert!(rest.force.norm() < 1e-12 && rest.torque.norm() < 1e-12);
        }
    }

    #[test]
    fn hanging_straight_down_there_is_no_torque() {
        // Sensor z pointing down (rotated pi about x): the weight lies along
        // the lever arm, so it makes no torque.
        let tool = ToolGravity::default();
        let q = UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
        let w = tool.wrench_in_sensor(&q);
        assert!((w.force - Vector3::new(0.0, 0.0, 0.8 * 9.81)).norm() < 1e-9);
        assert!(w.torque.norm() < 1e-9);
    }
}
