//! Between the planner's hand frame and the robot's, and from an
//! observation to a controller's measurement.
//!
//! The planner's hand frame has x along the palm normal, y across the palm
//! and z up (`handsight-planning`); the robot's hand frame has x along the
//! fingers, y across the palm and z out of the palm (`handsight-robot`).
//! With the fingers pointing down the two differ by a fixed rotation.

use handsight_control::HandMeasurement;
use handsight_perception::{skin_wrenches, RepresentationConfig};
use handsight_robot::{Hand, HandObservation, Observation, Wrench};
use nalgebra::{Isometry3, Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::mission::MissionError;

/// The robot hand orientation for a planner hand orientation: robot x =
/// -planner z (fingers down), robot y = planner y, robot z = planner x
/// (palm normal).
pub fn robot_orientation(planner: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    planner * planner_from_robot()
}

fn planner_from_robot() -> UnitQuaternion<f64> {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(
        &[
            Vector3::new(0.0, 0.0, -1.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
        ],
    )))
}

/// The planner hand pose for a robot hand pose (same centre): the inverse
/// of [`robot_pose`].
pub fn planner_pose(robot: &Isometry3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        robot.translation,
        robot.rotation * planner_from_robot().inverse(),
    )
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
/// as the 0.3 N contact threshold. Cells reading less than `deadband_n`
/// count as untouched, so that the noise of 44 cells does not add up to a
/// contact either.
pub fn hand_measurement(
    hand: &HandObservation,
    dt_s: f64,
    representation: &RepresentationConfig,
    deadband_n: f64,
    tare: &Wrench,
) -> Result<HandMeasurement, MissionError> {
    Ok(HandMeasurement {
        dt_s,
        wrist_wrench: Some(hand.wrist_wrench),
        skin_wrench: Some(skin_tare(hand, representation, deadband_n)? - *tare),
        world_from_hand: hand.pose.orientation,
    })
}

/// The skin's external wrench on the hand (hand frame) as read now, cells
/// below `deadband_n` left out: taken with the hand free, it is the tare
/// that [`hand_measurement`] subtracts.
pub fn skin_tare(
    hand: &HandObservation,
    representation: &RepresentationConfig,
    deadband_n: f64,
) -> Result<Wrench, MissionError> {
    if deadband_n <= 0.0 {
        return Ok(-skin_wrenches(hand, representation)?.force);
    }
    let mut gated = hand.clone();
    for c in gated.skin.cells.iter_mut() {
        if c.total_force_n().abs() < deadband_n {
            c.forces_n = [0.0; 3];
        }
    }
    Ok(-skin_wrenches(&gated, representation)?.force)
}

/// The two wrists' summed vertical force, world frame, N.
pub fn wrists_world_z_n(obs: &Observation) -> f64 {
    Hand::BOTH
        .iter()
        .map(|h| {
            let o = &obs.hands[*h];
            (o.pose.to_isometry().rotation * o.wrist_wrench.force).z
        })
        .sum()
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
        let p = Isometry3::from_parts(
            Vector3::new(0.1, 0.2, 0.3).into(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.7),
        );
        let back = planner_pose(&robot_pose(&p));
        assert!((back.to_homogeneous() - p.to_homogeneous()).norm() < 1e-12);
    }
}
