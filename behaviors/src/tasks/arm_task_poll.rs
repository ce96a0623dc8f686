//! Polling and halting a single-arm task (push, re-push): shared by the
//! nodes that start one.

use handsight_robot::Hand;

use crate::mission::{ArmSlot, MissionHandle};
use crate::tree::{NodeError, NodeStatus};

/// SUCCESS once the task at `hand` is classified, FAILURE when it failed
/// (the slot is then cleared and the hand stops), else RUNNING.
pub fn poll_arm_task(handle: &MissionHandle, hand: Hand) -> Result<NodeStatus, NodeError> {
    let mut w = handle.lock();
    let ArmSlot::Task(task) = &w.arms[hand] else {
        return Err(NodeError::new(format!(
            "the {} arm's task vanished while its node was running",
            hand.name()
        )));
    };
    let status = match &task.outcome {
        None => return Ok(NodeStatus::Running),
        Some(Ok(())) => NodeStatus::Success,
        Some(Err(_)) => NodeStatus::Failure,
    };
    w.arms[hand] = ArmSlot::Idle;
    Ok(status)
}

/// Drops the task at `hand`: the hand stops (zero twist).
pub fn halt_arm_task(handle: &Option<MissionHandle>, hand: Result<Hand, NodeError>) {
    if let (Some(h), Ok(hand)) = (handle, hand) {
        h.lock().arms[hand] = ArmSlot::Idle;
    }
}
