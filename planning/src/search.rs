//! The search state of each arm and of the pair: which waypoint is next,
//! how far along the lanes the hand has got, re-planning after a push or a
//! new collision region, handing the rest of a stopped arm's lanes to the
//! other arm, and the verdict (done, or not found with the coverage
//! reached).

use nalgebra::{Isometry3, Point2, Point3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::connector::{connect, CentreBounds};
use crate::keep_out::route_around;
use crate::lift_profile::{arc_lengths, check_lift_limit, Footprint};
use crate::reachability::Reach;
use crate::search_path::{mark_swept, plan_search_path, PathContext};
use crate::zigzag::{arm_yaw, check_path, footprint, lane_layout, lane_polyline, sweep_z};
use crate::{
    Arm, CollisionRegion, Coverage, HandShape, PathPoint, PlanningConfig, PlanningError, VoxelGrid,
    VoxelMap,
};

/// Where one arm's search stands.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum SearchStatus {
    /// Still sweeping.
    Exploring {
        /// Coverage of the regions this arm is responsible for.
        coverage: Coverage,
    },
    /// The regions this arm is responsible for are covered (at least
    /// `coverage_done_fraction`).
    Done {
        /// Coverage reached.
        coverage: Coverage,
    },
    /// The path, gap passes included, is finished but coverage stayed below
    /// `coverage_done_fraction`: reachable voxels that `gap_pass_rounds`
    /// rounds of passes and probes did not get, or a map that differs from
    /// what the path predicted (e.g. after a push;
    /// [`ArmSearch::replan_with_map`] plans passes over what is still
    /// unknown).
    Exhausted {
        /// Coverage reached.
        coverage: Coverage,
    },
    /// The arm was stopped.
    Stopped {
        /// Coverage reached.
        coverage: Coverage,
    },
}

impl SearchStatus {
    /// Whether the arm will sweep no further.
    pub fn is_finished(&self) -> bool {
        !matches!(self, SearchStatus::Exploring { .. })
    }
}

/// The search of both arms together.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum BimanualStatus {
    /// At least one arm is still sweeping.
    Searching,
    /// Both arms have finished and the target was not found.
    NotFound {
        /// Coverage of the left region.
        left: Coverage,
        /// Coverage of the right region.
        right: Coverage,
    },
}

/// One arm's search.
#[derive(Debug, Clone)]
pub struct ArmSearch {
    arm: Arm,
    cfg: PlanningConfig,
    hand: HandShape,
    rotation: UnitQuaternion<f64>,
    footprint: Footprint,
    sweep_z_m: f64,
    /// The lanes still to sweep, flat, with their arc lengths.
    work: Vec<Point2<f64>>,
    work_s: Vec<f64>,
    /// The lanes' y (candidate lines for gap passes).
    lane_ys: Vec<f64>,
    /// Columns this arm must never enter: the other arm's stopped hand, and
    /// collision regions too tall to pass over (`zigzag.max_lift_m`).
    keep_outs: Vec<CollisionRegion>,
    /// Each keep-out grown for the hand centre, as the lanes go round it.
    keep_out_rects: Vec<(Point2<f64>, Point2<f64>)>,
    /// Where the hand centre may be: the responsible regions' box.
    bounds: CentreBounds,
    grid: VoxelGrid,
    /// Voxels known explored: the map's when the search began or was last
    /// given a map, plus everything this hand has swept since.
    known: Vec<bool>,
    last_reached: Option<Point3<f64>>,
    waypoints: Vec<PathPoint>,
    /// Leading waypoints that step out of a clearance zone (not checked).
    exit_waypoints: usize,
    cursor: usize,
    progress_s: f64,
    stopped: bool,
    responsible: Vec<Arm>,
}

