//! Collision queries with parry3d: the hand as a cuboid against the
//! collision regions (axis-aligned boxes) of non-target objects.
//!
//! parry3d 0.25 computes in `f32`; poses are converted at this boundary.
//! At tabletop scale (under 2 m) that is well under 1 um of rounding.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d::query;
use parry3d::shape::Cuboid;

use crate::{HandConfig, ObjectId, PlanningError};

/// A box the hand must not enter: a non-target object grown by the margin,
/// from the table up to its highest contact plus the margin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionRegion {
    /// Minimum corner.
    pub min_m: Point3<f64>,
    /// Maximum corner (its z is the height the hand must stay above).
    pub max_m: Point3<f64>,
    /// The object it comes from, if any.
    pub object: Option<ObjectId>,
}

/// The componentwise lowest and highest of `points` (world, m): their
/// axis-aligned box. For no points the lowest is +inf and the highest
/// -inf.
pub fn bounding_box(points: &[Point3<f64>]) -> [Point3<f64>; 2] {
    let far = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    points
        .iter()
        .fold([far, -far], |[lo, hi], p| [lo.inf(p), hi.sup(p)])
}

impl CollisionRegion {
    /// Checks that every corner is finite and `min_m <= max_m`; `what`
    /// names the region in the error.
    pub fn validate(&self, what: &str) -> Result<(), PlanningError> {
        let finite = self
            .min_m
            .iter()
            .chain(self.max_m.iter())
            .all(|x| x.is_finite());
        if !finite {
            return Err(PlanningError::NonFinite {
                what: what.to_string(),
            });
        }
        for k in 0..3 {
            if self.min_m[k] > self.max_m[k] {
                return Err(PlanningError::InvalidInput {
                    what: format!("{what} min_m[{k}]"),
                    value: self.min_m[k].to_string(),
                    range: "at most max_m on the same axis",
                });
            }
        }
        Ok(())
    }

    /// Validates a list of regions, naming the first bad one.
    pub fn validate_all(regions: &[CollisionRegion]) -> Result<(), PlanningError> {
        regions
            .iter()
            .enumerate()
            .try_for_each(|(i, r)| r.validate(&format!("collision region {i}")))
    }

    /// A column round `centre_m`: the square of half-width `half_width_m`
    /// in the table plane, from `floor_z_m` up to `top_z_m` (e.g. the
    /// other hand and the arm above it, which nothing passes over).
    pub fn column(centre_m: &Point3<f64>, half_width_m: f64, floor_z_m: f64, top_z_m: f64) -> Self {
        Self {
            min_m: Point3::new(
                centre_m.x - half_width_m,
                centre_m.y - half_width_m,
                floor_z_m,
            ),
            max_m: Point3::new(
                centre_m.x + half_width_m,
                centre_m.y + half_width_m,
                top_z_m,
            ),
            object: None,
        }
    }

    /// Whether `p` lies within the region's table-plane footprint
    /// (bounds included; its height ignored).
    pub fn contains_xy(&self, p: &Point3<f64>) -> bool {
        (self.min_m.x..=self.max_m.x).contains(&p.x) && (self.min_m.y..=self.max_m.y).contains(&p.y)
    }

    /// The region's top.
    pub fn height_m(&self) -> f64 {
        self.max_m.z
    }

    fn parry(&self) -> (Isometry3<f32>, Cuboid) {
        let c = nalgebra::center(&self.min_m, &self.max_m);
        let h = (self.max_m - self.min_m) / 2.0;
        (
            Isometry3::translation(c.x as f32, c.y as f32, c.z as f32),
            Cuboid::new(h.cast::<f32>()),
        )
    }
}

/// The hand's collision shape: a cuboid in the hand frame (x palm normal,
/// y width, z up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandShape {
    /// Half extents along the hand's x, y, z.
    pub half_extents_m: Vector3<f64>,
}

impl HandShape {
    /// The configured hand box.
    pub fn from_config(config: &HandConfig) -> Self {
        Self {
            half_extents_m: Vector3::from(config.half_extents_m),
        }
    }

    fn parry(&self) -> Cuboid {
        Cuboid::new(self.half_extents_m.cast::<f32>())
    }

