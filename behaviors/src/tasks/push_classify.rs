//! `PushClassify`: the first push at a contact, classified.

use handsight_planning::{plan_push, HandShape, RepushPlanner};

use crate::mission::{arm_of, inside_workspace, ArmSlot, ArmTask, ArmTaskKind, MissionHandle};

/// How far inside the workspace box a push must end, m.
pub const WORKSPACE_MARGIN_M: f64 = 0.03;
use crate::skills::PushSkill;
use crate::tree::leaves::StatefulAction;
use crate::tree::{NodeError, NodeStatus, PortSpec, TickCtx};

use super::arm_task_poll::{halt_arm_task, poll_arm_task};
use super::task_context::{contact_port, hand_port, need, read_contact, read_hand};

/// Plans the push of eq. 3 from the contact points met (about 5 cm along
/// `-n`, in the table plane), starts the push skill on `hand` and, once it
/// has ended, has the runtime classify its windows (T = 100, S = 40,
/// majority vote) with only that hand's tokens active.
///
/// - SUCCESS: the push was classified; the contact's belief is updated.
/// - FAILURE: no push direction (eq. 3 degenerate and no approach
///   direction), the push would end within 3 cm of the workspace box's
///   edge or past it, the push timed out, or it was too short for one
///   window.
/// - RUNNING: pushing.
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
        // A push whose hand would end outside the workspace box (an object
        // met at the table's edge, pushed off it) is not made: the safety
        // layer would abort the mission.
        if !inside_workspace(&plan.end_m, &limits, WORKSPACE_MARGIN_M) {
            let end = plan.end_m;
            w.note(format!(
                "push of contact {id} not made: it would end at {:?}, outside the workspace box",
                [end.x, end.y, end.z]
            ));
            return Ok(NodeStatus::Failure);
        }
        let Some(c) = w.contact_mut(id) else {
            return Err(NodeError::new(format!("PushClassify: no contact {id}")));
        };
        c.repush = RepushPlanner::new(
            &plan,
            HandShape::from_config(&planning.hand),
            rotation,
            &planning.push,
        )
        .ok();
        c.first_push = Some(plan);
        let push = PushSkill::new(hand, plan.direction().into_inner(), &control, &skills)
            .map_err(|e| NodeError::new(format!("PushClassify: {e}")))?;
        w.arms[hand] = ArmSlot::Task(ArmTask {
            contact: id,
            kind: ArmTaskKind::Push(Box::new(push)),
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
