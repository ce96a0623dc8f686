//! The tactile point cloud `P_t` (eq. 4-6) and its hand mask.
//!
//! Each cell `k` gives one point: its centre displaced along its outward
//! normal by `rho = min(d, d_max)` (`d_max` when nothing is detected, eq. 5),
//! placed in the world by the hand's pose ("anchored to the EE pose"):
//! `p = T_world_hand * (t_k + rho * n_k)`. Colours (eq. 6): `r` the
//! normalised proximity (the raw proximity, already in `[0, 1]`),
//! `g = 1 - rho / d_max`, `b` the normalised force
//! `min(sum of sub-electrode forces / force_full_scale_n, 1)`, floored at 0.
//! A cell whose data did not arrive (`valid == false`) is read as seeing and
//! feeling nothing: `rho = d_max`, `r = g = b = 0`.

use handsight_robot::{HandObservation, PerHand, CELLS_PER_HAND};
use nalgebra::{Point3, Vector3};

use crate::{PerceptionError, RepresentationConfig, CELLS, POINT_FEATURES};

/// The 88-point cloud of both hands (left `0..44`, right `44..88`) and which
/// points are active.
#[derive(Clone, Debug, PartialEq)]
pub struct TactilePointCloud {
    /// `x, y, z` (m, world frame), `r, g, b` per point; zeros for an
    /// inactive hand.
    pub points: [[f64; POINT_FEATURES]; CELLS],
    /// True for the points of an active hand.
    pub mask: [bool; CELLS],
}

/// One cell's `rho` (eq. 5), m.
pub fn displacement_m(distance_m: Option<f64>, valid: bool, config: &RepresentationConfig) -> f64 {
    match distance_m {
        Some(d) if valid => d.min(config.max_distance_m),
        _ => config.max_distance_m,
    }
}

/// The 44 points of one hand (eq. 4-6). Errors on a skin that is not 44
/// cells or has non-finite values.
pub fn hand_points(
    hand: &HandObservation,
    config: &RepresentationConfig,
) -> Result<[[f64; POINT_FEATURES]; CELLS_PER_HAND], PerceptionError> {
    hand.validate("hand", CELLS_PER_HAND).map_err(robot_error)?;
    let world_from_hand = hand.pose.to_isometry();
    let mut out = [[0.0; POINT_FEATURES]; CELLS_PER_HAND];
    for (p, cell) in out.iter_mut().zip(&hand.skin.cells) {
        let rho = displacement_m(cell.distance_m, cell.valid, config);
        let local = cell.pose_in_hand.translation.vector + rho * cell.normal_in_hand();
        let world = world_from_hand * Point3::from(local);
        let (r, b) = if cell.valid {
            (
                cell.proximity_raw,
                (cell.total_force_n() / config.force_full_scale_n).clamp(0.0, 1.0),
            )
        } else {
            (0.0, 0.0)
        };
        let g = if cell.valid {
            1.0 - rho / config.max_distance_m
        } else {
            0.0
        };
        *p = [world.x, world.y, world.z, r, g, b];
    }
    Ok(out)
}

/// The point cloud of the active hands: `None` marks a hand that does not
/// take part (its 44 points are masked out). At least one hand must be given.
pub fn tactile_point_cloud(
    hands: PerHand<Option<&HandObservation>>,
    config: &RepresentationConfig,
) -> Result<TactilePointCloud, PerceptionError> {
    if hands.left.is_none() && hands.right.is_none() {
        return Err(PerceptionError::BadInput {
            what: "tactile point cloud".into(),
            reason: "no active hand".into(),
        });
    }
    let mut cloud = TactilePointCloud {
        points: [[0.0; POINT_FEATURES]; CELLS],
        mask: [false; CELLS],
    };
    for (hand, obs) in hands.iter() {
        if let Some(obs) = obs {
            let offset = hand.index() * CELLS_PER_HAND;
            let points = hand_points(obs, config)?;
            cloud.points[offset..offset + CELLS_PER_HAND].copy_from_slice(&points);
            cloud.mask[offset..offset + CELLS_PER_HAND].fill(true);
        }
    }
    Ok(cloud)
}

/// The world position (m) of point `k` of a point cloud.
pub fn point_position_m(points: &[[f64; POINT_FEATURES]], k: usize) -> Vector3<f64> {
    Vector3::new(points[k][0], points[k][1], points[k][2])
}

pub(crate) fn robot_error(e: handsight_robot::RobotError) -> PerceptionError {
    PerceptionError::BadInput {
        what: "observation".into(),
        reason: e.to_string(),
    }
}
