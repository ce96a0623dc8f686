//! One frame of eq. 1 from the robot's hand observations.
//!
//! The point cloud and the raw skin signals cover both hands (an inactive
//! hand's entries are zero and its points masked out). The pose, the wrist
//! wrench and the virtual skin wrenches are single-hand quantities in the
//! paper (7-D, 6-D, 2 x 6): they come from the *primary* hand, the left one
//! when it is active, else the right. In a bimanual frame the right hand
//! therefore enters only through its points and raw signals. With
//! `points_relative_to_hand`, the active points are given relative to the
//! primary hand's position (world axes).

use handsight_robot::{HandObservation, PerHand, CELLS_PER_HAND};

use crate::tactile_point_cloud::displacement_m;
use crate::{
    skin_wrenches, tactile_point_cloud, FrameFeatures, PerceptionError, RepresentationConfig, CELLS,
};

/// The frame's features and its hand mask. `None` marks an inactive hand;
/// at least one must be active.
pub fn frame_features(
    hands: PerHand<Option<&HandObservation>>,
    config: &RepresentationConfig,
) -> Result<(FrameFeatures, [bool; CELLS]), PerceptionError> {
    let cloud = tactile_point_cloud(hands, config)?;
    let mut f = FrameFeatures::default();
    for (dst, src) in f.point_cloud.iter_mut().zip(&cloud.points) {
        for (d, s) in dst.iter_mut().zip(src) {
            *d = *s as f32;
        }
    }
    for (hand, obs) in hands.iter() {
        let Some(obs) = obs else { continue };
        for (k, cell) in obs.skin.cells.iter().enumerate() {
            let i = hand.index() * CELLS_PER_HAND + k;
            if cell.valid {
                f.raw_skin[i] = cell.proximity_raw as f32;
                f.raw_skin[CELLS + i] = cell.total_force_n() as f32;
            }
            f.raw_skin[2 * CELLS + i] = displacement_m(cell.distance_m, cell.valid, config) as f32;
        }
    }
    // tactile_point_cloud has already refused a frame with no active hand.
    let Some(obs) = hands.left.or(hands.right) else {
        return Err(PerceptionError::BadInput {
            what: "frame".into(),
            reason: "no active hand".into(),
        });
    };
    for (d, s) in f
        .skin_wrenches
        .iter_mut()
        .zip(skin_wrenches(obs, config)?.to_array())
    {
        *d = s as f32;
    }
    if config.points_relative_to_hand {
        let origin = obs.pose.position_m;
        for (point, active) in f.point_cloud.iter_mut().zip(&cloud.mask) {
            if *active {
                for (c, o) in point.iter_mut().zip(origin.iter()) {
                    *c -= *o as f32;
                }
            }
        }
    }
    for (d, s) in f.pose.iter_mut().zip(obs.pose.to_array()) {
        *d = s as f32;
    }
    for (d, s) in f
        .wrist_wrench
        .iter_mut()
        .zip(obs.wrist_wrench.to_vector().iter())
    {
        *d = *s as f32;
    }
    Ok((f, cloud.mask))
}
