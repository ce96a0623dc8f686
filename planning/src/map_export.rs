//! The map as data for recordings: every voxel that is not unknown, with
//! its state, plus the labelled objects, collision regions and coverage.

use serde::{Deserialize, Serialize};

use crate::{Arm, Coverage, VoxelMap, VoxelState};

/// One observed voxel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VoxelRecord {
    /// `[ix, iy, iz]`.
    pub index: [usize; 3],
    /// Centre in the world frame.
    pub centre_m: [f64; 3],
    /// `free` or `contact`.
    pub state: VoxelState,
}

/// One labelled object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectRecord {
    /// Object id.
    pub id: u32,
    /// Class name.
    pub class: String,
    /// Classifier confidence.
    pub confidence: f64,
    /// Whether it is the target.
    pub is_target: bool,
    /// Its bounds' minimum corner.
    pub min_m: [f64; 3],
    /// Its bounds' maximum corner.
    pub max_m: [f64; 3],
    /// Number of contact voxels.
    pub voxel_count: usize,
}

/// One collision region.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RegionRecord {
    /// Minimum corner.
    pub min_m: [f64; 3],
    /// Maximum corner.
    pub max_m: [f64; 3],
}

/// Everything a recording needs to redraw the map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapSnapshot {
    /// Voxel edge length.
    pub voxel_size_m: f64,
    /// The map's minimum corner.
    pub origin_m: [f64; 3],
    /// Voxels along x, y, z.
    pub dims: [usize; 3],
    /// Every voxel that is not unknown.
    pub voxels: Vec<VoxelRecord>,
    /// Labelled objects.
    pub objects: Vec<ObjectRecord>,
    /// Collision regions of the non-target objects.
    pub collision_regions: Vec<RegionRecord>,
    /// Coverage of the left region.
    pub coverage_left: Coverage,
    /// Coverage of the right region.
    pub coverage_right: Coverage,
}

impl VoxelMap {
    /// Every voxel that is not unknown, in storage order.
    pub fn observed_voxels(&self) -> Vec<VoxelRecord> {
        self.states
            .iter()
            .enumerate()
            .filter(|(_, s)| **s != VoxelState::Unknown)
            .map(|(i, s)| {
                let v = self.grid.unflat(i);
                VoxelRecord {
                    index: v,
                    centre_m: self.grid.centre_m(v).coords.into(),
                    state: *s,
                }
            })
            .collect()
    }

    /// The whole map as data.
    pub fn snapshot(&self) -> MapSnapshot {
        MapSnapshot {
            voxel_size_m: self.grid.voxel_size_m(),
            origin_m: self.grid.origin_m().coords.into(),
            dims: self.grid.dims(),
            voxels: self.observed_voxels(),
            objects: self
                .objects
                .iter()
                .map(|o| {
                    let b = self.bounds_of(o);
                    ObjectRecord {
                        id: o.id.0,
                        class: o.label.class.clone(),
                        confidence: o.label.confidence,
                        is_target: o.label.is_target,
                        min_m: b.min_m.coords.into(),
                        max_m: b.max_m.coords.into(),
                        voxel_count: o.voxels.len(),
                    }
                })
                .collect(),
            collision_regions: self
                .collision_regions()
                .iter()
                .map(|r| RegionRecord {
                    min_m: r.min_m.coords.into(),
                    max_m: r.max_m.coords.into(),
                })
                .collect(),
            coverage_left: self.coverage(Arm::Left),
            coverage_right: self.coverage(Arm::Right),
        }
    }
}
