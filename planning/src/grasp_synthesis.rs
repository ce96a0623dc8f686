//! Bimanual grasp synthesis (paper 003, III-A: "the grasp pose in SE(3)^2
//! is computed deterministically from the tactile point cloud geometry").
//!
//! Candidate axes lie in the table plane, `axis_search_step_rad` apart over
//! half a turn. For each, the cloud's extent along the axis is its width
//! there; candidates are tried narrowest first. The object's centre for an
//! axis is the middle of the cloud's extent along the axis, across it and
//! in height (raised if needed so the hands clear the table). The hands sit
//! on the axis either side, palms (hand +x) facing the centre, touching the
//! extent. A candidate is kept if the axis is lateral enough for the left
//! hand to stay left, the width is within reach of the two hands, every
//! pose is inside its arm's reach box, and neither hand, moving in from its
//! approach pose or out to its retreat pose, touches a collision region
//! (checked with parry). When every axis collides at the configured
//! approach distance, shorter approaches are tried (1 cm less each, down
//! to `min_approach_distance_m`): the hands then come down nearer the
//! object, between it and its neighbours.

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::{Arm, CollisionRegion, GraspConfig, HandShape, PlanningConfig, PlanningError};

/// One hand's part of a bimanual grasp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandGrasp {
    /// Which arm.
    pub arm: Arm,
    /// Hand pose with the palm on the object's extent.
    pub grasp_pose: Isometry3<f64>,
    /// Start of the approach, `approach_distance_m` outside the grasp pose.
    pub approach_pose: Isometry3<f64>,
    /// Where the hand backs off to, `retreat_distance_m` outside.
    pub retreat_pose: Isometry3<f64>,
    /// The palm normal (the hand's +x), pointing at the object centre.
    pub palm_normal: Unit<Vector3<f64>>,
    /// Hand centre to object centre, along the axis, when the skin first
    /// touches the object's measured extent.
    pub touch_distance_m: f64,
    /// Hand travel from the approach pose to that first touch.
    pub approach_travel_m: f64,
}

/// A pair of opposing hand poses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BimanualGrasp {
    /// Estimated object centre the axis passes through.
    pub centre_m: Point3<f64>,
    /// Grasp axis in the table plane, from the right hand to the left.
    pub axis: Unit<Vector3<f64>>,
    /// Object width along the axis.
    pub width_m: f64,
    /// The left hand.
    pub left: HandGrasp,
    /// The right hand.
    pub right: HandGrasp,
}

/// Why no axis gave a grasp: how many candidates each check turned down.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GraspRejections {
    /// Axis too close to the x axis (the hands would cross).
    pub not_lateral: usize,
    /// Object wider than `max_object_width_m` along the axis.
    pub too_wide: usize,
    /// A pose outside its arm's reach box.
    pub unreachable: usize,
    /// A hand's approach or retreat touches a collision region.
    pub colliding: usize,
}

/// The result of grasp synthesis: a grasp, or why there is none.
#[derive(Debug, Clone, PartialEq)]
pub enum GraspSynthesis {
    /// The narrowest feasible grasp.
    Feasible(Box<BimanualGrasp>),
    /// No candidate axis passed; the counts say why.
    Infeasible(GraspRejections),
}

fn in_box(p: &Vector3<f64>, lo: &[f64; 3], hi: &[f64; 3]) -> bool {
    (0..3).all(|k| p[k] >= lo[k] && p[k] <= hi[k])
}

