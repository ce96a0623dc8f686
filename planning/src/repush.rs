//! Re-pushes (paper 003, III-B b): when the classifier is not confident,
//! up to three more pushes, each after translating the hand tangentially
//! around the estimated object centre, pushing along the new normal.
//!
//! Each re-push comes from a new side: the sides tried are the first push's
//! side turned by `+a, -a, +2a, -2a, ...` (`a = repush_angle_rad`, up to
//! half a turn), skipping any within `a / 2` of a side already used. The
//! hand backs off by `repush_standoff_m`, moves round on a circle about the
//! centre (keeping its orientation: a pure translation; the shorter way
//! round unless only the longer one is clear), then pushes in
//! over the standoff plus `push_distance_m`. A side whose back-off, arc or
//! push would touch a known collision region (checked with parry) or leave
//! the allowed area is skipped, and so is one that would push the object's
//! centre out of its area ([`RepushPlanner::with_object_area`], e.g. the
//! map: an object pushed off the searched table cannot be grasped). A
//! region the hand already overlaps where it stands (the margin of a
//! marked neighbour beside what it pushes) blocks only what follows the
//! back-off: backing off is the way out of it.
//!
//! The same search serves a first push that would push the object out:
//! [`RepushPlanner::first_from_another_side`] goes round to a side that
//! keeps it in, and that push counts as the first, not as a re-push.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::{CollisionRegion, HandShape, NormalSource, PlanningError, PushConfig, PushPlan};

/// A planned re-push.
#[derive(Debug, Clone, PartialEq)]
pub struct RepushPlan {
    /// Hand positions from where it is, backing off, round the arc, to the
    /// start of the push.
    pub reposition_m: Vec<Point3<f64>>,
    /// The push from the new side.
    pub push: PushPlan,
    /// Angle of the new side about the centre (direction centre -> hand).
    pub side_rad: f64,
}

/// What the re-push planner can offer.
#[derive(Debug, Clone, PartialEq)]
pub enum RepushOutcome {
    /// The next re-push.
    Planned(RepushPlan),
    /// `max_repushes` re-pushes have been planned already.
    LimitReached,
    /// Every remaining side is used, blocked or outside the allowed area;
    /// how many sides fell to each reason.
    NoFreeSide(SideRejections),
}

/// Why the sides round an object were not taken, one count per side (a
/// side is counted under the first reason that rules it out, in this
/// order).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SideRejections {
    /// Within half the re-push angle of a side pushed already.
    pub used: u32,
    /// Its push would move the object's centre out of its area.
    pub object_out: u32,
    /// Its back-off, arc or push leaves the allowed area (e.g. the arm's
    /// region grown by `repush_reach_m`), both ways round.
    pub outside_allowed: u32,
    /// Inside, but the hand would touch a collision region (a marked
    /// object, the other hand) both ways round.
    pub collides: u32,
}

impl std::fmt::Display for SideRejections {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "sides used {}, pushing the object out {}, leaving the arm's reach {}, \
             blocked {}",
            self.used, self.object_out, self.outside_allowed, self.collides
        )
    }
}

/// Plans re-pushes around one object, remembering the sides used.
#[derive(Debug, Clone)]
pub struct RepushPlanner {
    cfg: PushConfig,
    hand: HandShape,
    rotation: UnitQuaternion<f64>,
    first_side_rad: f64,
    sides_used_rad: Vec<f64>,
    repushes: u32,
    object_area_xy_m: Option<[[f64; 2]; 2]>,
}

/// How far `p` lies outside the table-plane box `[lo, hi]`, m (0 inside).
pub fn distance_outside_xy_m(p: &Point3<f64>, [lo, hi]: [[f64; 2]; 2]) -> f64 {
    let dx = (lo[0] - p.x).max(p.x - hi[0]).max(0.0);
    let dy = (lo[1] - p.y).max(p.y - hi[1]).max(0.0);
    dx.hypot(dy)
}

/// Whether moving an object's centre from `before` to `after` takes it out
/// of `area`, or further out than it already was (a push may bring an
/// object standing past the edge back in, or move it along the edge).
pub fn pushes_further_out(before: &Point3<f64>, after: &Point3<f64>, area: [[f64; 2]; 2]) -> bool {
    distance_outside_xy_m(after, area) > distance_outside_xy_m(before, area) + 1e-9
}

/// One side found clear: its angle, the reposition path, the push's start
/// and end.
struct Side {
    side_rad: f64,
    path: Vec<Point3<f64>>,
    start: Point3<f64>,
    end: Point3<f64>,
}