impl ArmSearch {
    /// A fresh search of `arm`'s region, lifted over the map's current
    /// collision regions.
    pub fn new(map: &VoxelMap, arm: Arm, cfg: &PlanningConfig) -> Result<Self, PlanningError> {
        cfg.validate()?;
        let region = map.arm_region(arm);
        let hand = HandShape::from_config(&cfg.hand);
        let yaw = arm_yaw(arm, cfg);
        let layout = lane_layout(&region, cfg);
        let work = lane_polyline(&layout);
        let work_s = arc_lengths(&work);
        let fp = footprint(&hand, yaw);
        let mut s = Self {
            arm,
            cfg: cfg.clone(),
            hand,
            rotation: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
            footprint: fp,
            sweep_z_m: sweep_z(&region, &hand, cfg),
            work,
            work_s,
            lane_ys: layout.lanes_y_m,
            keep_outs: Vec::new(),
            keep_out_rects: Vec::new(),
            bounds: CentreBounds::new(region.min_xy_m, region.max_xy_m, &fp),
            grid: map.grid().clone(),
            known: map.explored_mask(),
            last_reached: None,
            waypoints: Vec::new(),
            exit_waypoints: 0,
            cursor: 0,
            progress_s: 0.0,
            stopped: false,
            responsible: vec![arm],
        };
        let regions = s.keep_out_too_tall(&map.collision_regions());
        s.waypoints = s.lane_path(&regions)?;
        Ok(s)
    }

    /// `regions` less those too tall to pass over, which become keep-outs
    /// (once each): the lanes go round a region whose top needs the hand
    /// higher than `zigzag.max_lift_m`, rather than the whole search ending
    /// at it, and its columns count as unreachable.
    fn keep_out_too_tall(&mut self, regions: &[CollisionRegion]) -> Vec<CollisionRegion> {
        let mut passable = Vec::with_capacity(regions.len());
        for (i, r) in regions.iter().enumerate() {
            if check_lift_limit(i, r, self.sweep_z_m, &self.footprint, &self.cfg.zigzag).is_ok() {
                passable.push(*r);
            } else if !self.keep_outs.iter().any(|k| contains_xy(k, r)) {
                self.add_keep_out(*r);
            }
        }
        passable
    }

    /// Makes `keep_out` a keep-out: the remaining lanes are routed round it
    /// (grown by the hand's footprint and twice the lift clearance) and
    /// their progress starts again from the hand's place on them.
    fn add_keep_out(&mut self, keep_out: CollisionRegion) {
        let g = &self.footprint;
        let c = 2.0 * self.cfg.zigzag.lift_clearance_m;
        let lo = Point2::new(
            keep_out.min_m.x - g.half_x_m - c,
            keep_out.min_m.y - g.half_y_m - c,
        );
        let hi = Point2::new(
            keep_out.max_m.x + g.half_x_m + c,
            keep_out.max_m.y + g.half_y_m + c,
        );
        self.work = route_around(&self.remaining_work(), &lo, &hi, &self.bounds);
        self.work_s = arc_lengths(&self.work);
        self.progress_s = 0.0;
        self.keep_outs.push(keep_out);
        self.keep_out_rects.push((lo, hi));
    }

    /// Which arm.
    pub fn arm(&self) -> Arm {
        self.arm
    }

    /// The hand's orientation while searching.
    pub fn hand_rotation(&self) -> UnitQuaternion<f64> {
        self.rotation
    }

    /// The current path.
    pub fn waypoints(&self) -> &[PathPoint] {
        &self.waypoints
    }

    /// How many leading waypoints of the current path are the step
    /// sideways out of a collision region's clearance zone that started a
    /// re-planned path (0 if none). That step starts inside the zone (but
    /// clear of the region) and only moves out of it, so it is the one
    /// part of a path not collision-checked; everything from its last
    /// waypoint on is.
    pub fn exit_step_len(&self) -> usize {
        self.exit_waypoints
    }

    /// The next waypoint to reach, as a hand pose (`None` when finished or
    /// stopped).
    pub fn next_pose(&self) -> Option<Isometry3<f64>> {
        if self.stopped {
            return None;
        }
        self.waypoints
            .get(self.cursor)
            .map(|w| Isometry3::from_parts(w.position_m.coords.into(), self.rotation))
    }

