//! One arm's whole search path: the lanes, lifted over collision regions,
//! then rounds of gap passes over what the lifts leave unknown, all lifted
//! by one height profile and checked with parry.
//!
//! Which voxels a path leaves unknown is predicted by sweeping the hand box
//! along the sampled waypoints through the same conservative sweep the map
//! integrates ([`crate::sweep_box`]), on top of what is already known.

use nalgebra::{Isometry3, Point2, Translation3, UnitQuaternion};

use crate::connector::CentreBounds;
use crate::gap_passes::{plan_passes, Pass};
use crate::keep_out::route_around;
use crate::lift_profile::{Footprint, LiftProfile};
use crate::low_route::low_route;
use crate::reachability::Reach;
use crate::zigzag::{check_path, sample_path};
use crate::{
    sweep_box, CollisionRegion, HandShape, PathPoint, PlanningConfig, PlanningError, VoxelGrid,
};

/// Everything about the arm a search path depends on besides the regions.
pub(crate) struct PathContext<'a> {
    pub grid: &'a VoxelGrid,
    pub hand: &'a HandShape,
    pub rotation: &'a UnitQuaternion<f64>,
    pub footprint: Footprint,
    pub sweep_z_m: f64,
    pub cfg: &'a PlanningConfig,
    /// Where the hand centre may be.
    pub bounds: CentreBounds,
    /// Voxel columns `iy in begin..end` (all ix) the arm must cover.
    pub iy_ranges: &'a [(usize, usize)],
    /// Columns the hand may neither enter nor pass over.
    pub keep_outs: &'a [CollisionRegion],
    /// Each keep-out grown for the hand centre (what lanes are routed round).
    pub keep_out_rects: &'a [(Point2<f64>, Point2<f64>)],
}

/// Marks in `known` every voxel the hand sweeps along `path`.
pub(crate) fn mark_swept(
    grid: &VoxelGrid,
    hand: &HandShape,
    rotation: &UnitQuaternion<f64>,
    step_m: f64,
    path: &[PathPoint],
    known: &mut [bool],
) {
    let pose =
        |p: &PathPoint| Isometry3::from_parts(Translation3::from(p.position_m.coords), *rotation);
    for w in path.windows(2) {
        sweep_box(
            grid,
            &hand.half_extents_m,
            &pose(&w[0]),
            &pose(&w[1]),
            step_m,
            |v| known[grid.flat(v)] = true,
        );
    }
}

/// Column centres with a voxel that is unknown in `known` and that the
/// hand can hold from sweep height, and probes for the columns whose
/// unknown voxels only a raised hand can hold (one per distinct hand
/// centre).
fn targets(ctx: &PathContext, reach: &Reach, known: &[bool]) -> (Vec<Point2<f64>>, Vec<Pass>) {
    let [nx, _, nz] = ctx.grid.dims();
    let mut low = Vec::new();
    let mut probes: Vec<Pass> = Vec::new();
    for ix in 0..nx {
        for &(b, e) in ctx.iy_ranges {
            for iy in b..e {
                let start = ctx.grid.column_start(ix, iy);
                if (0..nz).all(|iz| known[start + iz]) {
                    continue;
                }
                let c = ctx.grid.centre_m([ix, iy, 0]);
                let xy = Point2::new(c.x, c.y);
                let Some((h, at)) = reach.column_best(&xy) else {
                    continue;
                };
                let unknown = |iz: usize| !known[start + iz];
                let voxel = |iz: usize| ctx.grid.centre_m([ix, iy, iz]);
                if (0..nz).any(|iz| unknown(iz) && reach.voxel_low_reachable(&voxel(iz), Some(h))) {
                    low.push(xy);
                } else if h > ctx.sweep_z_m
                    && (0..nz).any(|iz| unknown(iz) && reach.voxel_reachable(&voxel(iz), Some(h)))
                    && !probes
                        .iter()
                        .any(|p| p.probe.is_some_and(|q| (q - at).norm() < 1e-9))
                {
                    if let Some((from, via)) = reach.approach(&at, h) {
                        probes.push(Pass {
                            from,
                            to: from,
                            stretch: (from.x, from.x),
                            probe: Some(at),
                            via,
                        });
                    }
                }
            }
        }
    }
    (low, probes)
}

/// The longest ramp any zone needs (what a lifted move can spill over).
fn max_ramp_m(ctx: &PathContext, reach: &Reach) -> f64 {
    let z = &ctx.cfg.zigzag;
    reach
        .zones
        .iter()
        .filter(|zone| zone.clear_z_m.is_finite())
        .map(|zone| {
            z.min_ramp_length_m.max(
                std::f64::consts::FRAC_PI_2 * (zone.clear_z_m - ctx.sweep_z_m) / z.max_ramp_slope,
            )
        })
        .fold(0.0, f64::max)
}

/// Most back-and-forth runs of one pass (a pass next to a lifted move is
/// run repeatedly so that the ramp's spill onto it is made good).
const MAX_PASS_REPEATS: usize = 12;

