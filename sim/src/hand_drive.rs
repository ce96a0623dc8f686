//! The compliant coupling between a hand and its set-point: a stiff,
//! force-bounded spring-damper, as an arm's impedance loop gives.

use nalgebra::{Isometry3, Vector3};

use crate::HandDriveConfig;

/// The force (N) and torque (N m) that pull a hand at `pose`, moving with
/// `linear_m_per_s` / `angular_rad_per_s`, towards `setpoint`, which moves with
/// `setpoint_linear_m_per_s`; world frame, torque about the hand origin. Both
/// are clamped to the drive's limits, so a hand blocked by an obstacle pushes
/// with at most `max_force_n`.
pub fn drive_wrench(
    config: &HandDriveConfig,
    setpoint: &Isometry3<f64>,
    setpoint_linear_m_per_s: &Vector3<f64>,
    pose: &Isometry3<f64>,
    linear_m_per_s: &Vector3<f64>,
    angular_rad_per_s: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let error_m = setpoint.translation.vector - pose.translation.vector;
    let mut force = error_m * config.stiffness_n_per_m
        + (setpoint_linear_m_per_s - linear_m_per_s) * config.damping_n_s_per_m;
    let f = force.norm();
    if f > config.max_force_n {
        force *= config.max_force_n / f;
    }
    let rotation_error = (setpoint.rotation * pose.rotation.inverse()).scaled_axis();
    let mut torque = rotation_error * config.rotational_stiffness_nm_per_rad
        - angular_rad_per_s * config.rotational_damping_nm_s_per_rad;
    let t = torque.norm();
    if t > config.max_torque_nm {
        torque *= config.max_torque_nm / t;
    }
    (force, torque)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    #[test]
    fn spring_pulls_towards_the_setpoint_and_is_bounded() {
        let c = HandDriveConfig::default();
        let pose = Isometry3::identity();
        let set = Isometry3::from_parts(
            Translation3::new(0.001, 0.0, 0.0),
            UnitQuaternion::identity(),
        );
        let z = Vector3::zeros();
        let (f, t) = drive_wrench(&c, &set, &z, &pose, &z, &z);
        assert!((f.x - 0.001 * c.stiffness_n_per_m).abs() < 1e-9 && t.norm() < 1e-12);
        let far = Isometry3::from_parts(
            Translation3::new(0.0, -1.0, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 2.0),
        );
        let (f, t) = drive_wrench(&c, &far, &z, &pose, &z, &z);
        assert!((f.norm() - c.max_force_n).abs() < 1e-9 && f.y < 0.0);
        assert!((t.norm() - c.max_torque_nm).abs() < 1e-9 && t.z > 0.0);
    }
}