    /// Marks the next waypoint as reached (and the hand's sweep from the
    /// last one as explored, for planning gap passes).
    pub fn advance(&mut self) {
        if let Some(w) = self.waypoints.get(self.cursor).copied() {
            if let Some(s) = w.lane_s_m {
                self.progress_s = self.progress_s.max(s);
            }
            if let Some(prev) = self.last_reached {
                let from = PathPoint {
                    position_m: prev,
                    lane_s_m: None,
                };
                mark_swept(
                    &self.grid,
                    &self.hand,
                    &self.rotation,
                    self.cfg.hand.sweep_rotation_step_m,
                    &[from, w],
                    &mut self.known,
                );
            }
            self.last_reached = Some(w.position_m);
            self.cursor += 1;
        }
    }

    /// How far along the lanes the hand has got, metres of lane.
    pub fn progress_m(&self) -> f64 {
        self.progress_s
    }

    /// Stops the arm (another arm found the target, or it is handed over).
    pub fn stop(&mut self) {
        self.stopped = true;
    }

    /// Re-plans the rest of the lanes from where the hand is now: after a
    /// push (the object moved and the map changed) or after new collision
    /// regions. The new path starts with a connecting move from `hand_m`
    /// back onto the lanes where the hand left them.
    pub fn replan(
        &mut self,
        hand_m: &Point3<f64>,
        regions: &[CollisionRegion],
    ) -> Result<(), PlanningError> {
        if !hand_m.iter().all(|x| x.is_finite()) {
            return Err(PlanningError::NonFinite {
                what: "replan hand position".into(),
            });
        }
        CollisionRegion::validate_all(regions)?;
        self.last_reached = None;
        let passable = self.keep_out_too_tall(regions);
        let regions = passable.as_slice();
        let lanes = self.lane_path(regions)?;
        let Some(first) = lanes.first() else {
            self.waypoints = Vec::new();
            self.exit_waypoints = 0;
            self.cursor = 0;
            return Ok(());
        };
        let c = connect(
            hand_m,
            &first.position_m,
            &self.footprint,
            regions,
            &self.cfg.zigzag,
            &self.bounds,
            self.sweep_z_m,
        )?;
        let checked_from = c.exit_points.saturating_sub(1);
        self.exit_waypoints = c.exit_points;
        let mut all_regions = regions.to_vec();
        all_regions.extend(self.keep_outs.iter().copied());
        check_path(
            &self.hand,
            &self.rotation,
            &c.waypoints[checked_from..],
            &all_regions,
            "connecting move",
        )?;
        // The connector ends on the lanes' first point; keep the lane's copy,
        // which carries the lane position.
        let mut path = c.waypoints;
        path.pop();
        path.extend(lanes);
        self.waypoints = path;
        self.cursor = 0;
        Ok(())
    }

    /// The lanes not yet swept, flat.
    fn remaining_work(&self) -> Vec<Point2<f64>> {
        let s = self.progress_s;
        let mut out = Vec::new();
        for i in 0..self.work.len() {
            if self.work_s[i] > s {
                if out.is_empty() && i > 0 {
                    let len = self.work_s[i] - self.work_s[i - 1];
                    let t = ((s - self.work_s[i - 1]) / len).clamp(0.0, 1.0);
                    out.push(self.work[i - 1] + (self.work[i] - self.work[i - 1]) * t);
                }
                out.push(self.work[i]);
            }
        }
        // At the lanes' end: their last point, from which gap passes go.
        // (Progress is summed from re-planned stretches' arc lengths and
        // may pass the end by rounding: compared with a tolerance, else a
        // re-plan there planned nothing, gap passes included.)
        if out.is_empty() {
            if let Some(last) = self.work.last() {
                if s <= *self.work_s.last().unwrap_or(&0.0) + 1e-9 {
                    out.push(*last);
                }
            }
        }
        out
    }

