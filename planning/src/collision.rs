//! Collision queries with parry3d: the hand as a cuboid against the
//! collision regions (axis-aligned boxes) of non-target objects.
//!
//! parry3d 0.25 computes in `f32`; poses are converted at this boundary.
//! At tabletop scale (under 2 m) that is well under 1 um of rounding.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d::query::{self, ShapeCastOptions};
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
    /// anywhere on the straight move from `a` to `b` (a parry shape cast).
    pub fn sweep_hits(
        &self,
        rotation: &UnitQuaternion<f64>,
        a: &Point3<f64>,
        b: &Point3<f64>,
        region: &CollisionRegion,
    ) -> bool {
        let pose = Isometry3::from_parts(Translation3::from(a.coords), *rotation).cast::<f32>();
        let vel = (b - a).cast::<f32>();
        let (rp, rs) = region.parry();
        let options = ShapeCastOptions {
            max_time_of_impact: 1.0,
            target_distance: 0.0,
            stop_at_penetration: true,
            compute_impact_geometry_on_penetration: false,
        };
        match query::cast_shapes(
            &pose,
            &vel,
            &self.parry(),
            &rp,
            &Vector3::zeros(),
            &rs,
            options,
        ) {
            Ok(hit) => hit.is_some(),
            Err(_) => true,
        }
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
}
