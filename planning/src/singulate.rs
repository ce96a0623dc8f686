//! Singulating push: when no bimanual grasp is feasible where an object
//! stands (its neighbours leave no room for a hand on any lateral axis),
//! one hand pushes it to where one is.
//!
//! Not in paper 003, whose verification grasp simply fails in clutter. The
//! sides round the object's estimated centre are tried
//! [`SINGULATION_SIDES`] apart. From a side, the hand comes down beside the
//! object (held at its search orientation, [`SINGULATION_STANDOFF_M`] off
//! the cloud's extent that way) and pushes `push_distance_m` toward the
//! centre; the object is taken to travel with the hand once it touches,
//! `push_distance_m - SINGULATION_STANDOFF_M`. A side is kept when:
//!
//! - the object's centre stays in its area (the searched table);
//! - the object, on its way, comes no nearer any obstacle it is not
//!   already clear of (its footprint: the cloud's radius in the table
//!   plane): it is never pushed into a neighbour;
//! - an arm's reach box holds the push's start and end (the arm whose hand
//!   stands nearer the start is tried first);
//! - that hand, moving over the start at transit height, coming down and
//!   pushing, touches none of its obstacles;
//! - the bimanual grasp of the cloud moved with the object is feasible
//!   ([`synthesize_bimanual_grasp`], with the grasp's obstacles).
//!
//! Of the sides kept, the one that leaves the object farthest from its
//! nearest obstacle is planned (the first such side on a tie).

use nalgebra::{Point3, UnitQuaternion, Vector3};

use crate::{
    bounding_box, synthesize_bimanual_grasp, Arm, BimanualGrasp, CollisionRegion, GraspSynthesis,
    HandShape, PlanningConfig, PlanningError,
};

/// Sides tried round the object (22.5 degrees apart).
pub const SINGULATION_SIDES: usize = 16;

/// The gap between the hand and the object's extent where the push
/// starts, m: the hand comes down clear of it.
pub const SINGULATION_STANDOFF_M: f64 = 0.01;

/// Where the object and the hands stand, and what they must keep clear of.
#[derive(Debug, Clone, Copy)]
pub struct SingulationScene<'a> {
    /// The object's contact points (world, m; e.g. one side mirrored
    /// through its estimated centre, as the grasp is planned from).
    pub cloud: &'a [Point3<f64>],
    /// What the grasp must keep clear of (the object's own marks left out),
    /// as [`synthesize_bimanual_grasp`] takes them; the object's way is
    /// checked against them too.
    pub grasp_obstacles: &'a [CollisionRegion],
    /// What each pushing hand must keep clear of (e.g. the marks grown by
    /// the map's margin and a column round the other hand), left then
    /// right.
    pub hand_obstacles: [&'a [CollisionRegion]; 2],
    /// Each hand's position now, left then right (world, m).
    pub hands_m: [Point3<f64>; 2],
    /// Each hand's orientation (held while it moves and pushes), left then
    /// right.
    pub hand_rotations: [UnitQuaternion<f64>; 2],
    /// The table's top, m.
    pub table_z_m: f64,
    /// The height the hands move over the table at, m (above every mark).
    pub transit_z_m: f64,
    /// The table-plane box the object's centre must stay in, `[min, max]`.
    pub object_area_xy_m: [[f64; 2]; 2],
    /// How far the hand pushes from the start, m.
    pub push_distance_m: f64,
}

/// A planned singulating push.
#[derive(Debug, Clone, PartialEq)]
pub struct SingulationPlan {
    /// The arm that pushes.
    pub arm: Arm,
    /// Its hand's way to the push's start: up to transit height where it
    /// stands, over the start, down to it (world, m; the start last).
    pub path_m: Vec<Point3<f64>>,
    /// Where the push ends (the hand, world, m).
    pub push_end_m: Point3<f64>,
    /// The push direction (world, unit, horizontal: toward the centre).
    pub direction: Vector3<f64>,
    /// The object's centre before the push (the cloud's middle, world, m).
    pub centre_m: Point3<f64>,
    /// Where its centre is expected after the push.
    pub centre_after_m: Point3<f64>,
    /// Its expected clearance from the nearest grasp obstacle there (its
    /// footprint's edge to the obstacle's box in the table plane), m.
    pub clearance_after_m: f64,
    /// The grasp expected to be feasible there.
    pub grasp_after: BimanualGrasp,
}

