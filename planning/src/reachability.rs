//! Which voxels the hand can reach at all, and from how low.
//!
//! The rule (documented in the README and on [`crate::Coverage`]): a voxel
//! is *reachable* for an arm if some hand pose the planner may use contains
//! its centre. Such a pose has its centre inside the arm's hand-centre box
//! (footprint inside the region and the map), at the lowest height that is
//! clear there: the sweep height, or the clear height over every collision
//! region whose clearance zone (footprint grown by the hand and
//! `lift_clearance_m`) strictly contains the centre, and no higher than
//! `max_lift_m` allows; raising the hand further only moves its box up. So
//! a voxel is reachable when its centre is at or above the lowest such box
//! bottom among the centres whose footprint holds the voxel's column.
//! Unreachable are, for example, the collision margin around an obstacle
//! below its top, a gap narrower than the hand between an obstacle and the
//! region border, and the column under a keep-out.

use nalgebra::{Point2, Point3};

use crate::connector::CentreBounds;
use crate::lift_profile::{clear_height_m, grown_footprint, Footprint};
use crate::{CollisionRegion, ZigzagConfig};

/// Tolerance by which "the hand's footprint holds the column centre" is
/// tightened, so that rounding never decides coverage.
pub(crate) const COVER_TOLERANCE_M: f64 = 1e-7;

/// How far inside a zone's edge a hand centre must be to count as inside:
/// zones that touch (two regions exactly two clearances apart) leave a
/// corridor of zero width whatever the rounding, and every test of "inside"
/// (reach, gap passes, low routes, lifts) agrees on it. The hand there is
/// still `lift_clearance_m` off each region (and the parry check decides).
pub(crate) const ZONE_TOLERANCE_M: f64 = 1e-9;

/// A clearance zone: the hand centre strictly inside it must be at least
/// `clear_z_m` high.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Zone {
    pub lo: Point2<f64>,
    pub hi: Point2<f64>,
    pub clear_z_m: f64,
}

impl Zone {
    pub fn strictly_contains(&self, p: &Point2<f64>) -> bool {
        let e = ZONE_TOLERANCE_M;
        p.x > self.lo.x + e && p.x < self.hi.x - e && p.y > self.lo.y + e && p.y < self.hi.y - e
    }
}

/// Reachability for one hand over a set of regions.
#[derive(Debug, Clone)]
pub(crate) struct Reach {
    pub bounds: CentreBounds,
    pub hand: Footprint,
    /// Zones that block the hand at sweep height.
    pub zones: Vec<Zone>,
    pub sweep_z_m: f64,
    pub max_z_m: f64,
}

impl Reach {
    /// `regions` are passed over when low enough; `walls` (keep-outs) are
    /// never entered and are grown by one more clearance, as the lanes are
    /// routed round them.
    pub fn new(
        bounds: CentreBounds,
        hand: Footprint,
        regions: &[CollisionRegion],
        walls: &[CollisionRegion],
        sweep_z_m: f64,
        cfg: &ZigzagConfig,
    ) -> Self {
        let table = sweep_z_m - hand.half_z_m - cfg.sweep_clearance_m;
        let max_z_m = table + cfg.max_lift_m + hand.half_z_m;
        let mut zones = Vec::new();
        for r in regions {
            let clear_z_m = clear_height_m(r, &hand, cfg);
            if clear_z_m > sweep_z_m {
                let (lo, hi) = grown_footprint(r, &hand, cfg);
                zones.push(Zone { lo, hi, clear_z_m });
            }
        }
        for w in walls {
            let c = cfg.lift_clearance_m;
            let grown = CollisionRegion {
                min_m: w.min_m - nalgebra::Vector3::new(c, c, 0.0),
                max_m: w.max_m + nalgebra::Vector3::new(c, c, 0.0),
                object: None,
            };
            let (lo, hi) = grown_footprint(&grown, &hand, cfg);
            zones.push(Zone {
                lo,
                hi,
                clear_z_m: f64::INFINITY,
            });
        }
        Self {
            bounds,
            hand,
            zones,
            sweep_z_m,
            max_z_m,
        }
    }

    fn height_at(&self, p: &Point2<f64>) -> f64 {
        self.zones
            .iter()
            .filter(|z| z.strictly_contains(p))
            .fold(self.sweep_z_m, |h, z| h.max(z.clear_z_m))
    }

    /// The lowest hand-centre height from which the hand's footprint holds
    /// the column centred at `c`, or `None` if no allowed centre does.
    pub fn column_min_z(&self, c: &Point2<f64>) -> Option<f64> {
        self.column_best(c).map(|(h, _)| h)
    }

