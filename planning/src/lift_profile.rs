//! The height profile that carries the hand over collision regions.
//!
//! Along the flat sweep path (arc length `s`), every stretch where the
//! hand's footprint would overlap a region's footprint (grown by the
//! clearance) must be flown at or above the region's top plus the hand's
//! half height plus the clearance. Each such stretch gets a cosine ramp up
//! before it and down after it: the height and its slope are continuous
//! (zero slope at both ends of a ramp), and the steepest slope is bounded
//! by `max_ramp_slope`. Stretches whose ramps would overlap are merged and
//! flown at the higher height.

use nalgebra::Point2;

use crate::{CollisionRegion, ZigzagConfig};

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

impl LiftProfile {
    /// The profile for a polyline at `base_z_m` past `regions`.
    pub fn new(
        poly: &[Point2<f64>],
        base_z_m: f64,
        hand: &Footprint,
        regions: &[CollisionRegion],
        cfg: &ZigzagConfig,
    ) -> Self {
        let s = arc_lengths(poly);
        let mut stretches: Vec<(f64, f64, f64)> = Vec::new();
        for region in regions {
            let h = clear_height_m(region, hand, cfg);
            if h <= base_z_m {
                continue;
            }
            let (lo, hi) = grown_footprint(region, hand, cfg);
            if let [only] = poly {
                if segment_in_rect(only, only, &lo, &hi).is_some() {
                    stretches.push((0.0, 0.0, h));
                }
            }
            for i in 1..poly.len() {
                if let Some((t0, t1)) = segment_in_rect(&poly[i - 1], &poly[i], &lo, &hi) {
                    let len = s[i] - s[i - 1];
                    stretches.push((s[i - 1] + t0 * len, s[i - 1] + t1 * len, h));
                }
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
            let next = Lift {
                s0,
                s1,
                height_m: h,
                ramp_m: ramp(h),
            };
            lifts.push(next);
            // Merge backwards while ramps overlap (a merge can lengthen a ramp).
            while lifts.len() >= 2 {
                let b = lifts[lifts.len() - 1];
                let a = lifts[lifts.len() - 2];
                if b.s0 - b.ramp_m < a.s1 + a.ramp_m {
                    let h = a.height_m.max(b.height_m);
                    let merged = Lift {
                        s0: a.s0.min(b.s0),
                        s1: a.s1.max(b.s1),
                        height_m: h,
                        ramp_m: ramp(h),
                    };
                    lifts.pop();
                    *lifts.last_mut().expect("two lifts") = merged;
                } else {
                    break;
                }
            }
        }
        Self { base_z_m, lifts }
    }

    /// Height at arc length `s`.
    pub fn z_at(&self, s: f64) -> f64 {
        use std::f64::consts::PI;
        for l in &self.lifts {
            let rise = l.height_m - self.base_z_m;
            if s < l.s0 - l.ramp_m {
                break;
            }
            if s <= l.s0 {
                let u = (s - (l.s0 - l.ramp_m)) / l.ramp_m;
                return self.base_z_m + rise * (1.0 - (PI * u).cos()) / 2.0;
            }
            if s <= l.s1 {
                return l.height_m;
            }
            if s <= l.s1 + l.ramp_m {
                let u = (s - l.s1) / l.ramp_m;
                return self.base_z_m + rise * (1.0 + (PI * u).cos()) / 2.0;
            }
        }
        self.base_z_m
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
        let flat = LiftProfile::new(&poly, 0.085, &HAND, &[], &cfg);
        assert_eq!(flat.z_at(0.5), 0.085);
        let p = LiftProfile::new(&poly, 0.085, &HAND, &[region(0.4, 0.5, 0.1)], &cfg);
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
        );
        assert!((p.z_at(0.0) - 0.185).abs() < 1e-12);
    }

    #[test]
    fn close_regions_merge_at_the_higher_height() {
        let cfg = ZigzagConfig::default();
        let poly = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)];
        let p = LiftProfile::new(
            &poly,
            0.085,
            &HAND,
            &[region(0.3, 0.35, 0.05), region(0.4, 0.45, 0.1)],
            &cfg,
        );
        assert_eq!(p.lifts.len(), 1);
        assert!((p.lifts[0].height_m - 0.185).abs() < 1e-12);
    }
}