/// The flat tour from `start` through the passes. Between passes it goes
/// low round the zones where it can. Where it cannot, the move is lifted
/// and its ramps spill, along the path, onto the pass it leaves and the one
/// it reaches; such a pass is grown along its free stretch and run back and
/// forth until one full run lies beyond the spill (`ramp_m` each side).
fn tour_over(reach: &Reach, passes: &[Pass], start: Point2<f64>, ramp_m: f64) -> Vec<Point2<f64>> {
    let mut tour = vec![start];
    // Whether the move into pass i is lifted: no low way there, or the
    // pass before is a probe (whose descent spills onward).
    let lifted_before: Vec<bool> = passes
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let from = if i == 0 { start } else { passes[i - 1].to };
            (i > 0 && passes[i - 1].probe.is_some()) || low_route(reach, &from, &p.from).is_none()
        })
        .collect();
    for (i, p) in passes.iter().enumerate() {
        let at = *tour.last().expect("tour starts at the lanes' end");
        if let Some(route) = low_route(reach, &at, &p.from) {
            tour.extend(route);
        }
        if let Some(top) = p.probe {
            tour.push(p.from);
            tour.extend(p.via);
            tour.push(top);
            tour.extend(p.via);
            tour.push(p.from);
            continue;
        }
        let lifted_in = lifted_before[i];
        let lifted_out = lifted_before.get(i + 1).copied().unwrap_or(false)
            || passes.get(i + 1).is_some_and(|n| n.probe.is_some());
        let spill = ramp_m * (u8::from(lifted_in) + u8::from(lifted_out)) as f64;
        if spill == 0.0 {
            tour.push(p.from);
            tour.push(p.to);
            continue;
        }
        let q = p.extended(2.0 * ramp_m);
        let len = (q.to.x - q.from.x).abs();
        let runs = if len < 1e-6 {
            1
        } else {
            ((1.0 + spill / len).ceil() as usize).clamp(1, MAX_PASS_REPEATS)
        };
        tour.push(q.from);
        for k in 0..runs {
            tour.push(if k % 2 == 0 { q.to } else { q.from });
        }
    }
    tour
}

/// The path over `lanes` (lane arc lengths `lane_s`, lanes at `lane_ys`)
/// past `regions`, followed by gap passes over what it would leave unknown
/// beyond `known` (indexed like the grid).
pub(crate) fn plan_search_path(
    ctx: &PathContext,
    lanes: &[Point2<f64>],
    lane_s: &[f64],
    lane_ys: &[f64],
    regions: &[CollisionRegion],
    known: &[bool],
) -> Result<Vec<PathPoint>, PlanningError> {
    if lanes.is_empty() {
        return Ok(Vec::new());
    }
    let z = &ctx.cfg.zigzag;
    let lanes_end = *lane_s.last().unwrap_or(&0.0);
    let mut poly = lanes.to_vec();
    let sample = |poly: &[Point2<f64>]| -> Result<Vec<PathPoint>, PlanningError> {
        let mut s = lane_s.to_vec();
        s.resize(poly.len(), lanes_end);
        let profile = LiftProfile::new(poly, ctx.sweep_z_m, &ctx.footprint, regions, z)?;
        let mut path = sample_path(poly, Some(&s), &profile, z.waypoint_spacing_m);
        for p in &mut path {
            if p.lane_s_m.is_some_and(|l| l > lanes_end + 1e-9) {
                p.lane_s_m = None;
            }
        }
        Ok(path)
    };
    let mut path = sample(&poly)?;
    if z.gap_pass_rounds > 0 {
        let reach = Reach::new(
            ctx.bounds,
            ctx.footprint,
            regions,
            ctx.keep_outs,
            ctx.sweep_z_m,
            z,
        );
        let step = ctx.cfg.hand.sweep_rotation_step_m;
        // Lanes at sweep height cover every column they pass: without a
        // zone there is nothing for gap passes to find.
        let rounds = if reach.zones.is_empty() {
            0
        } else {
            z.gap_pass_rounds
        };
        for _ in 0..rounds {
            let mut predicted = known.to_vec();
            mark_swept(
                ctx.grid,
                ctx.hand,
                ctx.rotation,
                step,
                &path,
                &mut predicted,
            );
            let (targets, probes) = targets(ctx, &reach, &predicted);
            if targets.is_empty() && probes.is_empty() {
                break;
            }
            let here = *poly.last().expect("lanes are not empty");
            let passes = plan_passes(&reach, &targets, probes, lane_ys, &here);
            if passes.is_empty() {
                break;
            }
            let tour = tour_over(&reach, &passes, here, max_ramp_m(ctx, &reach));
            let mut tour = tour;
            for (lo, hi) in ctx.keep_out_rects {
                tour = route_around(&tour, lo, hi, &ctx.bounds);
            }
            tour.dedup_by(|a, b| (*a - *b).norm() < 1e-12);
            poly.extend(tour.into_iter().skip(1));
            path = sample(&poly)?;
        }
    }
    let mut all = regions.to_vec();
    all.extend(ctx.keep_outs.iter().copied());
    check_path(ctx.hand, ctx.rotation, &path, &all, "search path")?;
    Ok(path)
}
