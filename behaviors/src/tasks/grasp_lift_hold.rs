//! `GraspLiftHold`: grip with the allocated force, lift 10 cm, hold 2 s.

use crate::mission::{BimanualKind, BimanualTask, MissionHandle};
use crate::skills::{GraspLiftHold as GraspLiftHoldSkill, LoadWindow};
use crate::tree::leaves::StatefulAction;
use crate::tree::{NodeError, NodeStatus, PortSpec, TickCtx};

use super::task_context::{contact_port, need, read_contact};

/// Takes over from the verification squeeze (same closing directions and
/// skin tare): admittance grip at the allocated force per hand, then both
/// hands rise `lift_height_m` (10 cm) and hold `hold_s` (2 s).
///
/// - SUCCESS: held for the hold time with the object's weight on the wrists
///   (at least `skills.min_carried_load_n`); the grip is still held and the
///   hands still.
/// - FAILURE: no squeeze to take over, a hand lost contact (slip), the
///   lift timed out, or the wrists carry too little weight after the hold
///   (the hands came up without the object); both hands stop where they
///   are. Or the load is not what the target weighs: outside its catalogue
///   weight give or take `skills.target_load_tolerance_n` and
///   `skills.target_load_tolerance_share`, or, with no catalogue mass,
///   over its weight class's heaviest plus `skills.carried_load_tolerance_n`
///   ([`LoadWindow::for_target`]). The object is then set down again, grip
///   held, to 5 mm over where it was gripped, and both hands back off 3 cm
///   and stop. The contact is then decided, not the target
///   (`ContactState::weighed_out_n`: marked, never revisited).
///   The tree's `retrieved` comes only after this check.
/// - RUNNING: gripping, lifting or holding.
/// - halted: both hands stop where they are; the grip is held (the hands
///   do not move apart).
///
/// Ports: `contact` (int).
///
/// ```xml
/// <GraspLiftHold contact="{candidate}"/>
/// ```
pub struct GraspLiftHold {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![contact_port()]
}

impl StatefulAction for GraspLiftHold {
    fn on_start(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let id = read_contact(ctx)?;
        let mut w = need(&self.handle, "GraspLiftHold")?.lock();
        let Some(BimanualTask {
            kind: BimanualKind::Squeeze(squeeze),
            ..
        }) = &w.bimanual
        else {
            return Ok(NodeStatus::Failure);
        };
        let skill = GraspLiftHoldSkill::new(
            squeeze.directions(),
            w.grip_force_n,
            squeeze.tare(),
            &w.spec.control.grasp_closing,
            &w.spec.runtime.skills,
        )
        .map_err(|e| NodeError::new(format!("GraspLiftHold: {e}")))?;
        let free_z = squeeze.free_wrists_z_n();
        let window = LoadWindow::for_target(
            w.spec.target.weight,
            w.spec.target_mass_kg,
            w.spec.control.grasp_load.gravity_m_per_s2,
            &w.spec.runtime.skills,
        );
        let skill = match window {
            Some(window) => skill.with_expected_load(window, free_z),
            None => skill,
        };
        w.bimanual = Some(BimanualTask {
            contact: id,
            kind: BimanualKind::GraspLift(Box::new(skill)),
            outcome: None,
            replans: 0,
        });
        Ok(NodeStatus::Running)
    }

    fn on_running(&mut self, _ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let mut w = need(&self.handle, "GraspLiftHold")?.lock();
        match w.bimanual.as_ref().and_then(|t| t.outcome.clone()) {
            None => Ok(NodeStatus::Running),
            Some(Ok(())) => Ok(NodeStatus::Success),
            Some(Err(_)) => {
                w.bimanual = None;
                Ok(NodeStatus::Failure)
            }
        }
    }

    fn on_halted(&mut self, _ctx: &mut TickCtx<'_>) {
        if let Some(h) = &self.handle {
            h.lock().bimanual = None;
        }
    }
}
