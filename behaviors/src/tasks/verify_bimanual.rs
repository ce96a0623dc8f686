//! `VerifyBimanual`: both hands grasp the candidate and classify it
//! together (paper 003, III-B c).

use handsight_planning::{
    bounding_box, synthesize_bimanual_grasp, CollisionRegion, GraspSynthesis,
};
use handsight_robot::PerHand;

use handsight_planning::{estimate_object_centre, PushConfig};
use nalgebra::Point3;

use crate::mission::{
    on_hand, BimanualKind, BimanualTask, ContactState, GraspStart, MissionHandle, MissionWorld,
};
use crate::skills::{SkillStatus, VerificationSqueeze};
use crate::tree::leaves::StatefulAction;
use crate::tree::{NodeError, NodeStatus, PortSpec, TickCtx};

use super::task_context::{contact_port, need, read_contact};

/// Contact points the grasp is planned from: the last push's final ones.
pub const GRASP_CLOUD_POINTS: usize = 300;

/// The contact as it lies now: the side the last push felt
/// ([`ContactState::last_side`]: its own contact points, as the object
/// stood at its end), mirrored through the centre estimated from them
/// along the touching skin's normal (one hand saw one side; the object is
/// taken as point-symmetric), so that the grasp's centre and axis come
/// out right. Right after a singulating push, the cloud the push was
/// planned from, moved with it ([`ContactState::singulated_cloud`]: the
/// hand pushing it feels its face, and its flank cells see the neighbours
/// beside it, which took a can's felt side 5 cm their way). Once a
/// verification squeeze has touched it since that push
/// (both hands, both sides), its newest points as they are, the rule of
/// [`ContactState::centre_estimate_m`] (mirrored, they put the grasp an
/// assumed radius, 4 cm, off along the last push).
pub(super) fn grasp_cloud(c: &ContactState, push: &PushConfig) -> Vec<Point3<f64>> {
    if let Some((cloud, at)) = &c.singulated_cloud {
        if *at == c.point_additions {
            return cloud.clone();
        }
    }
    let k = c.points_m.len().min(GRASP_CLOUD_POINTS);
    let newest = &c.points_m[c.points_m.len() - k..];
    if c.squeezed_since_last_push() {
        return newest.to_vec();
    }
    let Some(side) = c.last_side(GRASP_CLOUD_POINTS) else {
        return newest.to_vec();
    };
    let recent = side.points_m;
    let Ok(centre) = estimate_object_centre(recent, &-side.into, push) else {
        return recent.to_vec();
    };
    let mut cloud = recent.to_vec();
    cloud.extend(
        recent
            .iter()
            .map(|p| Point3::new(2.0 * centre.x - p.x, 2.0 * centre.y - p.y, p.z)),
    );
    cloud
}

fn cloud_centre(cloud: &[Point3<f64>]) -> [f64; 3] {
    let n = cloud.len().max(1) as f64;
    let c = cloud
        .iter()
        .fold(nalgebra::Vector3::zeros(), |a, p| a + p.coords)
        / n;
    [c.x, c.y, c.z]
}

/// What a hand touched on its way as an obstacle: the box of the pressed
/// cells' positions (`points_m`, not empty) grown by `margin_m` in the
/// table plane and upward, from the table.
fn touched_region(points_m: &[Point3<f64>], table_z_m: f64, margin_m: f64) -> CollisionRegion {
    let [lo, hi] = bounding_box(points_m);
    CollisionRegion {
        min_m: Point3::new(lo.x - margin_m, lo.y - margin_m, table_z_m),
        max_m: Point3::new(
            hi.x + margin_m,
            hi.y + margin_m,
            hi.z.max(table_z_m) + margin_m,
        ),
        object: None,
    }
}

