//! Between the planner's hand frame and the robot's, and from an
//! observation to a controller's measurement.
//!
//! The planner's hand frame has x along the palm normal, y across the palm
//! and z up (`handsight-planning`); the robot's hand frame has x along the
//! fingers, y across the palm and z out of the palm (`handsight-robot`).
//! With the fingers pointing down the two differ by a fixed rotation.

use handsight_control::HandMeasurement;
use handsight_perception::{skin_wrenches, RepresentationConfig};
use handsight_robot::{HandObservation, Wrench};
use nalgebra::{Isometry3, Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::mission::MissionError;

/// The robot hand orientation for a planner hand orientation: robot x =
/// -planner z (fingers down), robot y = planner y, robot z = planner x
/// (palm normal).
pub fn robot_orientation(planner: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let fixed = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
        Vector3::new(0.0, 0.0, -1.0),
        Vector3::new(0.0, 1.0, 0.0),
        Vector3::new(1.0, 0.0, 0.0),
    ]));
    planner * UnitQuaternion::from_rotation_matrix(&fixed)
}

/// The robot hand pose for a planner hand pose (same centre).
pub fn robot_pose(planner: &Isometry3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(planner.translation, robot_orientation(&planner.rotation))
}

/// The palm normal (robot hand z) in the world.
pub fn palm_normal(hand: &HandObservation) -> Vector3<f64> {
    hand.pose.orientation * Vector3::z()
}

/// One controller step's measurement of `hand`: the wrist F/T reading, the
/// skin's force virtual wrench (eq. 7-10) and the hand orientation.
///
/// Eq. 7-10 sum each cell's force along its *outward* normal; the
/// controllers want the external wrench *on* the hand, which a pressed cell
/// feels pointing into the hand. The skin wrench is therefore negated here.
/// `tare` (from [`skin_tare`] with the hand free) is subtracted: the skin's
/// per-cell offsets sum to a few tenths of a newton over 44 cells, as much
/// as the 0.3 N contact threshold.
pub fn hand_measurement(
    hand: &HandObservation,
    dt_s: f64,
    representation: &RepresentationConfig,
    tare: &Wrench,
) -> Result<HandMeasurement, MissionError> {
    Ok(HandMeasurement {
        dt_s,
        wrist_wrench: Some(hand.wrist_wrench),
        skin_wrench: Some(skin_tare(hand, representation)? - *tare),
        world_from_hand: hand.pose.orientation,
    })
}

/// The skin's external wrench on the hand (hand frame) as read now: taken
/// with the hand free, it is the tare that [`hand_measurement`] subtracts.
pub fn skin_tare(
    hand: &HandObservation,
    representation: &RepresentationConfig,
) -> Result<Wrench, MissionError> {
    Ok(-skin_wrenches(hand, representation)?.force)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_planner_hand_at_yaw_zero_has_its_palm_forward_and_fingers_down() {
        let q = robot_orientation(&UnitQuaternion::identity());
        assert!((q * Vector3::z() - Vector3::x()).norm() < 1e-12);
        assert!((q * Vector3::x() + Vector3::z()).norm() < 1e-12);
        let yawed = robot_orientation(&UnitQuaternion::from_axis_angle(
            &Vector3::z_axis(),
            std::f64::consts::FRAC_PI_2,
        ));
        assert!((yawed * Vector3::z() - Vector3::y()).norm() < 1e-12);
    }
}