    /// Re-plans like [`ArmSearch::replan`] against the map's collision
    /// regions, first taking in what the map knows (so that gap passes go
    /// only where it is still unknown, e.g. after a push cleared an
    /// object's old place, or when the path ended `Exhausted`).
    pub fn replan_with_map(
        &mut self,
        hand_m: &Point3<f64>,
        map: &VoxelMap,
    ) -> Result<(), PlanningError> {
        let mask = map.explored_mask();
        if mask.len() != self.known.len() {
            return Err(PlanningError::InvalidInput {
                what: "replan_with_map map".into(),
                value: format!("{} voxels", mask.len()),
                range: "the map the search was built from",
            });
        }
        self.known = mask;
        self.replan(hand_m, &map.collision_regions())
    }

    /// The responsible arms' voxel columns.
    fn iy_ranges(&self) -> Vec<(usize, usize)> {
        let ny = self.grid.dims()[1];
        let split = self.split_iy();
        self.responsible
            .iter()
            .map(|a| match a {
                Arm::Right => (0, split),
                Arm::Left => (split, ny),
            })
            .collect()
    }

    fn split_iy(&self) -> usize {
        let ny = self.grid.dims()[1] as f64;
        (self.cfg.map.split_fraction * ny).round() as usize
    }

    /// The remaining lanes from the current progress, sampled and lifted,
    /// then the gap passes.
    fn lane_path(&self, regions: &[CollisionRegion]) -> Result<Vec<PathPoint>, PlanningError> {
        let poly = self.remaining_work();
        if poly.is_empty() {
            return Ok(Vec::new());
        }
        let lane_s: Vec<f64> = arc_lengths(&poly)
            .iter()
            .map(|s| s + self.progress_s)
            .collect();
        let iy_ranges = self.iy_ranges();
        let ctx = PathContext {
            grid: &self.grid,
            hand: &self.hand,
            rotation: &self.rotation,
            footprint: self.footprint,
            sweep_z_m: self.sweep_z_m,
            cfg: &self.cfg,
            bounds: self.bounds,
            iy_ranges: &iy_ranges,
            keep_outs: &self.keep_outs,
            keep_out_rects: &self.keep_out_rects,
        };
        plan_search_path(&ctx, &poly, &lane_s, &self.lane_ys, regions, &self.known)
    }

    /// Takes over `other`'s remaining lanes after `other` stopped with its
    /// hand at `other_hand`: `other` is stopped, its hand (grown by the
    /// collision margin, up to 2 m above the table for the arm above it)
    /// becomes a keep-out that this arm's lanes go round, and this arm's
    /// path continues from `hand_m` through its own remaining lanes and then
    /// the other's.
    pub fn take_over(
        &mut self,
        other: &mut ArmSearch,
        other_hand: &Isometry3<f64>,
        hand_m: &Point3<f64>,
        map: &VoxelMap,
    ) -> Result<(), PlanningError> {
        if other.arm == self.arm {
            return Err(PlanningError::InvalidInput {
                what: "take_over other arm".into(),
                value: format!("{:?}", other.arm),
                range: "the other arm",
            });
        }
        let t = other_hand.translation.vector;
        if !t.iter().all(|x| x.is_finite()) {
            return Err(PlanningError::NonFinite {
                what: "take_over other hand pose".into(),
            });
        }
        other.stop();
        let m = map.collision_margin_m();
        let fp = footprint(&other.hand, other_hand.rotation.euler_angles().2);
        let table = map.grid().origin_m().z;
        let keep_out = CollisionRegion {
            min_m: Point3::new(t.x - fp.half_x_m - m, t.y - fp.half_y_m - m, table),
            max_m: Point3::new(t.x + fp.half_x_m + m, t.y + fp.half_y_m + m, table + 2.0),
            object: None,
        };
        let mut work = self.remaining_work();
        work.extend(other.remaining_work());
        for (k, o) in self.known.iter_mut().zip(&other.known) {
            *k |= *o;
        }
        self.lane_ys.extend(other.lane_ys.iter().copied());
        self.bounds = CentreBounds {
            lo: self.bounds.lo.inf(&other.bounds.lo),
            hi: self.bounds.hi.sup(&other.bounds.hi),
        };
        self.work = work;
        self.work_s = arc_lengths(&self.work);
        self.progress_s = 0.0;
        self.add_keep_out(keep_out);
        self.responsible.push(other.arm);
        self.replan(hand_m, &map.collision_regions())
    }