/// What contact `id`'s grasp keeps clear of: the map's marked objects,
/// grown by `grasp.obstacle_margin_m` (0: the guarded approach re-plans on
/// a touch, so it need not keep the sweeps' margin), less those of the
/// candidate itself ([`MissionWorld::obstacles_to`]); and what hands
/// touched on their way to its earlier grasps.
pub(super) fn grasp_obstacles(w: &MissionWorld, c: &ContactState) -> Vec<CollisionRegion> {
    let centre = w.contact_centre_m(c.id);
    let margin = w.spec.planning.grasp.obstacle_margin_m;
    let mut regions = w.obstacles_to(c.id, centre.as_ref(), margin);
    regions.extend(c.approach_obstacles.iter().copied());
    regions
}

/// Plans contact `id`'s grasp from the hands' poses now and starts the
/// squeeze (RUNNING), or notes why there is no feasible grasp (FAILURE;
/// [`ContactState::grasp_infeasible`]). Obstacles: [`grasp_obstacles`].
fn start_squeeze(w: &mut MissionWorld, id: u32, replans: u32) -> Result<NodeStatus, NodeError> {
    let c = w
        .contact(id)
        .ok_or_else(|| NodeError::new(format!("VerifyBimanual: no contact {id}")))?;
    let regions = grasp_obstacles(w, c);
    let cloud = grasp_cloud(c, &w.spec.planning.push);
    let synthesis = synthesize_bimanual_grasp(&cloud, &regions, w.table_z_m(), &w.spec.planning)
        .map_err(|e| NodeError::new(format!("VerifyBimanual: {e}")))?;
    let planning = &w.spec.planning;
    let palm_offset = planning.hand.half_extents_m[0];
    let min_touch = palm_offset + planning.push.assumed_object_radius_m;
    let grasp = match synthesis {
        GraspSynthesis::Feasible(grasp) => {
            let centre = grasp.centre_m;
            if let Some(c) = w.contact_mut(id) {
                c.grasp_centres_m.push(centre);
                c.grasp_infeasible = false;
            }
            w.grasps_started.push(GraspStart {
                contact_id: id,
                centre_m: [centre.x, centre.y, centre.z],
            });
            grasp
        }
        GraspSynthesis::Infeasible(why) => {
            let centre = cloud_centre(&cloud);
            let near: Vec<_> = regions
                .iter()
                .map(|r| {
                    let m = nalgebra::center(&r.min_m, &r.max_m);
                    let size = r.max_m - r.min_m;
                    format!(
                        "[{:.2}, {:.2}] {:.2}x{:.2}x{:.2}",
                        m.x, m.y, size.x, size.y, size.z
                    )
                })
                .collect();
            w.note(format!(
                "verification of contact {id}: no feasible grasp around {centre:?} ({why:?}); obstacles (centre, size): {}",
                near.join(", ")
            ));
            if let Some(c) = w.contact_mut(id) {
                c.grasp_infeasible = true;
            }
            return Ok(NodeStatus::Failure);
        }
    };
    let start = PerHand::new(
        w.observation.hands.left.pose,
        w.observation.hands.right.pose,
    );
    let squeeze = VerificationSqueeze::from_grasp(
        &grasp,
        min_touch,
        palm_offset,
        w.transit_z_m(),
        start,
        &w.spec.control.grasp_closing,
        &w.spec.runtime.skills,
    )
    .map_err(|e| NodeError::new(format!("VerifyBimanual: {e}")))?;
    w.bimanual = Some(BimanualTask {
        contact: id,
        kind: BimanualKind::Squeeze(Box::new(squeeze)),
        outcome: None,
        replans,
    });
    Ok(NodeStatus::Running)
}

