//! One skin cell's reading at one time step.

use nalgebra::{Isometry3, Vector3};
use serde::{Deserialize, Serialize};

/// What one cell reports in one frame. Forces are the calibrated outputs of
/// the cell's three capacitive sub-electrodes, compressive and along the
/// cell's local z; proximity is the optical sensor's raw output and its
/// calibrated distance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkinCellReading {
    /// The cell frame in the hand frame (local z is the outward normal).
    pub pose_in_hand: Isometry3<f64>,
    /// Raw proximity output, dimensionless, in `[0, 1]`: 0 when nothing is
    /// in range, rising as a surface comes closer.
    pub proximity_raw: f64,
    /// Calibrated distance to the surface along the normal, m; `None` when
    /// nothing is detected within range (the paper's `rho = d_max` case).
    pub distance_m: Option<f64>,
    /// The three sub-electrode forces, N (compression positive).
    pub forces_n: [f64; 3],
    /// False when the cell's data did not arrive this frame (dropout, dead
    /// cell): the numbers are then the last valid ones or zero, never new.
    pub valid: bool,
}

impl SkinCellReading {
    /// A valid reading of a cell that sees nothing and feels nothing.
    pub fn idle(pose_in_hand: Isometry3<f64>) -> Self {
        Self {
            pose_in_hand,
            proximity_raw: 0.0,
            distance_m: None,
            forces_n: [0.0; 3],
            valid: true,
        }
    }

    /// The cell's total normal force, N: the sum of its three sub-electrodes.
    pub fn total_force_n(&self) -> f64 {
        self.forces_n.iter().sum()
    }

    /// The cell's outward unit normal in the hand frame.
    pub fn normal_in_hand(&self) -> Vector3<f64> {
        self.pose_in_hand.rotation * Vector3::z()
    }
}
