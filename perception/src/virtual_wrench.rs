//! The two virtual skin wrenches (eq. 7-10), in the hand frame about its
//! origin.
//!
//! Each cell contributes a force along its local z (the outward normal, as
//! eq. 7 writes it): `w_f * (f_1 + f_2 + f_3)` for the force wrench and
//! `w_p * p` (raw proximity) for the proximity wrench. Rotated into the hand
//! frame and summed: `F = sum R_k f_k`, `tau = sum t_k x (R_k f_k)` (eq.
//! 8-9). Cells whose data did not arrive contribute nothing.

use handsight_robot::{HandObservation, Wrench, CELLS_PER_HAND};
use nalgebra::Vector3;

use crate::tactile_point_cloud::robot_error;
use crate::{PerceptionError, RepresentationConfig};

/// A hand's two virtual wrenches.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SkinWrenches {
    /// `W_skin,force` (N, N m).
    pub force: Wrench,
    /// `W_skin,prox` (virtual N, N m).
    pub proximity: Wrench,
}

impl SkinWrenches {
    /// The 12 numbers of the classifier's M3 stream: force wrench then
    /// proximity wrench, each `[fx, fy, fz, tx, ty, tz]`.
    pub fn to_array(&self) -> [f64; 12] {
        let mut out = [0.0; 12];
        out[..6].copy_from_slice(self.force.to_vector().as_slice());
        out[6..].copy_from_slice(self.proximity.to_vector().as_slice());
        out
    }
}

/// Both virtual wrenches of one hand.
pub fn skin_wrenches(
    hand: &HandObservation,
    config: &RepresentationConfig,
) -> Result<SkinWrenches, PerceptionError> {
    hand.validate("hand", CELLS_PER_HAND).map_err(robot_error)?;
    let mut w = SkinWrenches::default();
    for cell in hand.skin.cells.iter().filter(|c| c.valid) {
        let n = cell.normal_in_hand();
        let t = cell.pose_in_hand.translation.vector;
        let force: Vector3<f64> = n * (config.force_gain * cell.total_force_n());
        let proximity: Vector3<f64> = n * (config.proximity_gain_n * cell.proximity_raw);
        w.force += Wrench::from_force_at(force, t);
        w.proximity += Wrench::from_force_at(proximity, t);
    }
    Ok(w)
}
