//! Coverage: the share of an arm region's voxels that are no longer unknown.
//!
//! Two rules say what counts:
//!
//! - A voxel inside a labelled object's bounds counts as explored: the
//!   inside of an object can never be touched.
//! - A voxel that is still unknown and that no hand pose the planner may
//!   use can contain (see `reachability.rs`: the collision margin round a
//!   non-target below its top, a gap narrower than the hand between an
//!   obstacle and the region border, the column under a keep-out) is
//!   *unreachable*. It is counted in [`Coverage::unreachable`], not as
//!   explored, and [`Coverage::fraction`] leaves it out of the total:
//!   exploration ends when every voxel the hand can reach is explored.
//!   [`Coverage::fraction_of_all`] keeps it in.
//!
//! [`VoxelMap::coverage`] knows nothing of the hand's search parameters and
//! reports `unreachable = 0`; [`VoxelMap::search_coverage`] applies the
//! rule for a configuration, as the searches do.

use serde::{Deserialize, Serialize};

use crate::connector::CentreBounds;
use crate::reachability::Reach;
use crate::zigzag::{arm_yaw, footprint, sweep_z};
use crate::{Arm, HandShape, PlanningConfig, VoxelMap, VoxelState};

/// How much of one arm's region is explored.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Coverage {
    /// Explored voxels: free, contact, or inside a labelled object's bounds.
    pub explored: usize,
    /// Unknown voxels the hand cannot reach (never also explored).
    #[serde(default)]
    pub unreachable: usize,
    /// All voxels of the region.
    pub total: usize,
}

impl Coverage {
    /// `explored / (total - unreachable)`, in [0, 1]: the share of what the
    /// hand can reach.
    pub fn fraction(&self) -> f64 {
        let reachable = self.total.saturating_sub(self.unreachable);
        if reachable == 0 {
            1.0
        } else {
            self.explored as f64 / reachable as f64
        }
    }

    /// `explored / total`, in [0, 1]: unreachable voxels count as unexplored.
    pub fn fraction_of_all(&self) -> f64 {
        if self.total == 0 {
            1.0
        } else {
            self.explored as f64 / self.total as f64
        }
    }

    /// The sum of two coverages (of disjoint voxel sets).
    pub fn plus(self, other: Coverage) -> Coverage {
        Coverage {
            explored: self.explored + other.explored,
            unreachable: self.unreachable + other.unreachable,
            total: self.total + other.total,
        }
    }
}

impl VoxelMap {
    /// Explored and total voxels in an arm's region, with no reachability
    /// rule (`unreachable` is 0).
    pub fn coverage(&self, arm: Arm) -> Coverage {
        self.coverage_with(arm, None)
    }

    /// Coverage of an arm's region with the unreachable-voxel rule for the
    /// hand and search settings in `cfg`, against the map's collision
    /// regions.
    pub fn search_coverage(&self, arm: Arm, cfg: &PlanningConfig) -> Coverage {
        let region = self.arm_region(arm);
        let hand = HandShape::from_config(&cfg.hand);
        let fp = footprint(&hand, arm_yaw(arm, cfg));
        let reach = Reach::new(
            CentreBounds::new(region.min_xy_m, region.max_xy_m, &fp),
            fp,
            &self.collision_regions(),
            &[],
            sweep_z(&region, &hand, cfg),
            &cfg.zigzag,
        );
        self.coverage_with(arm, Some(&reach))
    }

    /// Per voxel (grid order), whether it counts as explored: not unknown,
    /// or inside a labelled object's bounds.
    pub(crate) fn explored_mask(&self) -> Vec<bool> {
        let bounds: Vec<_> = self.objects.iter().map(|o| self.bounds_of(o)).collect();
        (0..self.states.len())
            .map(|i| {
                if self.states[i] != VoxelState::Unknown {
                    return true;
                }
                let c = self.grid.centre_m(self.grid.unflat(i));
                bounds.iter().any(|b| {
                    (b.min_m.x..=b.max_m.x).contains(&c.x)
                        && (b.min_m.y..=b.max_m.y).contains(&c.y)
                        && (b.min_m.z..=b.max_m.z).contains(&c.z)
                })
            })
            .collect()
    }

    /// Coverage of `arm`'s region, unreachable voxels judged by `reach`.
    pub(crate) fn coverage_with(&self, arm: Arm, reach: Option<&Reach>) -> Coverage {
        let region = self.arm_region(arm);
        let [nx, _, nz] = self.grid.dims();
        let bounds: Vec<_> = self.objects.iter().map(|o| self.bounds_of(o)).collect();
        let mut explored = 0;
        let mut unreachable = 0;
        for ix in 0..nx {
            for iy in region.iy_begin..region.iy_end {
                let start = self.grid.column_start(ix, iy);
                let mut column_min_z = None;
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
                        continue;
                    }
                    if let Some(reach) = reach {
                        let h = *column_min_z.get_or_insert_with(|| {
                            reach.column_min_z(&nalgebra::Point2::new(c.x, c.y))
                        });
                        if !reach.voxel_reachable(&c, h) {
                            unreachable += 1;
                        }
                    }
                }
            }
        }
        Coverage {
            explored,
            unreachable,
            total: nx * (region.iy_end - region.iy_begin) * nz,
        }
    }
}
