//! Coverage: the share of an arm region's voxels that are no longer unknown.
//! A voxel inside a labelled object's bounds also counts as explored: the
//! inside of an object can never be touched, and the paper's exploration
//! ends when every voxel is explored.

use serde::{Deserialize, Serialize};

use crate::{Arm, VoxelMap, VoxelState};

/// How much of one arm's region is explored.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Coverage {
    /// Explored voxels.
    pub explored: usize,
    /// All voxels of the region.
    pub total: usize,
}

impl Coverage {
    /// `explored / total`, in [0, 1].
    pub fn fraction(&self) -> f64 {
        if self.total == 0 {
            1.0
        } else {
            self.explored as f64 / self.total as f64
        }
    }
}

impl VoxelMap {
    /// Explored and total voxels in an arm's region.
    pub fn coverage(&self, arm: Arm) -> Coverage {
        let region = self.arm_region(arm);
        let [nx, _, nz] = self.grid.dims();
        let bounds: Vec<_> = self.objects.iter().map(|o| self.bounds_of(o)).collect();
        let mut explored = 0;
        for ix in 0..nx {
            for iy in region.iy_begin..region.iy_end {
                let start = self.grid.column_start(ix, iy);
                for iz in 0..nz {
                    if self.states[start + iz] != VoxelState::Unknown {
                        explored += 1;
                        continue;
                    }
                    let c = self.grid.centre_m([ix, iy, iz]);
                    if bounds.iter().any(|b| {
                        (b.min_m.x..=b.max_m.x).contains(&c.x)
                            && (b.min_m.y..=b.max_m.y).contains(&c.y)
                            && (b.min_m.z..=b.max_m.z).contains(&c.z)
                    }) {
                        explored += 1;
                    }
                }
            }
        }
        Coverage {
            explored,
            total: nx * (region.iy_end - region.iy_begin) * nz,
        }
    }
}