    /// Whether the hand at `pose` overlaps (or touches) `region`.
    pub fn intersects(&self, pose: &Isometry3<f64>, region: &CollisionRegion) -> bool {
        let (rp, rs) = region.parry();
        // Cuboid-cuboid is always supported by parry's dispatcher.
        query::intersection_test(&pose.cast::<f32>(), &self.parry(), &rp, &rs).unwrap_or(true)
    }

    /// Whether the hand, holding orientation `rotation`, touches `region`
    /// anywhere on the straight move from `a` to `b`.
    ///
    /// Exact, in f64, by the separating-axis test between the region's box
    /// and the volume the hand box sweeps (its Minkowski sum with the
    /// move): both are convex polytopes, so they are apart exactly when
    /// their projections are apart on one of the region's 3 face normals,
    /// the hand's 3, or the cross products of the edge directions (the
    /// hand's 3 axes and the move with the region's 3 axes, and the hand's
    /// axes with the move). parry's shape cast was used before and reported
    /// a converged hit 1 cm clear of a 2 m tall keep-out (f32 GJK on a long
    /// thin box), which made the planner refuse its own path.
    pub fn sweep_hits(
        &self,
        rotation: &UnitQuaternion<f64>,
        a: &Point3<f64>,
        b: &Point3<f64>,
        region: &CollisionRegion,
    ) -> bool {
        let m = rotation.to_rotation_matrix();
        let hand_axes = [m * Vector3::x(), m * Vector3::y(), m * Vector3::z()];
        let region_axes = [Vector3::x(), Vector3::y(), Vector3::z()];
        let v = b - a;
        let region_centre = nalgebra::center(&region.min_m, &region.max_m).coords;
        let region_half = (region.max_m - region.min_m) / 2.0;
        let apart_on = |axis: &Vector3<f64>| {
            let norm = axis.norm();
            if norm < 1e-12 {
                return false;
            }
            let l = axis / norm;
            let hand_r: f64 = (0..3)
                .map(|i| (l.dot(&hand_axes[i]) * self.half_extents_m[i]).abs())
                .sum();
            let region_r: f64 = (0..3).map(|i| (l[i] * region_half[i]).abs()).sum();
            let start = l.dot(&a.coords);
            let end = start + l.dot(&v);
            let centre = l.dot(&region_centre);
            start.min(end) - hand_r > centre + region_r
                || start.max(end) + hand_r < centre - region_r
        };
        let mut axes: Vec<Vector3<f64>> = Vec::with_capacity(21);
        axes.extend(region_axes);
        axes.extend(hand_axes);
        for h in hand_axes.iter().chain(std::iter::once(&v)) {
            for r in &region_axes {
                axes.push(h.cross(r));
            }
        }
        axes.extend(hand_axes.iter().map(|h| h.cross(&v)));
        !axes.iter().any(apart_on)
    }

