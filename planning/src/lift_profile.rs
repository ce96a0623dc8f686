//! The height profile that carries the hand over collision regions.
//!
//! Along the flat sweep path (arc length `s`), every stretch where the
//! hand's footprint would overlap a region's footprint (grown by the
//! clearance) must be flown at or above the region's top plus the hand's
//! half height plus the clearance. Each such stretch gets a cosine ramp up
//! before it and down after it (zero slope at both ends of a ramp), and the
//! steepest slope is bounded by `max_ramp_slope`. Where lifts' ramps
//! overlap, the height is the highest of them: still continuous and no
//! steeper than the bound, and each region is passed at its own height, not
//! at a taller neighbour's (which would leave more unknown under the hand).

use nalgebra::Point2;

use crate::{CollisionRegion, PlanningError, ZigzagConfig};

/// One lifted stretch of the path: level `height_m` on `[s0, s1]`, ramps of
/// length `ramp_m` on either side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Lift {
    pub s0: f64,
    pub s1: f64,
    pub height_m: f64,
    pub ramp_m: f64,
}

/// A piecewise height profile over arc length.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LiftProfile {
    pub base_z_m: f64,
    pub lifts: Vec<Lift>,
}

/// Footprint of the hand in the table plane, as world half extents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Footprint {
    pub half_x_m: f64,
    pub half_y_m: f64,
    pub half_z_m: f64,
}

/// Arc length at each vertex of a polyline.
pub(crate) fn arc_lengths(poly: &[Point2<f64>]) -> Vec<f64> {
    let mut s = Vec::with_capacity(poly.len());
    let mut acc = 0.0;
    for (i, p) in poly.iter().enumerate() {
        if i > 0 {
            acc += (p - poly[i - 1]).norm();
        }
        s.push(acc);
    }
    s
}

