//! `ExploreLane`: one arm sweeps its zig-zag lanes until it meets an object.

use nalgebra::{Isometry3, Point3, Translation3};

use crate::mission::{arm_of, ArmSlot, MissionHandle, MissionWorld};
use crate::skills::PathFollower;
use crate::tree::leaves::StatefulAction;
use crate::tree::{NodeError, NodeStatus, PortSpec, TickCtx};

use super::task_context::{hand_port, need, read_hand};

/// Starts the lane sweep of `hand` (re-planned from where the hand is,
/// over the map's current collision regions, so it lifts over every
/// marked non-target; from straight above the hand, at the transit height,
/// when no way on starts where it is) and polls it.
///
/// - SUCCESS: the hand met an object not yet marked; `contact` is the new
///   contact's id. The hand is stopped.
/// - RUNNING: sweeping; also once this arm's lanes are done (the hand is
///   parked, holding still: `WatchSearch` ends the search when both are).
/// - FAILURE: never.
/// - halted: the hand stops (zero twist) where it is.
///
/// Ports: `hand` (string: left | right), `contact` (output, int).
///
/// ```xml
/// <ExploreLane hand="left" contact="{contact}"/>
/// ```
pub struct ExploreLane {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![
        hand_port(),
        PortSpec::output::<i64>("contact", "the id of the contact met"),
    ]
}

impl StatefulAction for ExploreLane {
    fn on_start(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let hand = read_hand(ctx)?;
        let mut w = need(&self.handle, "ExploreLane")?.lock();
        let here = w.hand_point(hand);
        let pose = w.observation.hands[hand].pose;
        let lifted = Point3::new(
            here.x,
            here.y,
            w.table_z_m() + w.spec.runtime.skills.transit_height_m,
        );
        let speed = w.spec.runtime.skills.transit_speed_m_per_s;
        let MissionWorld { search, map, .. } = &mut *w;
        let arm = search.arm_mut(arm_of(hand));
        let mut lift_first = None;
        let mut stopped = None;
        if !arm.status(map).is_finished() && arm.replan_with_map(&here, map).is_err() {
            // Stuck in a marked region's margin (e.g. beside the object just
            // pushed or squeezed): rise straight up first.
            match arm.replan_with_map(&lifted, map) {
                Ok(()) => {
                    let up =
                        Isometry3::from_parts(Translation3::from(lifted.coords), pose.orientation);
                    lift_first = Some(PathFollower::new(vec![up], speed));
                }
                Err(e) => {
                    // No way on: this arm's search ends where it is.
                    arm.stop();
                    stopped = Some(e);
                }
            }
        }
        if let Some(e) = stopped {
            w.note(format!(
                "{} arm search stopped: no way on from {here:?}: {e}",
                hand.name()
            ));
        }
        w.encounters[hand] = None;
        // Exploring again ends any two-hand task (a rejected candidate's
        // squeeze): both hands are the arms' again.
        w.bimanual = None;
        w.arms[hand] = ArmSlot::Sweep { lift_first };
        Ok(NodeStatus::Running)
    }

    fn on_running(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let hand = read_hand(ctx)?;
        let mut w = need(&self.handle, "ExploreLane")?.lock();
        match w.encounters[hand].take() {
            Some(id) => {
                w.arms[hand] = ArmSlot::Idle;
                drop(w);
                ctx.set_output("contact", id as i64)?;
                Ok(NodeStatus::Success)
            }
            None => Ok(NodeStatus::Running),
        }
    }

    fn on_halted(&mut self, ctx: &mut TickCtx<'_>) {
        if let (Ok(hand), Some(h)) = (read_hand(ctx), &self.handle) {
            h.lock().arms[hand] = ArmSlot::Idle;
        }
    }
}