    /// [`Reach::column_min_z`] and a hand centre that attains it.
    pub fn column_best(&self, c: &Point2<f64>) -> Option<(f64, Point2<f64>)> {
        let hx = self.hand.half_x_m - COVER_TOLERANCE_M;
        let hy = self.hand.half_y_m - COVER_TOLERANCE_M;
        let ax = (c.x - hx).max(self.bounds.lo.x);
        let bx = (c.x + hx).min(self.bounds.hi.x);
        let ay = (c.y - hy).max(self.bounds.lo.y);
        let by = (c.y + hy).min(self.bounds.hi.y);
        if ax > bx || ay > by {
            return None;
        }
        // The height is constant on the cells of the zones' arrangement and
        // a zone's boundary belongs to the outside, so the minimum is taken
        // at one of these coordinates.
        let near: Vec<&Zone> = self
            .zones
            .iter()
            .filter(|z| z.hi.x > ax && z.lo.x < bx && z.hi.y > ay && z.lo.y < by)
            .collect();
        if near.is_empty() {
            let p = Point2::new(c.x.clamp(ax, bx), c.y.clamp(ay, by));
            return Some((self.sweep_z_m, p));
        }
        let mut xs = vec![ax, bx];
        let mut ys = vec![ay, by];
        for z in &near {
            xs.extend([z.lo.x, z.hi.x].into_iter().filter(|&x| x > ax && x < bx));
            ys.extend([z.lo.y, z.hi.y].into_iter().filter(|&y| y > ay && y < by));
        }
        let mut best: Option<(f64, Point2<f64>)> = None;
        for &x in &xs {
            for &y in &ys {
                let p = Point2::new(x, y);
                let h = self.height_at(&p);
                if h <= self.max_z_m && best.is_none_or(|b| h < b.0) {
                    best = Some((h, p));
                }
            }
        }
        best
    }

    /// Where a probe at `at` (hand centre height `height_m`) is entered
    /// from and left to: a point clear of every zone, reached from `at` by
    /// one move along x or y, or by two (the corner is returned too), inside
    /// the bounds and crossing no zone that needs more than `height_m`. The
    /// shortest such way; `None` if there is none.
    pub fn approach(
        &self,
        at: &Point2<f64>,
        height_m: f64,
    ) -> Option<(Point2<f64>, Option<Point2<f64>>)> {
        let low_enough = |a: &Point2<f64>, b: &Point2<f64>| {
            self.zones.iter().all(|z| {
                z.clear_z_m <= height_m + 1e-12
                    || crate::lift_profile::segment_in_rect(a, b, &z.lo, &z.hi).is_none_or(
                        |(t0, t1)| !z.strictly_contains(&(a + (b - a) * ((t0 + t1) / 2.0))),
                    )
            })
        };
        let clear = |p: &Point2<f64>| self.zones.iter().all(|z| !z.strictly_contains(p));
        let axis_points = |from: &Point2<f64>| {
            let nudge = 1e-6;
            let mut out = vec![
                Point2::new(self.bounds.lo.x, from.y),
                Point2::new(self.bounds.hi.x, from.y),
                Point2::new(from.x, self.bounds.lo.y),
                Point2::new(from.x, self.bounds.hi.y),
            ];
            for z in &self.zones {
                out.push(Point2::new(z.lo.x - nudge, from.y));
                out.push(Point2::new(z.hi.x + nudge, from.y));
                out.push(Point2::new(from.x, z.lo.y - nudge));
                out.push(Point2::new(from.x, z.hi.y + nudge));
            }
            out.retain(|p| self.bounds.contains(p));
            out
        };
        let one_leg = axis_points(at)
            .into_iter()
            .filter(|p| clear(p) && low_enough(at, p))
            .min_by(|a, b| (a - at).norm().total_cmp(&(b - at).norm()));
        if let Some(p) = one_leg {
            return Some((p, None));
        }
        let mut best: Option<(f64, Point2<f64>, Point2<f64>)> = None;
        for q in axis_points(at) {
            if self.height_at(&q) > height_m + 1e-12 || !low_enough(at, &q) {
                continue;
            }
            for p in axis_points(&q) {
                let len = (q - at).norm() + (p - q).norm();
                if clear(&p) && low_enough(&q, &p) && best.is_none_or(|b| len < b.0) {
                    best = Some((len, p, q));
                }
            }
        }
        best.map(|(_, p, q)| (p, Some(q)))
    }

    /// Whether the voxel centred at `v` is reachable, given its column's
    /// [`Reach::column_min_z`].
    pub fn voxel_reachable(&self, v: &Point3<f64>, column_min_z: Option<f64>) -> bool {
        column_min_z.is_some_and(|h| v.z >= h - self.hand.half_z_m + COVER_TOLERANCE_M)
    }

    /// Whether the hand at sweep height, somewhere clear, can hold the
    /// voxel centred at `v` (the gap passes' targets).
    pub fn voxel_low_reachable(&self, v: &Point3<f64>, column_min_z: Option<f64>) -> bool {
        column_min_z == Some(self.sweep_z_m)
            && (v.z - self.sweep_z_m).abs() <= self.hand.half_z_m - COVER_TOLERANCE_M
    }
}
