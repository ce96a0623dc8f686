//! Which voxels a box-shaped hand surely passed through on its way from one
//! pose to the next.
//!
//! Between two poses the hand is assumed to move with linearly interpolated
//! position and spherically interpolated orientation. The motion is split
//! into steps in which no point of the hand turns further than
//! `rotation_step_m`; within a step the orientation is held at the step's
//! start and the box is shrunk by that bound, so every voxel reported lies
//! inside the true swept volume (the sweep never frees space the hand did
//! not visit). Within a step the test is exact: a voxel centre `p` is inside
//! the swept box if some `t` in `[0, 1]` puts `p - c(t)` inside the box on
//! all three axes (three slab intervals in `t`).

use nalgebra::{Isometry3, Point3, Vector3};

use crate::{VoxelGrid, VoxelIndex};

/// Calls `visit` for every voxel whose centre the hand box (half extents
/// `half_extents_m` in the hand frame) sweeps over from `from` to `to`.
pub fn sweep_box(
    grid: &VoxelGrid,
    half_extents_m: &Vector3<f64>,
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    rotation_step_m: f64,
    mut visit: impl FnMut(VoxelIndex),
) {
    let relative = to.rotation * from.rotation.inverse();
    let angle = relative.angle();
    let r_max = half_extents_m.norm();
    let steps = if angle > 0.0 {
        ((angle * r_max) / rotation_step_m).ceil().max(1.0) as usize
    } else {
        1
    };
    // Within one step the hand turns by at most angle / steps, moving any
    // point by at most 2 sin(delta / 2) r_max.
    let shrink = 2.0 * (angle / steps as f64 / 2.0).sin() * r_max;
    let h = half_extents_m.map(|x| x - shrink);
    if h.iter().any(|&x| x <= 0.0) {
        return;
    }
    for k in 0..steps {
        let a = from.lerp_slerp(to, k as f64 / steps as f64);
        let b = from.lerp_slerp(to, (k + 1) as f64 / steps as f64);
        sweep_translated_box(grid, &h, &a, &b.translation.vector, &mut visit);
    }
}

/// Exact centre-in-swept-box test for a box of orientation `start.rotation`
/// translated from `start.translation` to `end_centre`.
fn sweep_translated_box(
    grid: &VoxelGrid,
    h: &Vector3<f64>,
    start: &Isometry3<f64>,
    end_centre: &Vector3<f64>,
    visit: &mut impl FnMut(VoxelIndex),
) {
    let r = start.rotation.to_rotation_matrix();
    let rm = r.matrix();
    let c0 = start.translation.vector;
    let c1 = *end_centre;
    // World half extents of the oriented box.
    let world_half = Vector3::from_fn(|i, _| {
        rm[(i, 0)].abs() * h.x + rm[(i, 1)].abs() * h.y + rm[(i, 2)].abs() * h.z
    });
    let lo = c0.inf(&c1) - world_half;
    let hi = c0.sup(&c1) + world_half;
    let (x0, x1) = grid.centre_range(0, lo.x, hi.x);
    let (y0, y1) = grid.centre_range(1, lo.y, hi.y);
    let (z0, z1) = grid.centre_range(2, lo.z, hi.z);
    if x0 > x1 || y0 > y1 || z0 > z1 {
        return;
    }
    let rt = rm.transpose();
    // Motion in the box frame.
    let d = rt * (c1 - c0);
    let dz_local = rt * Vector3::new(0.0, 0.0, grid.voxel_size_m());
    for ix in x0..=x1 {
        for iy in y0..=y1 {
            let p: Point3<f64> = grid.centre_m([ix, iy, z0]);
            let mut q = rt * (p.coords - c0);
            for iz in z0..=z1 {
                if inside_swept_slabs(&q, &d, h) {
                    visit([ix, iy, iz]);
                }
                q += dz_local;
            }
        }
    }
}

/// Whether some `t` in `[0, 1]` has `|q_i - t d_i| <= h_i` on every axis.
#[inline]
fn inside_swept_slabs(q: &Vector3<f64>, d: &Vector3<f64>, h: &Vector3<f64>) -> bool {
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for i in 0..3 {
        if d[i].abs() < 1e-12 {
            if q[i].abs() > h[i] {
                return false;
            }
        } else {
            let a = (q[i] - h[i]) / d[i];
            let b = (q[i] + h[i]) / d[i];
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            t0 = t0.max(lo);
            t1 = t1.min(hi);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MapConfig;
    use nalgebra::{Translation3, UnitQuaternion};

    fn grid() -> VoxelGrid {
        VoxelGrid::new(&MapConfig::default()).unwrap()
    }

    fn collect(h: Vector3<f64>, from: Isometry3<f64>, to: Isometry3<f64>) -> Vec<VoxelIndex> {
        let mut v = Vec::new();
        sweep_box(&grid(), &h, &from, &to, 0.005, |x| v.push(x));
        v.sort();
        v.dedup();
        v
    }

    #[test]
    fn static_box_marks_centres_inside_it() {
        // Box 4 x 4 x 4 cm centred on a voxel corner: covers 2 x 2 x 2 centres.
        let pose = Isometry3::translation(0.34, -0.36, 0.04);
        let got = collect(Vector3::new(0.02, 0.02, 0.02), pose, pose);
        assert_eq!(got.len(), 8);
        assert!(got.contains(&[1, 1, 1]) && got.contains(&[2, 2, 2]));
    }

    #[test]
    fn translation_marks_the_whole_corridor() {
        let from = Isometry3::translation(0.34, -0.36, 0.04);
        let to = Isometry3::translation(0.44, -0.36, 0.04);
        let got = collect(Vector3::new(0.02, 0.02, 0.02), from, to);
        // x centres 0.33 .. 0.45 (7 voxels) x 2 x 2.
        assert_eq!(got.len(), 7 * 4);
    }

    #[test]
    fn rotation_is_conservative() {
        let h = Vector3::new(0.05, 0.01, 0.01);
        let from = Isometry3::from_parts(
            Translation3::new(0.6, 0.0, 0.04),
            UnitQuaternion::identity(),
        );
        let to = Isometry3::from_parts(
            Translation3::new(0.6, 0.0, 0.04),
            UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2),
        );
        let g = grid();
        for v in collect(h, from, to) {
            let p = g.centre_m(v);
            // Every marked centre is within the disc the long axis sweeps.
            let r = ((p.x - 0.6).powi(2) + p.y.powi(2)).sqrt();
            assert!(r <= (0.05f64.powi(2) + 0.01f64.powi(2)).sqrt() + 1e-9);
            // and in the quarter turn's quadrants (1 and 3), widened by the
            // box's half width.
            let (dx, dy) = (p.x - 0.6, p.y);
            assert!(dx * dy >= 0.0 || dx.abs().min(dy.abs()) <= 0.011, "{p:?}");
        }
    }
}
