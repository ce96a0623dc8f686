//! Proportional pose tracking: the twist that takes a hand toward a target
//! pose, capped in speed. What every free-space motion of the skills uses.

use handsight_robot::{EePose, Twist};
use nalgebra::{Isometry3, Vector3};

/// The twist (world frame) that moves `current` toward `target`: linear
/// `gain * error` capped at `max_speed_m_per_s`, angular `rotation_gain *
/// error` capped at 1 rad/s.
pub fn track_pose(
    current: &EePose,
    target: &Isometry3<f64>,
    gain_per_s: f64,
    rotation_gain_per_s: f64,
    max_speed_m_per_s: f64,
) -> Twist {
    let dp: Vector3<f64> = target.translation.vector - current.position_m;
    let mut v = dp * gain_per_s;
    if v.norm() > max_speed_m_per_s {
        v *= max_speed_m_per_s / v.norm();
    }
    let dr = (target.rotation * current.orientation.inverse()).scaled_axis();
    let mut w = dr * rotation_gain_per_s;
    if w.norm() > 1.0 {
        w /= w.norm();
    }
    Twist::new(v, w)
}

/// The twist that moves `current` toward `target` at `speed_m_per_s`
/// whatever the distance (for intermediate waypoints, which the hand
/// passes through rather than stops at); orientation as [`track_pose`].
pub fn move_through(
    current: &EePose,
    target: &Isometry3<f64>,
    rotation_gain_per_s: f64,
    speed_m_per_s: f64,
) -> Twist {
    let dp: Vector3<f64> = target.translation.vector - current.position_m;
    let n = dp.norm();
    let v = if n > 1e-9 {
        dp * (speed_m_per_s / n)
    } else {
        Vector3::zeros()
    };
    let t = track_pose(current, target, 0.0, rotation_gain_per_s, 0.0);
    Twist::new(v, t.angular)
}

/// Distance from `current` to `target`'s position, m.
pub fn distance_m(current: &EePose, target: &Isometry3<f64>) -> f64 {
    (target.translation.vector - current.position_m).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn far_targets_are_approached_at_the_speed_cap_near_ones_proportionally() {
        let here = EePose::identity();
        let far = Isometry3::translation(1.0, 0.0, 0.0);
        let t = track_pose(&here, &far, 4.0, 3.0, 0.05);
        assert!((t.linear - Vector3::new(0.05, 0.0, 0.0)).norm() < 1e-12);
        let near = Isometry3::translation(0.0, 0.005, 0.0);
        let t = track_pose(&here, &near, 4.0, 3.0, 0.05);
        assert!((t.linear - Vector3::new(0.0, 0.02, 0.0)).norm() < 1e-12);
        let turned = Isometry3::from_parts(
            Vector3::zeros().into(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.1),
        );
        let t = track_pose(&here, &turned, 4.0, 3.0, 0.05);
        assert!((t.angular - Vector3::new(0.0, 0.0, 0.3)).norm() < 1e-9);
    }
}