/// Parameter interval `[t0, t1]` of the segment `a -> b` inside the closed
/// rectangle `[lo, hi]`, if any.
pub(crate) fn segment_in_rect(
    a: &Point2<f64>,
    b: &Point2<f64>,
    lo: &Point2<f64>,
    hi: &Point2<f64>,
) -> Option<(f64, f64)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for k in 0..2 {
        if d[k].abs() < 1e-12 {
            if a[k] < lo[k] || a[k] > hi[k] {
                return None;
            }
        } else {
            let ta = (lo[k] - a[k]) / d[k];
            let tb = (hi[k] - a[k]) / d[k];
            let (l, h) = if ta < tb { (ta, tb) } else { (tb, ta) };
            t0 = t0.max(l);
            t1 = t1.min(h);
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

/// The hand-centre height needed to pass over `region`.
pub(crate) fn clear_height_m(
    region: &CollisionRegion,
    hand: &Footprint,
    cfg: &ZigzagConfig,
) -> f64 {
    region.max_m.z + hand.half_z_m + cfg.lift_clearance_m
}

/// A region's footprint grown by the hand's footprint and the clearance:
/// the hand centre outside it keeps the hand clear of the region.
pub(crate) fn grown_footprint(
    region: &CollisionRegion,
    hand: &Footprint,
    cfg: &ZigzagConfig,
) -> (Point2<f64>, Point2<f64>) {
    let gx = hand.half_x_m + cfg.lift_clearance_m;
    let gy = hand.half_y_m + cfg.lift_clearance_m;
    (
        Point2::new(region.min_m.x - gx, region.min_m.y - gy),
        Point2::new(region.max_m.x + gx, region.max_m.y + gy),
    )
}

/// `ObstacleTooTall` when passing over `region` (index `index`) needs the
/// hand's bottom above `max_lift_m` over the table; the table is derived
/// from the sweep height `base_z_m`.
pub(crate) fn check_lift_limit(
    index: usize,
    region: &CollisionRegion,
    base_z_m: f64,
    hand: &Footprint,
    cfg: &ZigzagConfig,
) -> Result<(), PlanningError> {
    let table_m = base_z_m - hand.half_z_m - cfg.sweep_clearance_m;
    let needed_m = region.max_m.z + cfg.lift_clearance_m;
    if needed_m - table_m > cfg.max_lift_m + 1e-12 {
        return Err(PlanningError::ObstacleTooTall {
            region: index,
            top_m: region.max_m.z,
            needed_m,
            limit_m: cfg.max_lift_m,
            table_m,
        });
    }
    Ok(())
}

impl LiftProfile {
    /// The profile for a polyline at `base_z_m` (the sweep height, hand
    /// bottom `sweep_clearance_m` above the table) past `regions`. A region
    /// the polyline crosses that needs the hand's bottom higher than
    /// `max_lift_m` above the table is an `ObstacleTooTall` error.
    pub fn new(
        poly: &[Point2<f64>],
        base_z_m: f64,
        hand: &Footprint,
        regions: &[CollisionRegion],
        cfg: &ZigzagConfig,
    ) -> Result<Self, PlanningError> {
        let s = arc_lengths(poly);
        let mut stretches: Vec<(f64, f64, f64)> = Vec::new();
        for (index, region) in regions.iter().enumerate() {
            let h = clear_height_m(region, hand, cfg);
            if h <= base_z_m {
                continue;
            }
            let (lo, hi) = grown_footprint(region, hand, cfg);
            let before = stretches.len();
            if let [only] = poly {
                if segment_in_rect(only, only, &lo, &hi).is_some() {
                    stretches.push((0.0, 0.0, h));
                }
            }
            for i in 1..poly.len() {
                let (a, b) = (poly[i - 1], poly[i]);
                // Running along the zone's edge (or touching a corner) keeps
                // the hand `lift_clearance_m` off the region: no lift.
                let crossing = segment_in_rect(&a, &b, &lo, &hi).filter(|&(t0, t1)| {
                    let m = a + (b - a) * ((t0 + t1) / 2.0);
                    let e = crate::reachability::ZONE_TOLERANCE_M;
                    m.x > lo.x + e && m.x < hi.x - e && m.y > lo.y + e && m.y < hi.y - e
                });
                if let Some((t0, t1)) = crossing {
                    let len = s[i] - s[i - 1];
                    stretches.push((s[i - 1] + t0 * len, s[i - 1] + t1 * len, h));
                }
            }
            if stretches.len() > before {
                check_lift_limit(index, region, base_z_m, hand, cfg)?;
            }
        }
        stretches.sort_by(|a, b| a.0.total_cmp(&b.0));
        let ramp = |h: f64| {
            let rise = h - base_z_m;
            // Cosine ramp: steepest slope = (pi / 2) * rise / length.
            cfg.min_ramp_length_m
                .max(std::f64::consts::FRAC_PI_2 * rise / cfg.max_ramp_slope)
        };
        let mut lifts: Vec<Lift> = Vec::new();
        for (s0, s1, h) in stretches {
            // Overlapping stretches of one height become one; lifts of
            // different heights stay apart and the profile is their upper
            // envelope.
            if let Some(last) = lifts.last_mut() {
                if last.height_m == h && s0 <= last.s1 + 1e-12 {
                    last.s1 = last.s1.max(s1);
                    continue;
                }
            }
            lifts.push(Lift {
                s0,
                s1,
                height_m: h,
                ramp_m: ramp(h),
            });
        }
        Ok(Self { base_z_m, lifts })
    }

    /// Height at arc length `s`: the highest of the lifts' own profiles
    /// (each flat on its stretch with cosine ramps either side), or the
    /// base. Continuous, and nowhere steeper than the steepest ramp; where
    /// two lifts' ramps overlap the slope may turn at the crossing.
    pub fn z_at(&self, s: f64) -> f64 {
        self.lifts
            .iter()
            .map(|l| self.lift_z(l, s))
            .fold(self.base_z_m, f64::max)
    }

    fn lift_z(&self, l: &Lift, s: f64) -> f64 {
        use std::f64::consts::PI;
        let rise = l.height_m - self.base_z_m;
        if s < l.s0 - l.ramp_m || s > l.s1 + l.ramp_m {
            self.base_z_m
        } else if s < l.s0 {
            let u = (s - (l.s0 - l.ramp_m)) / l.ramp_m;
            self.base_z_m + rise * (1.0 - (PI * u).cos()) / 2.0
        } else if s <= l.s1 {
            l.height_m
        } else {
            let u = (s - l.s1) / l.ramp_m;
            self.base_z_m + rise * (1.0 + (PI * u).cos()) / 2.0
        }
    }

    /// Arc lengths where the profile changes piece.
    pub fn breakpoints(&self) -> impl Iterator<Item = f64> + '_ {
        self.lifts
            .iter()
            .flat_map(|l| [l.s0 - l.ramp_m, l.s0, l.s1, l.s1 + l.ramp_m])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    fn region(x0: f64, x1: f64, top: f64) -> CollisionRegion {
        CollisionRegion {
            min_m: Point3::new(x0, -0.05, 0.0),
            max_m: Point3::new(x1, 0.05, top),
            object: None,
        }
    }

    const HAND: Footprint = Footprint {
        half_x_m: 0.02,
        half_y_m: 0.045,
        half_z_m: 0.08,
    };

    #[test]
    fn profile_is_flat_without_regions_and_lifts_over_one() {
        let cfg = ZigzagConfig::default();
        let poly = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)];
        let flat = LiftProfile::new(&poly, 0.085, &HAND, &[], &cfg).unwrap();
        assert_eq!(flat.z_at(0.5), 0.085);
        let p = LiftProfile::new(&poly, 0.085, &HAND, &[region(0.4, 0.5, 0.1)], &cfg).unwrap();
        assert_eq!(p.lifts.len(), 1);
        let l = p.lifts[0];
        assert!((l.s0 - (0.4 - 0.025)).abs() < 1e-12);
        assert!((l.height_m - 0.185).abs() < 1e-12);
        assert_eq!(p.z_at(0.45), l.height_m);
        assert_eq!(p.z_at(l.s0 - l.ramp_m - 1e-9), 0.085);
        // Continuous at the ramp ends.
        assert!((p.z_at(l.s0 - 1e-9) - l.height_m).abs() < 1e-6);
        assert!((p.z_at(l.s1 + l.ramp_m - 1e-9) - 0.085).abs() < 1e-6);
    }

    #[test]
    fn a_single_point_inside_a_footprint_is_lifted() {
        let cfg = ZigzagConfig::default();
        let p = LiftProfile::new(
            &[Point2::new(0.45, 0.0)],
            0.085,
            &HAND,
            &[region(0.4, 0.5, 0.1)],
            &cfg,
        )
        .unwrap();
        assert!((p.z_at(0.0) - 0.185).abs() < 1e-12);
    }

    #[test]
    fn close_regions_keep_their_own_heights_under_one_envelope() {
        let cfg = ZigzagConfig::default();
        let poly = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)];
        let p = LiftProfile::new(
            &poly,
            0.085,
            &HAND,
            &[region(0.3, 0.35, 0.05), region(0.4, 0.45, 0.1)],
            &cfg,
        )
        .unwrap();
        assert_eq!(p.lifts.len(), 2);
        // Over the taller region at its height; the lower one is under the
        // taller one's ramp, so it is passed higher than its own need.
        assert!((p.z_at(0.42) - 0.185).abs() < 1e-12);
        assert!(p.z_at(0.32) >= 0.135 - 1e-12);
        // Continuous and no steeper than the bound.
        let mut prev = p.z_at(0.0);
        for k in 1..=1000 {
            let z = p.z_at(k as f64 / 1000.0);
            assert!((z - prev).abs() <= cfg.max_ramp_slope * 0.001 + 1e-12);
            prev = z;
        }
    }
}
