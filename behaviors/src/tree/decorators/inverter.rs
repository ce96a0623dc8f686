//! `Inverter`: swaps SUCCESS and FAILURE.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// - child SUCCESS: FAILURE; child FAILURE: SUCCESS (the child is reset);
/// - child RUNNING or SKIPPED: the same.
///
/// ```xml
/// <Inverter>
///   <IsTargetFound/>
/// </Inverter>
/// ```
#[derive(Debug, Default)]
pub struct Inverter;

impl Behavior for Inverter {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        ctx.set_running();
        let status = ctx.tick_child(0)?;
        let inverted = match status {
            NodeStatus::Success => NodeStatus::Failure,
            NodeStatus::Failure => NodeStatus::Success,
            other => return Ok(other),
        };
        ctx.reset_children()?;
        Ok(inverted)
    }
}