/// Notes the squeeze's re-centrings (it has ended) and counts each as a
/// grasp started at the centre it moved to.
fn note_recentres(w: &mut MissionWorld, id: u32) {
    let recentres = match &w.bimanual {
        Some(BimanualTask {
            kind: BimanualKind::Squeeze(s),
            ..
        }) => s.recentres().to_vec(),
        _ => return,
    };
    for r in recentres {
        if let Some(hand) = r.blocked_by {
            w.note(format!(
                "verification of contact {id}: the palms felt it {:.3} m (left) and {:.3} m (right) across from their middles; re-centring by [{:.3}, {:.3}] stopped: the {} hand touched something on its way: closed again where it was",
                r.palm_offsets_m[0], r.palm_offsets_m[1], r.shift_m.x, r.shift_m.y, hand.name()
            ));
            continue;
        }
        let planned = w
            .contact(id)
            .and_then(|c| c.grasp_centres_m.last().copied());
        w.note(format!(
            "verification of contact {id}: the palms felt it {:.3} m (left) and {:.3} m (right) across from their middles: re-centred the grasp by [{:.3}, {:.3}]",
            r.palm_offsets_m[0], r.palm_offsets_m[1], r.shift_m.x, r.shift_m.y
        ));
        if let Some(centre) = planned.map(|p| p + r.shift_m) {
            if let Some(c) = w.contact_mut(id) {
                c.grasp_centres_m.push(centre);
            }
            w.grasps_started.push(GraspStart {
                contact_id: id,
                centre_m: [centre.x, centre.y, centre.z],
            });
        }
    }
}

/// Synthesises an opposing two-hand grasp from the contact as it lies now
/// (its last 300 contact points, mirrored through the estimated centre;
/// its own marks, any mark centred within `same_object_radius_m` of it and
/// marks labelled `negative` are not obstacles; deterministic, narrowest
/// axis first), moves both hands to it,
/// closes in to the 0.3 N contact threshold, records both hands and has
/// the runtime classify the squeeze with both hands' tokens active.
///
/// A hand that touches something on its way, before its last move in (an
/// object no sweep marked beside the candidate), stops the squeeze; the
/// pressed cells' box, grown by the map's collision margin, becomes an
/// obstacle to this contact's grasps (`ContactState::approach_obstacles`)
/// and the grasp is planned again from where the hands stand, at most
/// `runtime.max_grasp_replans` times per verification. A touch on the
/// other hand is no obstacle: it ends the verification.
///
/// - SUCCESS: verification names the target (object and weight class;
///   under the `fused` evidence policy the squeeze's windows are fused with
///   the pushes', `ContactState::verified_belief`) with an object
///   confidence of at least `threshold` (`runtime.verification_threshold`,
///   0.8: an object is lifted only on confident evidence);
///   the squeeze first re-centres if its palms felt the object off their
///   middles ([`VerificationSqueeze::recentre`]; each re-centring is
///   noted and counted as a grasp started), and the hands keep squeezing
///   at the threshold force (grip held) for the grasp that follows.
/// - FAILURE: verification names something else, or the target below
///   `threshold` (the contact then stays undecided, `IsUndecided`), no
///   feasible grasp, or the squeeze failed (timeout, no contact, a touch on
///   the way past the re-plans, or the re-centring failed); the grip
///   is released to a stop: both hands hold still where they are.
/// - RUNNING: approaching, closing, recording or re-centring.
/// - halted: both hands stop where they are (grip neither tightened nor
///   opened).
///
/// Ports: `contact` (int), `threshold` (double, default
/// `{verification_threshold}`).
///
/// ```xml
/// <VerifyBimanual contact="{candidate}"/>
/// ```
pub struct VerifyBimanual {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![
        contact_port(),
        PortSpec::input::<f64>(
            "threshold",
            "object confidence verification needs to name the target, in [0, 1]",
        )
        .default_value("{verification_threshold}"),
    ]
}

impl StatefulAction for VerifyBimanual {
    fn on_start(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let id = read_contact(ctx)?;
        let mut w = need(&self.handle, "VerifyBimanual")?.lock();
        if w.contact(id).is_none() {
            return Err(NodeError::new(format!("VerifyBimanual: no contact {id}")));
        }
        w.identified = Some(id);
        if let Some(c) = w.contact_mut(id) {
            c.verification_attempts += 1;
        }
        start_squeeze(&mut w, id, 0)
    }

