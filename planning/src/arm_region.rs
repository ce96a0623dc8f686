//! The two arms and the non-overlapping table regions they search (paper
//! 003, III-B a: "each arm assigned to a distinct, non-overlapping region").

use serde::{Deserialize, Serialize};

use crate::VoxelMap;

/// One of the two arms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Arm {
    /// The left arm (positive y side).
    Left,
    /// The right arm (negative y side).
    Right,
}

impl Arm {
    /// The other arm.
    pub fn other(self) -> Arm {
        match self {
            Arm::Left => Arm::Right,
            Arm::Right => Arm::Left,
        }
    }
}

/// An arm's search region: whole voxel columns `ix in 0..nx`,
/// `iy in iy_begin..iy_end`, the full height of the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmRegion {
    /// Whose region.
    pub arm: Arm,
    /// First voxel column along y (inclusive).
    pub iy_begin: usize,
    /// Last voxel column along y (exclusive).
    pub iy_end: usize,
    /// Minimum corner in the table plane, metres.
    pub min_xy_m: [f64; 2],
    /// Maximum corner in the table plane, metres.
    pub max_xy_m: [f64; 2],
    /// Table height (the map's floor).
    pub table_z_m: f64,
}

impl ArmRegion {
    /// Its table-plane box (`[min, max]`) grown by `reach_m` on every side,
    /// then cut to `within` (`[min, max]`, e.g. the workspace box less a
    /// margin). Disjoint from `within` on an axis, the box is empty there
    /// (its min above its max): no point is inside.
    pub fn grown_xy_m(&self, reach_m: f64, within: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
        let [lo, hi] = within;
        let mut out = [[0.0; 2]; 2];
        for k in 0..2 {
            out[0][k] = (self.min_xy_m[k] - reach_m).max(lo[k]);
            out[1][k] = (self.max_xy_m[k] + reach_m).min(hi[k]);
        }
        out
    }
}

impl VoxelMap {
    /// The region an arm searches. The right arm gets `iy < split`, the left
    /// arm the rest: together they tile the map without overlap.
    pub fn arm_region(&self, arm: Arm) -> ArmRegion {
        let [nx, ny, _] = self.grid.dims();
        let (iy_begin, iy_end) = match arm {
            Arm::Right => (0, self.split_iy),
            Arm::Left => (self.split_iy, ny),
        };
        let lo = self.grid.voxel_min_m([0, iy_begin, 0]);
        let hi = self.grid.voxel_min_m([nx, iy_end, 0]);
        ArmRegion {
            arm,
            iy_begin,
            iy_end,
            min_xy_m: [lo.x, lo.y],
            max_xy_m: [hi.x, hi.y],
            table_z_m: lo.z,
        }
    }
}
