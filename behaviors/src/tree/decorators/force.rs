//! `ForceSuccess` and `ForceFailure`.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

fn force(ctx: &mut TickCtx<'_>, outcome: NodeStatus) -> Result<NodeStatus, NodeError> {
    ctx.set_running();
    let status = ctx.tick_child(0)?;
    if status.is_completed() {
        ctx.reset_children()?;
        return Ok(outcome);
    }
    Ok(status)
}

/// - child SUCCESS or FAILURE: SUCCESS;
/// - child RUNNING or SKIPPED: the same.
///
/// ```xml
/// <ForceSuccess>
///   <TryOptionalStep/>
/// </ForceSuccess>
/// ```
#[derive(Debug, Default)]
pub struct ForceSuccess;

impl Behavior for ForceSuccess {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        force(ctx, NodeStatus::Success)
    }
}

/// - child SUCCESS or FAILURE: FAILURE;
/// - child RUNNING or SKIPPED: the same.
///
/// ```xml
/// <ForceFailure>
///   <LogState/>
/// </ForceFailure>
/// ```
#[derive(Debug, Default)]
pub struct ForceFailure;

impl Behavior for ForceFailure {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        force(ctx, NodeStatus::Failure)
    }
}