fn pose(position: Point3<f64>, palm_normal: &Vector3<f64>) -> Isometry3<f64> {
    let x = *palm_normal;
    let z = Vector3::z();
    let y = z.cross(&x);
    let r = Rotation3::from_basis_unchecked(&[x, y, z]);
    Isometry3::from_parts(
        Translation3::from(position.coords),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

/// The approach distances tried, longest first: the configured one, then
/// 1 cm shorter each down to `min_approach_distance_m`.
fn approach_distances_m(g: &GraspConfig) -> Vec<f64> {
    const STEP_M: f64 = 0.01;
    let mut out = vec![g.approach_distance_m];
    let mut d = g.approach_distance_m - STEP_M;
    while d > g.min_approach_distance_m + 1e-9 {
        out.push(d);
        d -= STEP_M;
    }
    if g.min_approach_distance_m < g.approach_distance_m {
        out.push(g.min_approach_distance_m);
    }
    out
}

/// Synthesises a bimanual grasp of the object whose accumulated contact
/// points are `cloud`, avoiding `regions` (leave the object's own region
/// out), on a table at `table_z_m`.
pub fn synthesize_bimanual_grasp(
    cloud: &[Point3<f64>],
    regions: &[CollisionRegion],
    table_z_m: f64,
    cfg: &PlanningConfig,
) -> Result<GraspSynthesis, PlanningError> {
    cfg.validate()?;
    CollisionRegion::validate_all(regions)?;
    if cloud.is_empty() {
        return Err(PlanningError::Empty {
            what: "object point cloud",
        });
    }
    for (i, p) in cloud.iter().enumerate() {
        if !p.iter().all(|x| x.is_finite()) {
            return Err(PlanningError::NonFinite {
                what: format!("object point cloud point {i}"),
            });
        }
    }
    if !table_z_m.is_finite() {
        return Err(PlanningError::NonFinite {
            what: "table height".into(),
        });
    }
    let g: &GraspConfig = &cfg.grasp;
    let hand = HandShape::from_config(&cfg.hand);
    let hx = hand.half_extents_m.x;
    let steps = (std::f64::consts::PI / g.axis_search_step_rad).ceil() as usize;
    let extent = |u: &Vector3<f64>| {
        cloud
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                let t = p.coords.dot(u);
                (lo.min(t), hi.max(t))
            })
    };
    let mut candidates: Vec<(f64, usize, Vector3<f64>)> = (0..steps)
        .map(|k| {
            let phi = k as f64 * std::f64::consts::PI / steps as f64;
            let mut u = Vector3::new(phi.cos(), phi.sin(), 0.0);
            if u.y < 0.0 {
                u = -u;
            }
            let (lo, hi) = extent(&u);
            (hi - lo, k, u)
        })
        .collect();
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let (z_lo, z_hi) = cloud
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.z), hi.max(p.z))
        });
    let z = ((z_lo + z_hi) / 2.0).max(table_z_m + hand.half_extents_m.z + g.table_clearance_m);
    // Each axis's geometry once: its width, direction and object centre.
    let axes: Vec<(f64, Vector3<f64>, Point3<f64>)> = candidates
        .iter()
        .map(|&(width, _, u)| {
            let v = Vector3::new(-u.y, u.x, 0.0);
            let (ulo, uhi) = extent(&u);
            let (vlo, vhi) = extent(&v);
            let centre =
                Point3::from(u * (ulo + uhi) / 2.0 + v * (vlo + vhi) / 2.0) + Vector3::z() * z;
            (width, u, centre)
        })
        .collect();
    // The full approach first; shorter ones only when no axis is feasible
    // there. The rejections reported are the last (shortest) pass's.
    let mut why = GraspRejections::default();
    for approach_m in approach_distances_m(g) {
        why = GraspRejections::default();
        for &(width, u, centre) in &axes {
            match axis_grasp(width, u, centre, approach_m, hx, &hand, regions, g) {
                Ok(grasp) => return Ok(GraspSynthesis::Feasible(Box::new(grasp))),
                Err(reject) => why.count(reject),
            }
        }
        // A shorter approach helps only a hand that collided or left its
        // reach box.
        if why.colliding == 0 && why.unreachable == 0 {
            break;
        }
    }
    Ok(GraspSynthesis::Infeasible(why))
}

/// Why one candidate was turned down.
enum Rejection {
    NotLateral,
    TooWide,
    Unreachable,
    Colliding,
}

impl GraspRejections {
    fn count(&mut self, why: Rejection) {
        match why {
            Rejection::NotLateral => self.not_lateral += 1,
            Rejection::TooWide => self.too_wide += 1,
            Rejection::Unreachable => self.unreachable += 1,
            Rejection::Colliding => self.colliding += 1,
        }
    }
}

/// The grasp along axis `u` (unit, table plane) of an object `width_m` wide
/// centred at `centre`, with hands starting `approach_m` out, or why it is
/// rejected.
#[allow(clippy::too_many_arguments)]
fn axis_grasp(
    width_m: f64,
    u: Vector3<f64>,
    centre: Point3<f64>,
    approach_m: f64,
    hx: f64,
    hand: &HandShape,
    regions: &[CollisionRegion],
    g: &GraspConfig,
) -> Result<BimanualGrasp, Rejection> {
    if u.y < g.min_axis_lateral_component {
        return Err(Rejection::NotLateral);
    }
    if width_m > g.max_object_width_m {
        return Err(Rejection::TooWide);
    }
    let touch = width_m / 2.0 + hx;
    let retreat_m = g.retreat_distance_m.min(approach_m);
    let side = |arm: Arm| {
        let out = if arm == Arm::Left { u } else { -u };
        let palm = -out;
        let at = |d: f64| pose(centre + out * d, &palm);
        HandGrasp {
            arm,
            grasp_pose: at(touch),
            approach_pose: at(touch + approach_m),
            retreat_pose: at(touch + retreat_m),
            palm_normal: Unit::new_normalize(palm),
            touch_distance_m: touch,
            approach_travel_m: approach_m,
        }
    };
    let (left, right) = (side(Arm::Left), side(Arm::Right));
    let reachable = [&left, &right].iter().all(|h| {
        let (lo, hi) = match h.arm {
            Arm::Left => (&g.left_reach_min_m, &g.left_reach_max_m),
            Arm::Right => (&g.right_reach_min_m, &g.right_reach_max_m),
        };
        [h.grasp_pose, h.approach_pose, h.retreat_pose]
            .iter()
            .all(|p| in_box(&p.translation.vector, lo, hi))
    });
    if !reachable {
        return Err(Rejection::Unreachable);
    }
    let collides = [&left, &right].iter().any(|h| {
        let path = [
            Point3::from(h.approach_pose.translation.vector),
            Point3::from(h.grasp_pose.translation.vector),
            Point3::from(h.retreat_pose.translation.vector),
        ];
        hand.first_path_collision(&h.grasp_pose.rotation, &path, regions)
            .is_some()
    });
    if collides {
        return Err(Rejection::Colliding);
    }
    Ok(BimanualGrasp {
        centre_m: centre,
        axis: Unit::new_normalize(u),
        width_m,
        left,
        right,
    })
}
