//! `PushClassify`: the first push at a contact, classified.

use handsight_planning::{
    estimate_object_centre, plan_push, pushes_further_out, HandShape, RepushOutcome, RepushPlanner,
};

use crate::mission::{arm_of, inside_workspace, ArmSlot, ArmTask, ArmTaskKind, MissionHandle};
use crate::skills::PushSkill;
use crate::tree::leaves::StatefulAction;
use crate::tree::{NodeError, NodeStatus, PortSpec, TickCtx};

use super::arm_task_poll::{halt_arm_task, poll_arm_task};
use super::repush::{going_round_limits, reposition_to};
use super::task_context::{contact_port, hand_port, need, read_contact, read_hand};

/// How far inside the workspace box a push must end, m.
pub const WORKSPACE_MARGIN_M: f64 = 0.03;

/// Plans the push of eq. 3 from the contact points met (about 5 cm along
/// `-n`, in the table plane), starts the push skill on `hand` and, once it
/// has ended, has the runtime classify its windows (T = 100, S = 40,
/// majority vote) with only that hand's tokens active.
///
/// A push from where the hand met the object that would move the object's
/// centre off the map (less `assumed_object_radius_m`: it could not be
/// grasped there), or further off if it already stands past that edge, or
/// end the hand within 3 cm of the workspace box's edge
/// is not made; the hand goes round to the nearest side that keeps both
/// in (as the `Repush` node does; it counts as the first push) and
/// pushes from there. The re-pushes keep the object on the map too.
///
/// - SUCCESS: the push was classified; the contact's belief is updated.
/// - FAILURE: no push direction (eq. 3 degenerate and no approach
///   direction), no side keeps the object and the hand in, the push or
///   the way round timed out, or the push was too short for one window.
/// - RUNNING: going round, or pushing.
/// - halted: the hand stops (zero twist) where it is.
///
/// Ports: `hand` (string: left | right), `contact` (int).
///
/// ```xml
/// <PushClassify hand="left" contact="{contact}"/>
/// ```
pub struct PushClassify {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![hand_port(), contact_port()]
}

/// Where a pushed object's centre may go: the map's table-plane box, less
/// `inset_m` on every side (the object's assumed radius: it stays on the
/// searched table).
pub(super) fn object_area_xy_m(map_xy_m: [[f64; 2]; 2], inset_m: f64) -> [[f64; 2]; 2] {
    let [lo, hi] = map_xy_m;
    [
        [lo[0] + inset_m, lo[1] + inset_m],
        [hi[0] - inset_m, hi[1] - inset_m],
    ]
}

impl StatefulAction for PushClassify {
    fn on_start(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let hand = read_hand(ctx)?;
        let id = read_contact(ctx)?;
        let mut w = need(&self.handle, "PushClassify")?.lock();
        let here = w.hand_point(hand);
        let rotation = w.search.arm_mut(arm_of(hand)).hand_rotation();
        let planning = w.spec.planning.clone();
        let control = w.spec.control.push.clone();
        let skills = w.spec.runtime.skills.clone();
        let limits = w.spec.limits.clone();
        let Some(c) = w.contact_mut(id) else {
            return Err(NodeError::new(format!("PushClassify: no contact {id}")));
        };
        // Eq. 3 from the points of the latest encounter (for an object met
        // again, the side met now, not the sides pushed before).
        let recent = if c.encounter_m.is_empty() {
            let k = c.points_m.len().min(200);
            c.points_m[c.points_m.len() - k..].to_vec()
        } else {
            c.encounter_m.clone()
        };
        let Ok(plan) = plan_push(
            &here,
            &recent,
            c.approach_direction.as_ref(),
            &planning.push,
        ) else {
            return Ok(NodeStatus::Failure);
        };
        let object_area =
            object_area_xy_m(w.map_bounds_xy_m(), planning.push.assumed_object_radius_m);
        let Ok(planner) = RepushPlanner::new(
            &plan,
            HandShape::from_config(&planning.hand),
            rotation,
            &planning.push,
        ) else {
            return Ok(NodeStatus::Failure);
        };
        let mut planner = planner.with_object_area(object_area);
        // The object is taken to travel with the hand.
        let centre = estimate_object_centre(&recent, &plan.normal, &planning.push).ok();
        let object_after = centre.map(|c| c + (plan.end_m - plan.start_m));
        let hand_inside = inside_workspace(&plan.end_m, &limits, WORKSPACE_MARGIN_M);
        let object_inside = match (centre, object_after) {
            (Some(c), Some(after)) => !pushes_further_out(&c, &after, object_area),
            _ => true,
        };
        if hand_inside && object_inside {
            let Some(c) = w.contact_mut(id) else {
                return Err(NodeError::new(format!("PushClassify: no contact {id}")));
            };
            c.repush = Some(planner);
            c.first_push = Some(plan);
            let push = PushSkill::new(hand, plan.direction().into_inner(), &control, &skills)
                .map_err(|e| NodeError::new(format!("PushClassify: {e}")))?;
            w.arms[hand] = ArmSlot::Task(ArmTask {
                contact: id,
                kind: ArmTaskKind::Push(Box::new(push)),
                outcome: None,
            });
            return Ok(NodeStatus::Running);
        }
        // Pushed from here the object would leave the map (it could not be
        // grasped, nor searched for again), or the hand would leave the
        // workspace box (the safety layer would abort): go round to a side
        // that keeps both in, as a re-push does.
        let end = plan.end_m;
        let why = if hand_inside {
            "would push the object off the searched map"
        } else {
            "would end outside the workspace box"
        };
        let other = match centre {
            Some(centre) => {
                let (area, regions) = going_round_limits(&w, hand, id, &centre);
                planner.first_from_another_side(&here, &centre, &regions, Some(area))
            }
            None => Ok(RepushOutcome::NoFreeSide(Default::default())),
        };
        let Ok(RepushOutcome::Planned(side)) = other else {
            w.note(format!(
                "push of contact {id} not made: from {:?} it {why}, and no other side is clear",
                [here.x, here.y, here.z]
            ));
            return Ok(NodeStatus::Failure);
        };
        w.note(format!(
            "push of contact {id}: from {:?} (ending at {:?}) it {why}; pushing from the side at \
             {:.0} deg instead",
            [here.x, here.y, here.z],
            [end.x, end.y, end.z],
            side.side_rad.to_degrees()
        ));
        let pose = w.observation.hands[hand].pose;
        let kind = reposition_to(&side, &pose, pose.orientation, &skills);
        let Some(c) = w.contact_mut(id) else {
            return Err(NodeError::new(format!("PushClassify: no contact {id}")));
        };
        c.repush = Some(planner);
        c.first_push = Some(side.push);
        w.arms[hand] = ArmSlot::Task(ArmTask {
            contact: id,
            kind,
            outcome: None,
        });
        Ok(NodeStatus::Running)
    }

    fn on_running(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        poll_arm_task(need(&self.handle, "PushClassify")?, read_hand(ctx)?)
    }

    fn on_halted(&mut self, ctx: &mut TickCtx<'_>) {
        halt_arm_task(&self.handle, read_hand(ctx));
    }
}