/// Why each side round the object was not taken (one count per side,
/// under the first reason that rules it out, in this order).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SingulationRejections {
    /// The object's centre would leave its area.
    pub pushes_out: usize,
    /// The object would be pushed nearer an obstacle it is not clear of.
    pub into_obstacle: usize,
    /// No arm reaches both the push's start and its end.
    pub unreachable: usize,
    /// Every arm that reaches it would touch an obstacle coming down or
    /// pushing.
    pub hand_blocked: usize,
    /// No grasp would be feasible where the object ends.
    pub no_grasp_after: usize,
}

impl std::fmt::Display for SingulationRejections {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "sides pushing the object out {}, into an obstacle {}, out of reach {}, \
             the hand blocked {}, no grasp after {}",
            self.pushes_out,
            self.into_obstacle,
            self.unreachable,
            self.hand_blocked,
            self.no_grasp_after
        )
    }
}

/// What the planner found.
#[derive(Debug, Clone, PartialEq)]
pub enum SingulationOutcome {
    /// The push to make.
    Planned(Box<SingulationPlan>),
    /// No side works; how many fell to each reason.
    NoSide(SingulationRejections),
}

/// Distance in the table plane from `p` to the box of `r`, m (0 inside).
fn distance_xy_m(p: &Point3<f64>, r: &CollisionRegion) -> f64 {
    let dx = (r.min_m.x - p.x).max(p.x - r.max_m.x).max(0.0);
    let dy = (r.min_m.y - p.y).max(p.y - r.max_m.y).max(0.0);
    dx.hypot(dy)
}

fn in_box(p: &Point3<f64>, lo: &[f64; 3], hi: &[f64; 3]) -> bool {
    (0..3).all(|k| p[k] >= lo[k] && p[k] <= hi[k])
}

