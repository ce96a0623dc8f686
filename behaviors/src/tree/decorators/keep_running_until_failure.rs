//! `KeepRunningUntilFailure`: re-runs a succeeding child forever.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// - child SUCCESS: reset it and return RUNNING (it runs again next tick);
/// - child FAILURE: FAILURE;
/// - child RUNNING or SKIPPED: RUNNING.
///
/// ```xml
/// <KeepRunningUntilFailure>
///   <TrackContact/>
/// </KeepRunningUntilFailure>
/// ```
#[derive(Debug, Default)]
pub struct KeepRunningUntilFailure;

impl Behavior for KeepRunningUntilFailure {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        ctx.set_running();
        match ctx.tick_child(0)? {
            NodeStatus::Failure => {
                ctx.reset_children()?;
                Ok(NodeStatus::Failure)
            }
            NodeStatus::Success => {
                ctx.reset_children()?;
                Ok(NodeStatus::Running)
            }
            _ => Ok(NodeStatus::Running),
        }
    }
}