    fn on_running(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let id = read_contact(ctx)?;
        let threshold: f64 = ctx.input("threshold")?;
        let mut w = need(&self.handle, "VerifyBimanual")?.lock();
        let outcome = match &w.bimanual {
            Some(t) => t.outcome.clone(),
            None => return Err(NodeError::new("VerifyBimanual: the squeeze vanished")),
        };
        match outcome {
            None => Ok(NodeStatus::Running),
            Some(Err(_)) => {
                let touched = match w.bimanual.take() {
                    Some(BimanualTask {
                        kind: BimanualKind::Squeeze(s),
                        replans,
                        ..
                    }) => s.approach_touch().cloned().map(|t| (t, replans)),
                    _ => None,
                };
                match touched {
                    Some((touch, replans)) if replans < w.spec.runtime.max_grasp_replans => {
                        // The other hand (on its own way in) is no obstacle
                        // to re-plan around; the hands still touch each
                        // other, so the verification ends (FAILURE).
                        let other = &w.observation.hands[touch.hand.other()];
                        let half = w.spec.planning.hand.half_extents_m;
                        let margin = w.spec.runtime.other_hand_margin_m;
                        let points: Vec<_> = touch
                            .points_m
                            .iter()
                            .filter(|p| !on_hand(p, other, half, margin))
                            .copied()
                            .collect();
                        if points.is_empty() {
                            w.note(format!(
                                "verification of contact {id}: what the {} hand touched on its way was the other hand",
                                touch.hand.name()
                            ));
                            return Ok(NodeStatus::Failure);
                        }
                        let region =
                            touched_region(&points, w.table_z_m(), w.map.collision_margin_m());
                        w.note(format!(
                            "verification of contact {id}: re-planning the grasp around what the {} hand touched, [{:.3}, {:.3}] to [{:.3}, {:.3}] up to {:.3} m",
                            touch.hand.name(),
                            region.min_m.x,
                            region.min_m.y,
                            region.max_m.x,
                            region.max_m.y,
                            region.max_m.z
                        ));
                        if let Some(c) = w.contact_mut(id) {
                            c.approach_obstacles.push(region);
                        }
                        start_squeeze(&mut w, id, replans + 1)
                    }
                    _ => Ok(NodeStatus::Failure),
                }
            }
            Some(Ok(())) => {
                if !w.verification_names_target(id, threshold) {
                    w.bimanual = None;
                    return Ok(NodeStatus::Failure);
                }
                // Named the target: before the grasp, the squeeze
                // re-centres if its palms felt the object off their middles.
                let world = &mut *w;
                let status = match world.bimanual.as_mut() {
                    Some(BimanualTask {
                        kind: BimanualKind::Squeeze(s),
                        ..
                    }) => {
                        s.recentre(&world.observation);
                        s.status().clone()
                    }
                    _ => return Err(NodeError::new("VerifyBimanual: the squeeze vanished")),
                };
                match status {
                    SkillStatus::Running => Ok(NodeStatus::Running),
                    SkillStatus::Succeeded => {
                        note_recentres(&mut w, id);
                        Ok(NodeStatus::Success)
                    }
                    SkillStatus::Failed(why) => {
                        note_recentres(&mut w, id);
                        w.note(format!("verification of contact {id}: {why}"));
                        w.bimanual = None;
                        Ok(NodeStatus::Failure)
                    }
                }
            }
        }
    }

    fn on_halted(&mut self, _ctx: &mut TickCtx<'_>) {
        if let Some(h) = &self.handle {
            h.lock().bimanual = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_touched_region_boxes_the_pressed_cells_from_the_table_grown_by_the_margin() {
        let points = [Point3::new(0.30, 0.10, 0.07), Point3::new(0.34, 0.12, 0.09)];
        let r = touched_region(&points, 0.01, 0.02);
        let near = |a: &Point3<f64>, b: [f64; 3]| (a - Point3::from(b)).norm() < 1e-12;
        assert!(near(&r.min_m, [0.28, 0.08, 0.01]), "{:?}", r.min_m);
        assert!(near(&r.max_m, [0.36, 0.14, 0.11]), "{:?}", r.max_m);
        assert_eq!(r.object, None);
        // A touch below the table (noise) still gives a region above it.
        let r = touched_region(&[Point3::new(0.3, 0.1, -0.01)], 0.0, 0.02);
        assert!(r.max_m.z >= r.min_m.z && (r.max_m.z - 0.02).abs() < 1e-12);
    }
}
