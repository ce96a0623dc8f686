//! Which voxels a line segment crosses: the 3-D DDA of Amanatides and Woo
//! ("A fast voxel traversal algorithm for ray tracing", 1987), the same
//! traversal OctoMap uses for ray insertion.

use nalgebra::Point3;

use crate::{VoxelGrid, VoxelIndex};

/// Calls `visit` for every voxel the segment `p0 -> p1` passes through, in
/// order from `p0`, after clipping the segment to the grid. Voxels the
/// segment only grazes (crossing length zero at an edge or corner) may or
/// may not be visited.
pub fn traverse_segment(
    grid: &VoxelGrid,
    p0: &Point3<f64>,
    p1: &Point3<f64>,
    mut visit: impl FnMut(VoxelIndex),
) {
    // One division per axis: everything below multiplies by reciprocals.
    let inv_s = 1.0 / grid.voxel_size_m();
    let o = grid.origin_m();
    let dims = grid.dims();
    let u0 = [
        (p0.x - o.x) * inv_s,
        (p0.y - o.y) * inv_s,
        (p0.z - o.z) * inv_s,
    ];
    let d = [
        (p1.x - p0.x) * inv_s,
        (p1.y - p0.y) * inv_s,
        (p1.z - p0.z) * inv_s,
    ];
    let inv_d = d.map(|x| if x == 0.0 { 0.0 } else { 1.0 / x });
    // Clip the parameter t in [0, 1] to the grid box [0, n] on every axis.
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for a in 0..3 {
        let n = dims[a] as f64;
        if d[a] == 0.0 {
            if !(u0[a] >= 0.0 && u0[a] < n) {
                return;
            }
        } else {
            let ta = -u0[a] * inv_d[a];
            let tb = (n - u0[a]) * inv_d[a];
            let (lo, hi) = if ta < tb { (ta, tb) } else { (tb, ta) };
            t0 = t0.max(lo);
            t1 = t1.min(hi);
        }
    }
    if t0.is_nan() || t1.is_nan() || t0 >= t1 {
        return;
    }
    let mut v = [0i64; 3];
    let mut step = [0i64; 3];
    let mut t_max = [f64::INFINITY; 3];
    let mut t_delta = [f64::INFINITY; 3];
    for a in 0..3 {
        let ua = u0[a] + t0 * d[a];
        let n = dims[a] as i64;
        // floor and ceil without a libm call (the baseline x86-64 target has
        // no rounding instruction); |ua| is small after clipping.
        let trunc = ua as i64;
        let floor = trunc - i64::from(ua < trunc as f64);
        let ceil = trunc + i64::from(ua > trunc as f64);
        let cell = if d[a] < 0.0 { ceil - 1 } else { floor };
        v[a] = cell.clamp(0, n - 1);
        if d[a] > 0.0 {
            step[a] = 1;
            t_max[a] = ((v[a] + 1) as f64 - u0[a]) * inv_d[a];
            t_delta[a] = inv_d[a];
        } else if d[a] < 0.0 {
            step[a] = -1;
            t_max[a] = (v[a] as f64 - u0[a]) * inv_d[a];
            t_delta[a] = -inv_d[a];
        }
    }
    loop {
        visit([v[0] as usize, v[1] as usize, v[2] as usize]);
        let a = if t_max[0] <= t_max[1] && t_max[0] <= t_max[2] {
            0
        } else if t_max[1] <= t_max[2] {
            1
        } else {
            2
        };
        if t_max[a] >= t1 {
            return;
        }
        v[a] += step[a];
        if v[a] < 0 || v[a] >= dims[a] as i64 {
            return;
        }
        t_max[a] += t_delta[a];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MapConfig;

    fn collect(p0: [f64; 3], p1: [f64; 3]) -> Vec<VoxelIndex> {
        let g = VoxelGrid::new(&MapConfig::default()).unwrap();
        let mut out = Vec::new();
        traverse_segment(&g, &Point3::from(p0), &Point3::from(p1), |v| out.push(v));
        out
    }

    #[test]
    fn axis_aligned_segment_visits_each_voxel_once() {
        // Along x through voxel centres: x from 0.31 (voxel 0) to 0.37 (voxel 3).
        let got = collect([0.31, -0.39, 0.01], [0.37, -0.39, 0.01]);
        assert_eq!(got, vec![[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]]);
    }

    #[test]
    fn negative_direction_is_ordered_from_start() {
        let got = collect([0.37, -0.39, 0.01], [0.31, -0.39, 0.01]);
        assert_eq!(got, vec![[3, 0, 0], [2, 0, 0], [1, 0, 0], [0, 0, 0]]);
    }

    #[test]
    fn segment_outside_the_grid_visits_nothing() {
        assert!(collect([0.0, 0.0, 0.05], [0.1, 0.0, 0.05]).is_empty());
        assert!(collect([0.5, 0.0, -0.2], [0.5, 0.0, -0.1]).is_empty());
    }

    #[test]
    fn segment_is_clipped_at_the_table() {
        // From above the table downwards through it: stops at iz = 0.
        let got = collect([0.31, -0.39, 0.05], [0.31, -0.39, -0.05]);
        assert_eq!(got, vec![[0, 0, 2], [0, 0, 1], [0, 0, 0]]);
    }

    #[test]
    fn ending_just_before_a_face_does_not_enter_the_next_voxel() {
        let got = collect([0.31, -0.39, 0.01], [0.34 - 1e-9, -0.39, 0.01]);
        assert_eq!(got, vec![[0, 0, 0], [1, 0, 0]]);
    }
}