    /// The first segment of a polyline (hand positions, constant
    /// orientation) on which the hand touches one of `regions`:
    /// `(waypoint index, region index)`.
    pub fn first_path_collision(
        &self,
        rotation: &UnitQuaternion<f64>,
        waypoints: &[Point3<f64>],
        regions: &[CollisionRegion],
    ) -> Option<(usize, usize)> {
        if let [only] = waypoints {
            let pose = Isometry3::from_parts(Translation3::from(only.coords), *rotation);
            return regions
                .iter()
                .position(|r| self.intersects(&pose, r))
                .map(|r| (0, r));
        }
        for (i, w) in waypoints.windows(2).enumerate() {
            // A cheap box-box test first: most segments are far from every region.
            let lo = w[0].coords.inf(&w[1].coords);
            let hi = w[0].coords.sup(&w[1].coords);
            let reach = self.half_extents_m.norm();
            for (r, region) in regions.iter().enumerate() {
                let apart = (0..3)
                    .any(|k| lo[k] - reach > region.max_m[k] || hi[k] + reach < region.min_m[k]);
                if !apart && self.sweep_hits(rotation, &w[0], &w[1], region) {
                    return Some((i, r));
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn region() -> CollisionRegion {
        CollisionRegion {
            min_m: Point3::new(0.5, -0.05, 0.0),
            max_m: Point3::new(0.6, 0.05, 0.1),
            object: None,
        }
    }

    fn hand() -> HandShape {
        HandShape {
            half_extents_m: Vector3::new(0.02, 0.045, 0.08),
        }
    }

    #[test]
    fn hand_beside_and_above_does_not_intersect() {
        let r = region();
        let beside = Isometry3::translation(0.45, 0.0, 0.085);
        let above = Isometry3::translation(0.55, 0.0, 0.1 + 0.08 + 0.001);
        let inside = Isometry3::translation(0.55, 0.0, 0.1 + 0.08 - 0.001);
        assert!(!hand().intersects(&beside, &r));
        assert!(!hand().intersects(&above, &r));
        assert!(hand().intersects(&inside, &r));
    }

    #[test]
    fn a_sweep_through_the_region_hits_and_one_over_it_does_not() {
        let r = region();
        let q = UnitQuaternion::identity();
        let low_a = Point3::new(0.4, 0.0, 0.085);
        let low_b = Point3::new(0.7, 0.0, 0.085);
        assert!(hand().sweep_hits(&q, &low_a, &low_b, &r));
        let high_a = Point3::new(0.4, 0.0, 0.19);
        let high_b = Point3::new(0.7, 0.0, 0.19);
        assert!(!hand().sweep_hits(&q, &high_a, &high_b, &r));
        assert_eq!(
            hand().first_path_collision(&q, &[high_a, high_b, low_b, low_a], &[r]),
            Some((2, 0))
        );
    }

    #[test]
    fn a_move_a_centimetre_clear_of_a_tall_keep_out_does_not_hit_it() {
        // The stopped arm's keep-out (2 m tall) beside a lifted pass: parry's
        // f32 shape cast called this a hit at time 0.56.
        let keep_out = CollisionRegion {
            min_m: Point3::new(0.65, -0.1875, 0.0),
            max_m: Point3::new(0.73, -0.0575, 2.0),
            object: None,
        };
        let q = UnitQuaternion::identity();
        let a = Point3::new(0.648, -0.0025, 0.2295);
        let b = Point3::new(0.6387, -0.0025, 0.2295);
        assert!(!hand().sweep_hits(&q, &a, &b, &keep_out));
        // 1.1 cm further towards it (y edge at -0.0585): a hit.
        let (a2, b2) = (a - Vector3::y() * 0.011, b - Vector3::y() * 0.011);
        assert!(hand().sweep_hits(&q, &a2, &b2, &keep_out));
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig {
            cases: 400,
            rng_seed: proptest::test_runner::RngSeed::Fixed(20261216),
            ..proptest::prelude::ProptestConfig::default()
        })]

        /// The exact sweep test agrees with the hand's pose sampled every
        /// 0.5 mm along the move: a sampled overlap is always a hit, and a
        /// hit is never more than half a sample step from a sampled pose
        /// that overlaps the region grown by that step.
        #[test]
        fn the_sweep_test_agrees_with_sampled_poses(
            yaw in -3.2f64..3.2,
            tilt in -0.5f64..0.5,
            a in proptest::array::uniform3(-0.3f64..0.3),
            b in proptest::array::uniform3(-0.3f64..0.3),
        ) {
            let region = region();
            let q = UnitQuaternion::from_euler_angles(tilt, 0.0, yaw);
            let c = Vector3::new(0.55, 0.0, 0.05);
            let (a, b) = (Point3::from(c + Vector3::from(a)), Point3::from(c + Vector3::from(b)));
            let step = 0.0005;
            let n = ((b - a).norm() / step).ceil().max(1.0) as usize;
            let overlaps = |r: &CollisionRegion| (0..=n).any(|k| {
                let p = a + (b - a) * (k as f64 / n as f64);
                hand().intersects(&Isometry3::from_parts(Translation3::from(p.coords), q), r)
            });
            let hit = hand().sweep_hits(&q, &a, &b, &region);
            if overlaps(&region) {
                proptest::prop_assert!(hit);
            }
            if hit {
                let g = Vector3::repeat(step);
                let grown = CollisionRegion { min_m: region.min_m - g, max_m: region.max_m + g, object: None };
                proptest::prop_assert!(overlaps(&grown));
            }
        }
    }
}
