//! The voxel grid's geometry: dimensions, indexing, and world <-> voxel
//! conversions. Storage is column-major in z so that one column (x, y) is a
//! contiguous run of `nz` voxels.

use nalgebra::Point3;

use crate::{MapConfig, PlanningError};

/// Integer voxel coordinates `[ix, iy, iz]`.
pub type VoxelIndex = [usize; 3];

/// A regular grid of cubic voxels over an axis-aligned workspace.
#[derive(Debug, Clone, PartialEq)]
pub struct VoxelGrid {
    origin_m: Point3<f64>,
    voxel_size_m: f64,
    dims: [usize; 3],
}

impl VoxelGrid {
    /// A grid over the configured workspace (extent rounded up to whole voxels).
    pub fn new(config: &MapConfig) -> Result<Self, PlanningError> {
        config.validate()?;
        let dims = config
            .extent_m
            .map(|e| ((e / config.voxel_size_m) - 1e-9).ceil().max(1.0) as usize);
        Ok(Self {
            origin_m: Point3::from(config.origin_m),
            voxel_size_m: config.voxel_size_m,
            dims,
        })
    }

    /// Number of voxels along x, y, z.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Voxel edge length.
    pub fn voxel_size_m(&self) -> f64 {
        self.voxel_size_m
    }

    /// The workspace's minimum corner (its z is the table surface).
    pub fn origin_m(&self) -> Point3<f64> {
        self.origin_m
    }

    /// The workspace's maximum corner.
    pub fn max_corner_m(&self) -> Point3<f64> {
        let [nx, ny, nz] = self.dims;
        self.origin_m + nalgebra::Vector3::new(nx as f64, ny as f64, nz as f64) * self.voxel_size_m
    }

    /// Total number of voxels.
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Whether the grid holds no voxels (never true for a validated config).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Flat storage index of a voxel.
    #[inline]
    pub fn flat(&self, v: VoxelIndex) -> usize {
        (v[0] * self.dims[1] + v[1]) * self.dims[2] + v[2]
    }

    /// Voxel coordinates of a flat index.
    #[inline]
    pub fn unflat(&self, i: usize) -> VoxelIndex {
        let nz = self.dims[2];
        let ny = self.dims[1];
        [i / (ny * nz), (i / nz) % ny, i % nz]
    }

    /// Flat index of the first voxel of column (ix, iy).
    #[inline]
    pub fn column_start(&self, ix: usize, iy: usize) -> usize {
        (ix * self.dims[1] + iy) * self.dims[2]
    }

    /// The voxel containing a world point, or `None` outside the grid. A
    /// point on a face between two voxels belongs to the upper one.
    #[inline]
    pub fn locate(&self, p: &Point3<f64>) -> Option<VoxelIndex> {
        let mut v = [0usize; 3];
        for (axis, slot) in v.iter_mut().enumerate() {
            let u = (p[axis] - self.origin_m[axis]) / self.voxel_size_m;
            if !(u >= 0.0 && u < self.dims[axis] as f64) {
                return None;
            }
            *slot = u as usize;
        }
        Some(v)
    }

    /// World position of a voxel's centre.
    #[inline]
    pub fn centre_m(&self, v: VoxelIndex) -> Point3<f64> {
        Point3::new(
            self.origin_m.x + (v[0] as f64 + 0.5) * self.voxel_size_m,
            self.origin_m.y + (v[1] as f64 + 0.5) * self.voxel_size_m,
            self.origin_m.z + (v[2] as f64 + 0.5) * self.voxel_size_m,
        )
    }

    /// Minimum corner of a voxel.
    pub fn voxel_min_m(&self, v: VoxelIndex) -> Point3<f64> {
        Point3::new(
            self.origin_m.x + v[0] as f64 * self.voxel_size_m,
            self.origin_m.y + v[1] as f64 * self.voxel_size_m,
            self.origin_m.z + v[2] as f64 * self.voxel_size_m,
        )
    }

    /// Range of voxel indices along `axis` whose centres lie in
    /// `[lo_m, hi_m]` (world), clamped to the grid; empty as `(1, 0)`.
    #[inline]
    pub fn centre_range(&self, axis: usize, lo_m: f64, hi_m: f64) -> (usize, usize) {
        let o = self.origin_m[axis];
        let lo = ((lo_m - o) / self.voxel_size_m - 0.5).ceil().max(0.0);
        let hi = ((hi_m - o) / self.voxel_size_m - 0.5)
            .floor()
            .min(self.dims[axis] as f64 - 1.0);
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return (1, 0);
        }
        (lo as usize, hi as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> VoxelGrid {
        VoxelGrid::new(&MapConfig::default()).unwrap()
    }

    #[test]
    fn default_dims_are_30_by_40_by_8() {
        // 0.15 m / 0.02 m = 7.5, rounded up to whole voxels.
        assert_eq!(grid().dims(), [30, 40, 8]);
    }

    #[test]
    fn flat_and_unflat_round_trip() {
        let g = grid();
        for i in [0, 1, 7, 8, 319, 9599] {
            assert_eq!(g.flat(g.unflat(i)), i);
        }
    }

    #[test]
    fn locate_inverts_centre() {
        let g = grid();
        let v = [3, 17, 5];
        assert_eq!(g.locate(&g.centre_m(v)), Some(v));
        assert_eq!(g.locate(&Point3::new(0.0, 0.0, 0.0)), None);
        assert_eq!(g.locate(&Point3::new(0.31, 0.0, -0.001)), None);
    }

    #[test]
    fn centre_range_is_inclusive_of_centres() {
        let g = grid();
        // centres along x at 0.31, 0.33, ...
        assert_eq!(g.centre_range(0, 0.31 - 1e-9, 0.35 + 1e-9), (0, 2));
        assert_eq!(g.centre_range(0, 0.311, 0.349), (1, 1));
        assert_eq!(g.centre_range(0, 0.312, 0.32), (1, 0));
    }
}