fn angle_between(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

impl RepushPlanner {
    /// A planner after `first` (the first push), for a hand of `hand` shape
    /// held at `rotation`.
    pub fn new(
        first: &PushPlan,
        hand: HandShape,
        rotation: UnitQuaternion<f64>,
        cfg: &PushConfig,
    ) -> Result<Self, PlanningError> {
        cfg.validate()?;
        let n = first.normal;
        if !n.iter().all(|x| x.is_finite()) {
            return Err(PlanningError::NonFinite {
                what: "first push normal".into(),
            });
        }
        if n.z.abs() > 1e-9 {
            return Err(PlanningError::InvalidInput {
                what: "first push normal z".into(),
                value: n.z.to_string(),
                range: "0 (a normal in the table plane)",
            });
        }
        let side = n.y.atan2(n.x);
        Ok(Self {
            cfg: cfg.clone(),
            hand,
            rotation,
            first_side_rad: side,
            sides_used_rad: vec![side],
            repushes: 0,
            object_area_xy_m: None,
        })
    }

    /// Skip sides whose push would move the object's centre (taken to
    /// travel `push_distance_m` with the hand) out of the table-plane box
    /// `area_xy_m` (`[min, max]`), or further out if it already stands
    /// past its edge.
    pub fn with_object_area(mut self, area_xy_m: [[f64; 2]; 2]) -> Self {
        self.object_area_xy_m = Some(area_xy_m);
        self
    }

    /// Sides used so far (the first push's and each re-push's), radians.
    pub fn sides_used_rad(&self) -> &[f64] {
        &self.sides_used_rad
    }

    /// The next re-push from the hand at `hand_m` round the object centre
    /// `centre_m` (its current estimate), avoiding `regions` and, if given,
    /// keeping the hand centre inside the table-plane box `allowed_xy_m`
    /// (`[min, max]`, e.g. the arm's search region grown by
    /// `repush_reach_m`, [`ArmRegion::grown_xy_m`](crate::ArmRegion::grown_xy_m)).
    pub fn next(
        &mut self,
        hand_m: &Point3<f64>,
        centre_m: &Point3<f64>,
        regions: &[CollisionRegion],
        allowed_xy_m: Option<[[f64; 2]; 2]>,
    ) -> Result<RepushOutcome, PlanningError> {
        let r_now = self.hand_radius_m(hand_m, centre_m, regions, "re-push")?;
        if self.repushes >= self.cfg.max_repushes {
            return Ok(RepushOutcome::LimitReached);
        }
        let found = match self.clear_side(hand_m, centre_m, regions, allowed_xy_m, r_now) {
            Ok(found) => found,
            Err(why) => return Ok(RepushOutcome::NoFreeSide(why)),
        };
        self.repushes += 1;
        Ok(RepushOutcome::Planned(self.take(found)))
    }

    /// For a first push that must not be made where the hand is (it would
    /// push the object out of its area): the nearest clear side round the
    /// object, as [`RepushPlanner::next`] picks them, made the first
    /// push's side. It does not count as a re-push.
    pub fn first_from_another_side(
        &mut self,
        hand_m: &Point3<f64>,
        centre_m: &Point3<f64>,
        regions: &[CollisionRegion],
        allowed_xy_m: Option<[[f64; 2]; 2]>,
    ) -> Result<RepushOutcome, PlanningError> {
        let r_now = self.hand_radius_m(hand_m, centre_m, regions, "first push")?;
        let found = match self.clear_side(hand_m, centre_m, regions, allowed_xy_m, r_now) {
            Ok(found) => found,
            Err(why) => return Ok(RepushOutcome::NoFreeSide(why)),
        };
        self.first_side_rad = found.side_rad;
        Ok(RepushOutcome::Planned(self.take(found)))
    }

    /// Checks the inputs; the hand's distance from the centre in the table
    /// plane, m.
    fn hand_radius_m(
        &self,
        hand_m: &Point3<f64>,
        centre_m: &Point3<f64>,
        regions: &[CollisionRegion],
        what: &str,
    ) -> Result<f64, PlanningError> {
        for (name, p) in [("hand position", hand_m), ("object centre", centre_m)] {
            if !p.iter().all(|x| x.is_finite()) {
                return Err(PlanningError::NonFinite {
                    what: format!("{what} {name}"),
                });
            }
        }
        CollisionRegion::validate_all(regions)?;
        let r_now = Vector3::new(hand_m.x - centre_m.x, hand_m.y - centre_m.y, 0.0).norm();
        if r_now < self.cfg.min_normal_length_m {
            return Err(PlanningError::DegenerateNormal {
                length_m: r_now,
                horizontal_fraction: 0.0,
                min_length_m: self.cfg.min_normal_length_m,
                min_horizontal_fraction: self.cfg.min_horizontal_fraction,
            });
        }
        Ok(r_now)
    }

    /// Records `found` as used and makes its plan.
    fn take(&mut self, found: Side) -> RepushPlan {
        let Side {
            side_rad,
            path,
            start,
            end,
        } = found;
        self.sides_used_rad.push(side_rad);
        RepushPlan {
            reposition_m: path,
            push: PushPlan {
                start_m: start,
                end_m: end,
                normal: Unit::new_normalize(Vector3::new(side_rad.cos(), side_rad.sin(), 0.0)),
                normal_source: NormalSource::Contacts,
                max_speed_m_per_s: self.cfg.max_speed_m_per_s,
                max_force_n: self.cfg.max_force_n,
            },
            side_rad,
        }
    }

    /// The first side, in the order `+a, -a, +2a, ...` from the first
    /// push's, not within `a / 2` of a used one, whose back-off, arc and
    /// push are clear and inside `allowed_xy_m`, and whose push keeps the
    /// object's centre in its area; or why none is.
    fn clear_side(
        &self,
        hand_m: &Point3<f64>,
        centre_m: &Point3<f64>,
        regions: &[CollisionRegion],
        allowed_xy_m: Option<[[f64; 2]; 2]>,
        r_now: f64,
    ) -> Result<Side, SideRejections> {
        let offset = Vector3::new(hand_m.x - centre_m.x, hand_m.y - centre_m.y, 0.0);
        let a = self.cfg.repush_angle_rad;
        let here = offset.y.atan2(offset.x);
        let radius = r_now + self.cfg.repush_standoff_m;
        let max_k = (PI / a + 1e-9).floor() as i64;
        let candidates = (1..=max_k).flat_map(|k| [k as f64 * a, -(k as f64) * a]);
        let in_box = |area: Option<[[f64; 2]; 2]>, p: &Point3<f64>| {
            area.is_none_or(|[lo, hi]| p.x >= lo[0] && p.x <= hi[0] && p.y >= lo[1] && p.y <= hi[1])
        };
        // The regions the hand's box does not already overlap where it
        // stands: all the back-off must keep clear of (`path_clear`).
        let at_start = Isometry3::from_parts(Translation3::from(hand_m.coords), self.rotation);
        let outside: Vec<CollisionRegion> = regions
            .iter()
            .filter(|r| !self.hand.intersects(&at_start, r))
            .copied()
            .collect();
        let mut why = SideRejections::default();
        let mut tried: Vec<f64> = Vec::new();
        for turn in candidates {
            let side = self.first_side_rad + turn;
            // Half a turn either way is one side (both ways round are tried
            // for each side below).
            if tried.iter().any(|&t| angle_between(t, side) < 1e-9) {
                continue;
            }
            tried.push(side);
            if self
                .sides_used_rad
                .iter()
                .any(|&u| angle_between(u, side) < a / 2.0 - 1e-9)
            {
                why.used += 1;
                continue;
            }
            let normal = Vector3::new(side.cos(), side.sin(), 0.0);
            let object_after = centre_m - normal * self.cfg.push_distance_m;
            if self
                .object_area_xy_m
                .is_some_and(|area| pushes_further_out(centre_m, &object_after, area))
            {
                why.object_out += 1;
                continue;
            }
            // The shorter way round first, then the longer.
            let mut inside_once = false;
            let clear = [false, true].into_iter().find_map(|longer| {
                let path = self.reposition(hand_m, centre_m, here, side, radius, longer);
                let start = *path.last().unwrap_or(hand_m);
                let end = start - normal * (self.cfg.repush_standoff_m + self.cfg.push_distance_m);
                let mut all = path.clone();
                all.push(end);
                if !all.iter().all(|p| in_box(allowed_xy_m, p)) {
                    return None;
                }
                inside_once = true;
                let free = self.path_clear(&all, regions, &outside);
                free.then_some(Side {
                    side_rad: side,
                    path,
                    start,
                    end,
                })
            });
            match clear {
                Some(found) => return Ok(found),
                None if inside_once => why.collides += 1,
                None => why.outside_allowed += 1,
            }
        }
        Err(why)
    }

    /// Whether the hand can follow `path` (its start where it stands, then
    /// the back-off) touching none of `regions`. A region the hand already
    /// overlaps where it stands (a marked neighbour's margin, beside the
    /// object it pushes) does not block the back-off, the way out of it:
    /// the back-off keeps clear of `outside` (the regions it does not
    /// overlap there), and from the back-off's end on the path must be
    /// clear of every region.
    fn path_clear(
        &self,
        path: &[Point3<f64>],
        regions: &[CollisionRegion],
        outside: &[CollisionRegion],
    ) -> bool {
        let first_leg = &path[..path.len().min(2)];
        let rest = path.get(1..).unwrap_or_default();
        self.hand
            .first_path_collision(&self.rotation, first_leg, outside)
            .is_none()
            && self
                .hand
                .first_path_collision(&self.rotation, rest, regions)
                .is_none()
    }

    /// Back off radially to `radius`, then round the circle from `here` to
    /// `side`, the shorter way or the longer.
    fn reposition(
        &self,
        hand_m: &Point3<f64>,
        centre_m: &Point3<f64>,
        here: f64,
        side: f64,
        radius: f64,
        longer: bool,
    ) -> Vec<Point3<f64>> {
        let at = |phi: f64| {
            Point3::new(
                centre_m.x + radius * phi.cos(),
                centre_m.y + radius * phi.sin(),
                hand_m.z,
            )
        };
        let sweep = {
            let d = (side - here).rem_euclid(2.0 * PI);
            let shorter = if d > PI { d - 2.0 * PI } else { d };
            if longer {
                shorter - 2.0 * PI * shorter.signum()
            } else {
                shorter
            }
        };
        let n = (sweep.abs() / self.cfg.arc_step_rad).ceil().max(1.0) as usize;
        let mut path = vec![*hand_m];
        path.extend((0..=n).map(|k| at(here + sweep * k as f64 / n as f64)));
        path
    }
}
