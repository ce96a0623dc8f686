//! The boustrophedon (zig-zag) sweep over one arm's region (paper 003,
//! III-B a: "a predefined zig-zag trajectory ensures full coverage").
//!
//! Lanes run along x (away from and towards the robot) and step across y.
//! The hand keeps one orientation (yaw from config) for the whole sweep, so
//! every move is a translation. Lanes are spaced from the sensing width with
//! at least the configured overlap, using the fewest lanes, spread evenly so
//! that the first and last lanes touch the region's edges. The hand's
//! footprint never leaves the region. Over collision regions the path
//! follows a [`LiftProfile`](crate::lift_profile); after the lanes come gap
//! passes over what the lifts leave unknown (`gap_passes.rs`); the result
//! is checked with parry against the hand box.

use nalgebra::{Point2, Point3, UnitQuaternion, Vector3};

use crate::connector::CentreBounds;
use crate::lift_profile::{arc_lengths, Footprint, LiftProfile};
use crate::search_path::{plan_search_path, PathContext};
use crate::{Arm, ArmRegion, CollisionRegion, HandShape, PlanningConfig, PlanningError, VoxelGrid};

/// One waypoint of a search path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Hand centre position.
    pub position_m: Point3<f64>,
    /// Arc length along the flat lane polyline this point stands for, or
    /// `None` on a connecting move that is not part of the lanes.
    pub lane_s_m: Option<f64>,
}

/// Where the lanes of one region lie.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneLayout {
    /// The y of each lane, in sweep order.
    pub lanes_y_m: Vec<f64>,
    /// Hand-centre x where each lane begins and ends (inside the region).
    pub x_range_m: [f64; 2],
    /// Distance between neighbouring lanes (0 with a single lane).
    pub spacing_m: f64,
    /// Real overlap of neighbouring lanes as a fraction of the sensing width
    /// (0 with a single lane).
    pub overlap_fraction: f64,
}

/// A search path for one arm.
#[derive(Debug, Clone, PartialEq)]
pub struct ZigzagPlan {
    /// Whose path.
    pub arm: Arm,
    /// The hand's orientation along the whole path.
    pub hand_rotation: UnitQuaternion<f64>,
    /// The lanes.
    pub layout: LaneLayout,
    /// Hand-centre height while sweeping (hand bottom just above the table).
    pub sweep_z_m: f64,
    /// Waypoints, at most `waypoint_spacing_m` apart, plus every corner and
    /// every lift break point: the lanes (`lane_s_m` set), then the gap
    /// passes and the moves between them (`lane_s_m` `None`).
    pub waypoints: Vec<PathPoint>,
}

impl ZigzagPlan {
    /// The waypoint positions alone.
    pub fn positions(&self) -> Vec<Point3<f64>> {
        self.waypoints.iter().map(|w| w.position_m).collect()
    }
}

/// The hand's world footprint for a yaw.
pub(crate) fn footprint(hand: &HandShape, yaw: f64) -> Footprint {
    let (s, c) = yaw.sin_cos();
    let h = hand.half_extents_m;
    Footprint {
        half_x_m: c.abs() * h.x + s.abs() * h.y,
        half_y_m: s.abs() * h.x + c.abs() * h.y,
        half_z_m: h.z,
    }
}

/// The hand's yaw for an arm.
pub(crate) fn arm_yaw(arm: Arm, cfg: &PlanningConfig) -> f64 {
    match arm {
        Arm::Left => cfg.zigzag.left_hand_yaw_rad,
        Arm::Right => cfg.zigzag.right_hand_yaw_rad,
    }
}

/// Hand-centre height while sweeping.
pub(crate) fn sweep_z(region: &ArmRegion, hand: &HandShape, cfg: &PlanningConfig) -> f64 {
    region.table_z_m + cfg.zigzag.sweep_clearance_m + hand.half_extents_m.z
}

/// Lane positions for a region.
pub fn lane_layout(region: &ArmRegion, cfg: &PlanningConfig) -> LaneLayout {
    let hand = HandShape::from_config(&cfg.hand);
    let fp = footprint(&hand, arm_yaw(region.arm, cfg));
    let w = cfg.zigzag.sensing_width_m;
    let half_lane = (w / 2.0).max(fp.half_y_m);
    let centre = |lo: f64, hi: f64, half: f64| {
        if hi - lo <= 2.0 * half {
            let m = (lo + hi) / 2.0;
            [m, m]
        } else {
            [lo + half, hi - half]
        }
    };
    let x_range_m = centre(region.min_xy_m[0], region.max_xy_m[0], fp.half_x_m);
    let [y_lo, y_hi] = centre(region.min_xy_m[1], region.max_xy_m[1], half_lane);
    let span = y_hi - y_lo;
    let nominal = w * (1.0 - cfg.zigzag.lane_overlap_fraction);
    let gaps = if span <= 1e-12 {
        0
    } else {
        (span / nominal - 1e-9).ceil().max(1.0) as usize
    };
    let spacing_m = if gaps == 0 { 0.0 } else { span / gaps as f64 };
    // Both arms step across y the same way (towards -y): the left from its
    // outer edge to the split, the right from the split to its outer edge.
    // The hands stay a region apart, so they sweep the lanes either side of
    // the split at different times. Mirrored (both finishing at the
    // split), the hands swept those lanes side by side, their edges
    // touching, and an object standing on the split was pushed along
    // between them with each hand taking its touch for the other hand.
    let lanes_y_m = (0..=gaps).map(|k| y_hi - k as f64 * spacing_m).collect();
    LaneLayout {
        lanes_y_m,
        x_range_m,
        spacing_m,
        overlap_fraction: if gaps == 0 { 0.0 } else { 1.0 - spacing_m / w },
    }
}

