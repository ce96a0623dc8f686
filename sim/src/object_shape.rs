//! Catalogue shapes as rapier collision shapes.

use rapier3d::prelude::{nalgebra, point, Isometry, Point, Real, SharedShape, Vector};

use crate::ObjectShape;

/// Points on each rim of a frustum's hull.
const FRUSTUM_RIM_POINTS: usize = 16;

/// The collision shape, centred on the object frame's origin (the body sits
/// `height / 2` above the table when standing).
pub fn collision_shape(shape: &ObjectShape) -> SharedShape {
    match shape {
        ObjectShape::Box { size_m } => SharedShape::cuboid(
            size_m[0] as Real / 2.0,
            size_m[1] as Real / 2.0,
            size_m[2] as Real / 2.0,
        ),
        // Rapier's cylinder axis is y; the catalogue's is z.
        ObjectShape::Cylinder { radius_m, height_m } => {
            let cylinder = SharedShape::cylinder(*height_m as Real / 2.0, *radius_m as Real);
            let upright = Isometry::rotation(Vector::x() * std::f32::consts::FRAC_PI_2);
            SharedShape::compound(vec![(upright, cylinder)])
        }
        ObjectShape::Sphere { radius_m } => SharedShape::ball(*radius_m as Real),
        ObjectShape::Frustum {
            bottom_radius_m,
            top_radius_m,
            height_m,
        } => {
            let h = *height_m as Real / 2.0;
            let mut points: Vec<Point<Real>> = Vec::with_capacity(2 * FRUSTUM_RIM_POINTS);
            for k in 0..FRUSTUM_RIM_POINTS {
                let a = k as Real * std::f32::consts::TAU / FRUSTUM_RIM_POINTS as Real;
                let (s, c) = a.sin_cos();
                points.push(point![
                    *bottom_radius_m as Real * c,
                    *bottom_radius_m as Real * s,
                    -h
                ]);
                points.push(point![
                    *top_radius_m as Real * c,
                    *top_radius_m as Real * s,
                    h
                ]);
            }
            SharedShape::convex_hull(&points).expect("a frustum's rims span a volume")
        }
    }
}

/// Height of the object frame's origin above the table when standing, m.
pub fn rest_height_m(shape: &ObjectShape) -> f64 {
    shape.height_m() / 2.0
}

#[allow(unused_imports)]
use nalgebra as _;
