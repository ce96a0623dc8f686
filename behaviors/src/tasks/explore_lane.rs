//! `ExploreLane`: one arm sweeps its zig-zag lanes until it meets an object.

use crate::mission::{ArmSlot, MissionHandle};
use crate::tree::leaves::StatefulAction;
use crate::tree::{NodeError, NodeStatus, PortSpec, TickCtx};

use super::task_context::{hand_port, need, read_hand};

/// Starts the lane sweep of `hand` (re-planned from where the hand is,
/// over the map's current collision regions, so it lifts over every
/// marked non-target; from straight above the hand, at the transit height,
/// when no way on starts where it is) and polls it.
///
/// - SUCCESS: the hand met an object not yet marked; `contact` is the new
///   contact's id, or the id of an undecided contact met again (its
///   object was recognised by its estimated centre). The hand is stopped.
///   An object already decided, met again, is marked where it now stands
///   and lifted over, without a push: the sweep goes on.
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
        w.encounters[hand] = None;
        // Exploring again ends any two-hand task (a rejected candidate's
        // squeeze): both hands are the arms' again.
        w.bimanual = None;
        w.resume_sweep(hand);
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