/// The flat lane polyline: lane 0 away from the robot, lane 1 back, ...
pub(crate) fn lane_polyline(layout: &LaneLayout) -> Vec<Point2<f64>> {
    let [xa, xb] = layout.x_range_m;
    let mut poly = Vec::with_capacity(layout.lanes_y_m.len() * 2);
    for (k, &y) in layout.lanes_y_m.iter().enumerate() {
        let (from, to) = if k % 2 == 0 { (xa, xb) } else { (xb, xa) };
        poly.push(Point2::new(from, y));
        if to != from {
            poly.push(Point2::new(to, y));
        }
    }
    poly
}

/// Samples a polyline into waypoints with the lift profile's heights.
/// `lane_s` gives the lane arc length of each vertex (`None` for
/// connecting polylines).
pub(crate) fn sample_path(
    poly: &[Point2<f64>],
    lane_s: Option<&[f64]>,
    profile: &LiftProfile,
    spacing_m: f64,
) -> Vec<PathPoint> {
    let s = arc_lengths(poly);
    let breaks: Vec<f64> = profile.breakpoints().collect();
    let mut out = Vec::new();
    for i in 0..poly.len() {
        let here = |t: f64| {
            let len = if i + 1 < poly.len() {
                s[i + 1] - s[i]
            } else {
                0.0
            };
            let xy = if len > 0.0 {
                poly[i] + (poly[i + 1] - poly[i]) * (t / len)
            } else {
                poly[i]
            };
            PathPoint {
                position_m: Point3::new(xy.x, xy.y, profile.z_at(s[i] + t)),
                lane_s_m: lane_s.map(|l| l[i] + t),
            }
        };
        out.push(here(0.0));
        if i + 1 == poly.len() {
            break;
        }
        let len = s[i + 1] - s[i];
        let mut ts: Vec<f64> = breaks
            .iter()
            .map(|b| b - s[i])
            .filter(|&t| t > 1e-9 && t < len - 1e-9)
            .collect();
        let n = (len / spacing_m).ceil() as usize;
        ts.extend((1..n).map(|k| len * k as f64 / n as f64));
        ts.sort_by(f64::total_cmp);
        ts.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        out.extend(ts.into_iter().map(here));
    }
    out
}

/// Checks a path with parry; `what` names it in the error.
pub(crate) fn check_path(
    hand: &HandShape,
    rotation: &UnitQuaternion<f64>,
    path: &[PathPoint],
    regions: &[CollisionRegion],
    what: &'static str,
) -> Result<(), PlanningError> {
    let pts: Vec<_> = path.iter().map(|p| p.position_m).collect();
    match hand.first_path_collision(rotation, &pts, regions) {
        None => Ok(()),
        Some((waypoint, region)) => Err(PlanningError::PathCollides {
            what,
            region,
            waypoint,
            next: (waypoint + 1).min(pts.len().saturating_sub(1)),
        }),
    }
}

/// The zig-zag search path over `region` of a map built from `cfg.map`,
/// lifted over `regions`, with gap passes over what the lifts would leave
/// unknown in an otherwise unexplored map.
pub fn plan_zigzag(
    region: &ArmRegion,
    cfg: &PlanningConfig,
    regions: &[CollisionRegion],
) -> Result<ZigzagPlan, PlanningError> {
    cfg.validate()?;
    CollisionRegion::validate_all(regions)?;
    let grid = VoxelGrid::new(&cfg.map)?;
    let hand = HandShape::from_config(&cfg.hand);
    let yaw = arm_yaw(region.arm, cfg);
    let fp = footprint(&hand, yaw);
    let layout = lane_layout(region, cfg);
    let poly = lane_polyline(&layout);
    let lane_s = arc_lengths(&poly);
    let sweep_z_m = sweep_z(region, &hand, cfg);
    let hand_rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
    let ctx = PathContext {
        grid: &grid,
        hand: &hand,
        rotation: &hand_rotation,
        footprint: fp,
        sweep_z_m,
        cfg,
        bounds: CentreBounds::new(region.min_xy_m, region.max_xy_m, &fp),
        iy_ranges: &[(region.iy_begin, region.iy_end)],
        keep_outs: &[],
        keep_out_rects: &[],
    };
    let known = vec![false; grid.len()];
    let waypoints = plan_search_path(&ctx, &poly, &lane_s, &layout.lanes_y_m, regions, &known)?;
    Ok(ZigzagPlan {
        arm: region.arm,
        hand_rotation,
        layout,
        sweep_z_m,
        waypoints,
    })
}