    /// Coverage of every region this arm is responsible for, with the
    /// unreachable-voxel rule for this hand (the map's collision regions and
    /// this arm's keep-outs; see [`Coverage`]).
    pub fn coverage(&self, map: &VoxelMap) -> Coverage {
        let reach = Reach::new(
            self.bounds,
            self.footprint,
            &map.collision_regions(),
            &self.keep_outs,
            self.sweep_z_m,
            &self.cfg.zigzag,
        );
        self.responsible
            .iter()
            .map(|arm| map.coverage_with(*arm, Some(&reach)))
            .fold(
                Coverage {
                    explored: 0,
                    unreachable: 0,
                    total: 0,
                },
                Coverage::plus,
            )
    }

    /// Where this arm's search stands.
    pub fn status(&self, map: &VoxelMap) -> SearchStatus {
        let coverage = self.coverage(map);
        if self.stopped {
            SearchStatus::Stopped { coverage }
        } else if coverage.fraction() >= self.cfg.zigzag.coverage_done_fraction {
            SearchStatus::Done { coverage }
        } else if self.cursor >= self.waypoints.len() {
            SearchStatus::Exhausted { coverage }
        } else {
            SearchStatus::Exploring { coverage }
        }
    }
}

/// Both arms' searches.
#[derive(Debug, Clone)]
pub struct BimanualSearch {
    /// The left arm's search.
    pub left: ArmSearch,
    /// The right arm's search.
    pub right: ArmSearch,
}

impl BimanualSearch {
    /// Fresh searches of both regions.
    pub fn new(map: &VoxelMap, cfg: &PlanningConfig) -> Result<Self, PlanningError> {
        Ok(Self {
            left: ArmSearch::new(map, Arm::Left, cfg)?,
            right: ArmSearch::new(map, Arm::Right, cfg)?,
        })
    }

    /// One arm's search.
    pub fn arm_mut(&mut self, arm: Arm) -> &mut ArmSearch {
        match arm {
            Arm::Left => &mut self.left,
            Arm::Right => &mut self.right,
        }
    }

    /// Stops `stopped` (hand at `stopped_hand`) and gives the rest of its
    /// lanes to the other arm, whose hand is at `active_hand_m`.
    pub fn hand_over(
        &mut self,
        stopped: Arm,
        stopped_hand: &Isometry3<f64>,
        active_hand_m: &Point3<f64>,
        map: &VoxelMap,
    ) -> Result<(), PlanningError> {
        let (active, passive) = match stopped {
            Arm::Left => (&mut self.right, &mut self.left),
            Arm::Right => (&mut self.left, &mut self.right),
        };
        active.take_over(passive, stopped_hand, active_hand_m, map)
    }

    /// `NotFound` with both regions' coverage once neither arm sweeps any
    /// more (the caller stops the search itself when the target is found).
    /// The coverage is [`VoxelMap::search_coverage`]: unreachable voxels
    /// are counted apart; a keep-out at a stopped hand is not an obstacle
    /// of the map, so what lies under it stays unexplored.
    pub fn status(&self, map: &VoxelMap) -> BimanualStatus {
        if self.left.status(map).is_finished() && self.right.status(map).is_finished() {
            BimanualStatus::NotFound {
                left: map.search_coverage(Arm::Left, &self.left.cfg),
                right: map.search_coverage(Arm::Right, &self.right.cfg),
            }
        } else {
            BimanualStatus::Searching
        }
    }
}

/// Whether `outer`'s footprint holds `inner`'s (the same too-tall region
/// met again, or one already inside a keep-out).
fn contains_xy(outer: &CollisionRegion, inner: &CollisionRegion) -> bool {
    const TOLERANCE_M: f64 = 1e-9;
    outer.min_m.x <= inner.min_m.x + TOLERANCE_M
        && outer.min_m.y <= inner.min_m.y + TOLERANCE_M
        && outer.max_m.x >= inner.max_m.x - TOLERANCE_M
        && outer.max_m.y >= inner.max_m.y - TOLERANCE_M
}