/// Plans the singulating push of the object whose contact points are
/// `scene.cloud` (see the module's rules), or says why no side works.
pub fn plan_singulation(
    scene: &SingulationScene<'_>,
    cfg: &PlanningConfig,
) -> Result<SingulationOutcome, PlanningError> {
    cfg.validate()?;
    CollisionRegion::validate_all(scene.grasp_obstacles)?;
    for regions in scene.hand_obstacles {
        CollisionRegion::validate_all(regions)?;
    }
    if scene.cloud.is_empty() {
        return Err(PlanningError::Empty {
            what: "object point cloud",
        });
    }
    let finite = |p: &Point3<f64>| p.iter().all(|x| x.is_finite());
    if let Some(i) = scene.cloud.iter().position(|p| !finite(p)) {
        return Err(PlanningError::NonFinite {
            what: format!("object point cloud point {i}"),
        });
    }
    if !scene.hands_m.iter().all(finite)
        || ![scene.table_z_m, scene.transit_z_m, scene.push_distance_m]
            .iter()
            .all(|x| x.is_finite())
    {
        return Err(PlanningError::NonFinite {
            what: "hand position, table height, transit height or push distance".into(),
        });
    }
    if scene.push_distance_m <= 0.0 {
        return Err(PlanningError::InvalidInput {
            what: "singulation push distance, m".into(),
            value: scene.push_distance_m.to_string(),
            range: "(0, inf)",
        });
    }
    let hand = HandShape::from_config(&cfg.hand);
    let g = &cfg.grasp;
    let [lo, hi] = bounding_box(scene.cloud);
    let centre = Point3::new(
        (lo.x + hi.x) / 2.0,
        (lo.y + hi.y) / 2.0,
        (lo.z + hi.z) / 2.0,
    );
    let radius = scene
        .cloud
        .iter()
        .map(|p| (p.x - centre.x).hypot(p.y - centre.y))
        .fold(0.0, f64::max);
    let push_z = scene.table_z_m + hand.half_extents_m.z + g.table_clearance_m;
    let travel = (scene.push_distance_m - SINGULATION_STANDOFF_M).max(0.0);
    let [area_lo, area_hi] = scene.object_area_xy_m;
    let inside_area = |p: &Point3<f64>| {
        p.x >= area_lo[0] && p.x <= area_hi[0] && p.y >= area_lo[1] && p.y <= area_hi[1]
    };
    let clearance = |p: &Point3<f64>| {
        scene
            .grasp_obstacles
            .iter()
            .map(|r| distance_xy_m(p, r) - radius)
            .fold(f64::INFINITY, f64::min)
    };
    let mut why = SingulationRejections::default();
    let mut best: Option<SingulationPlan> = None;
    for k in 0..SINGULATION_SIDES {
        let phi = k as f64 * std::f64::consts::TAU / SINGULATION_SIDES as f64;
        // From the centre toward the hand; the push goes the other way.
        let out = Vector3::new(phi.cos(), phi.sin(), 0.0);
        let shift = -out * travel;
        let after = centre + shift;
        if !inside_area(&after) {
            why.pushes_out += 1;
            continue;
        }
        let into_obstacle = scene.grasp_obstacles.iter().any(|r| {
            let before = distance_xy_m(&centre, r);
            (1..=4).any(|i| {
                let at = centre + shift * (i as f64 / 4.0);
                distance_xy_m(&at, r) < before.min(radius) - 1e-9
            })
        });
        if into_obstacle {
            why.into_obstacle += 1;
            continue;
        }
        let extent = scene
            .cloud
            .iter()
            .map(|p| (p - centre).dot(&out))
            .fold(0.0, f64::max);
        let mut arms = [Arm::Left, Arm::Right];
        let index = |arm: Arm| usize::from(arm == Arm::Right);
        let along = |arm: Arm| {
            let h = scene.hands_m[index(arm)];
            (h.x - centre.x - out.x * extent).hypot(h.y - centre.y - out.y * extent)
        };
        if along(Arm::Right) < along(Arm::Left) {
            arms.swap(0, 1);
        }
        let mut reached = false;
        let mut planned = None;
        for arm in arms {
            let i = index(arm);
            let rotation = scene.hand_rotations[i];
            // The hand box's half depth along `out`, held as it is.
            let m = rotation.to_rotation_matrix();
            let depth: f64 = (0..3)
                .map(|a| ((m * Vector3::ith(a, 1.0)).dot(&out) * hand.half_extents_m[a]).abs())
                .sum();
            let start_xy = centre + out * (extent + depth + SINGULATION_STANDOFF_M);
            let start = Point3::new(start_xy.x, start_xy.y, push_z);
            let end = start - out * scene.push_distance_m;
            let (reach_lo, reach_hi) = match arm {
                Arm::Left => (&g.left_reach_min_m, &g.left_reach_max_m),
                Arm::Right => (&g.right_reach_min_m, &g.right_reach_max_m),
            };
            if !(in_box(&start, reach_lo, reach_hi) && in_box(&end, reach_lo, reach_hi)) {
                continue;
            }
            reached = true;
            let here = scene.hands_m[i];
            let transit = scene.transit_z_m.max(here.z);
            let over = Point3::new(start.x, start.y, transit);
            // The hand's own rise where it stands is not checked (it may
            // still touch what it left); the way over at transit height,
            // down over the start and the push are.
            let risen = Point3::new(here.x, here.y, transit);
            let checked = [risen, over, start, end];
            if hand
                .first_path_collision(&rotation, &checked, scene.hand_obstacles[i])
                .is_some()
            {
                continue;
            }
            planned = Some((arm, here, transit, over, start, end));
            break;
        }
        let Some((arm, here, transit, over, start, end)) = planned else {
            if reached {
                why.hand_blocked += 1;
            } else {
                why.unreachable += 1;
            }
            continue;
        };
        let moved: Vec<Point3<f64>> = scene.cloud.iter().map(|p| p + shift).collect();
        let grasp =
            match synthesize_bimanual_grasp(&moved, scene.grasp_obstacles, scene.table_z_m, cfg)? {
                GraspSynthesis::Feasible(grasp) => grasp,
                GraspSynthesis::Infeasible(_) => {
                    why.no_grasp_after += 1;
                    continue;
                }
            };
        let clearance_after = clearance(&after);
        if best
            .as_ref()
            .is_some_and(|b| b.clearance_after_m >= clearance_after)
        {
            continue;
        }
        best = Some(SingulationPlan {
            arm,
            path_m: vec![Point3::new(here.x, here.y, transit), over, start],
            push_end_m: end,
            direction: -out,
            centre_m: centre,
            centre_after_m: after,
            clearance_after_m: clearance_after,
            grasp_after: *grasp,
        });
    }
    Ok(match best {
        Some(plan) => SingulationOutcome::Planned(Box::new(plan)),
        None => SingulationOutcome::NoSide(why),
    })
}
