//! The move from wherever the hand is (after a push, after taking over the
//! other arm's lanes) back onto its search path: step sideways out of any
//! collision region's clearance zone it stands in, rise to a height that
//! clears every region on the way, cross, and come down onto the path.

use nalgebra::{Point2, Point3};

use crate::lift_profile::{
    check_lift_limit, clear_height_m, grown_footprint, segment_in_rect, Footprint,
};
use crate::{CollisionRegion, PathPoint, PlanningError, ZigzagConfig};

/// The box the hand centre must stay in (its footprint then stays inside
/// the arm's region and the map), in the table plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CentreBounds {
    pub lo: Point2<f64>,
    pub hi: Point2<f64>,
}

impl CentreBounds {
    /// The hand-centre box of a table-plane rectangle for a footprint;
    /// collapsed to the middle on an axis narrower than the hand.
    pub fn new(min_xy: [f64; 2], max_xy: [f64; 2], hand: &Footprint) -> Self {
        let half = [hand.half_x_m, hand.half_y_m];
        let mut lo = Point2::origin();
        let mut hi = Point2::origin();
        for k in 0..2 {
            if max_xy[k] - min_xy[k] <= 2.0 * half[k] {
                let m = (min_xy[k] + max_xy[k]) / 2.0;
                lo[k] = m;
                hi[k] = m;
            } else {
                lo[k] = min_xy[k] + half[k];
                hi[k] = max_xy[k] - half[k];
            }
        }
        Self { lo, hi }
    }

    /// Whether a hand centre is inside (with a rounding tolerance).
    pub fn contains(&self, p: &Point2<f64>) -> bool {
        let e = 1e-9;
        p.x >= self.lo.x - e && p.x <= self.hi.x + e && p.y >= self.lo.y - e && p.y <= self.hi.y + e
    }
}

/// A connecting move and how many of its first waypoints make up the exit
/// step (0 if none). The exit step starts inside a clearance zone and only
/// moves out of it, so it is left out of the collision check; the rest,
/// from the last exit waypoint on, is checked.
pub(crate) struct Connector {
    pub waypoints: Vec<PathPoint>,
    pub exit_points: usize,
}

/// The nearest point, on a single move along x or y, that is outside every
/// clearance zone the hand is low in and inside `bounds` (so the step never
/// leaves the arm's region or the map), moving only through zones that
/// already contain `from`. `from` itself when it is in none, or when no
/// such move exists (then the whole connector is checked).
fn exit_point(
    from: &Point3<f64>,
    hand: &Footprint,
    regions: &[CollisionRegion],
    cfg: &ZigzagConfig,
    bounds: &CentreBounds,
) -> Point3<f64> {
    let zones: Vec<(Point2<f64>, Point2<f64>)> = regions
        .iter()
        .filter(|r| from.z < clear_height_m(r, hand, cfg))
        .map(|r| grown_footprint(r, hand, cfg))
        .collect();
    let inside = |p: &Point2<f64>, (lo, hi): &(Point2<f64>, Point2<f64>)| {
        p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y
    };
    let start = Point2::new(from.x, from.y);
    let containing: Vec<bool> = zones.iter().map(|z| inside(&start, z)).collect();
    if !containing.iter().any(|&c| c) {
        return *from;
    }
    let nudge = 1e-6;
    let mut candidates: Vec<Point2<f64>> = Vec::new();
    for (lo, hi) in &zones {
        candidates.push(Point2::new(lo.x - nudge, start.y));
        candidates.push(Point2::new(hi.x + nudge, start.y));
        candidates.push(Point2::new(start.x, lo.y - nudge));
        candidates.push(Point2::new(start.x, hi.y + nudge));
    }
    candidates
        .into_iter()
        .filter(|c| bounds.contains(c) && zones.iter().all(|z| !inside(c, z)))
        .filter(|c| {
            zones.iter().zip(&containing).all(|((lo, hi), &contains)| {
                contains
                    || segment_in_rect(&start, c, lo, hi).is_none_or(|(t0, t1)| t1 - t0 <= 1e-12)
            })
        })
        .min_by(|a, b| (a - start).norm().total_cmp(&(b - start).norm()))
        .map_or(*from, |c| Point3::new(c.x, c.y, from.z))
}

/// The connecting move from `from` to `to`; `base_z_m` is the sweep
/// height (for the lift limit).
pub(crate) fn connect(
    from: &Point3<f64>,
    to: &Point3<f64>,
    hand: &Footprint,
    regions: &[CollisionRegion],
    cfg: &ZigzagConfig,
    bounds: &CentreBounds,
    base_z_m: f64,
) -> Result<Connector, PlanningError> {
    let mut corners = vec![*from];
    // 1. Step sideways out of every clearance zone the hand is low inside.
    let exit = exit_point(from, hand, regions, cfg, bounds);
    let has_exit = exit != *from;
    if has_exit {
        corners.push(exit);
    }
    // 2. A crossing height that clears every region the crossing passes.
    let (a, b) = (Point2::new(exit.x, exit.y), Point2::new(to.x, to.y));
    let mut z = exit.z.max(to.z);
    for (i, r) in regions.iter().enumerate() {
        let (lo, hi) = grown_footprint(r, hand, cfg);
        let h = clear_height_m(r, hand, cfg);
        if segment_in_rect(&a, &b, &lo, &hi).is_some() && h > z {
            check_lift_limit(i, r, base_z_m, hand, cfg)?;
            z = h;
        }
    }
    for p in [
        Point3::new(exit.x, exit.y, z),
        Point3::new(to.x, to.y, z),
        *to,
    ] {
        if (p - corners[corners.len() - 1]).norm() > 1e-12 {
            corners.push(p);
        }
    }
    // 3. Waypoints no further apart than the sweep's.
    let mut waypoints = vec![PathPoint {
        position_m: corners[0],
        lane_s_m: None,
    }];
    let mut exit_points = 0;
    for (i, w) in corners.windows(2).enumerate() {
        let n = ((w[1] - w[0]).norm() / cfg.waypoint_spacing_m)
            .ceil()
            .max(1.0) as usize;
        for k in 1..=n {
            waypoints.push(PathPoint {
                position_m: w[0] + (w[1] - w[0]) * (k as f64 / n as f64),
                lane_s_m: None,
            });
        }
        if i == 0 && has_exit {
            exit_points = waypoints.len();
        }
    }
    Ok(Connector {
        waypoints,
        exit_points,
    })
}
