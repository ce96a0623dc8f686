//! `RunOnce`: runs the child to completion once, then skips it.

use crate::tree::node::{Behavior, NodeError, Param, TickCtx};
use crate::tree::status::NodeStatus;

/// The first time, ticks the child until it finishes and returns what it
/// returns. Afterwards: SKIPPED when `then_skip` is true (the default), else
/// the child's first result again, without ticking it.
///
/// Ports: `then_skip` (bool, default true).
///
/// ```xml
/// <RunOnce then_skip="true">
///   <CalibrateSkin/>
/// </RunOnce>
/// ```
#[derive(Debug)]
pub struct RunOnce {
    then_skip: Param<bool>,
    returned: Option<NodeStatus>,
}

impl RunOnce {
    /// A run-once reading `then_skip`.
    pub fn new(then_skip: Param<bool>) -> Self {
        Self {
            then_skip,
            returned: None,
        }
    }
}

impl Behavior for RunOnce {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let skip = ctx.param(&self.then_skip, "then_skip")?;
        if let Some(returned) = self.returned {
            return Ok(if skip { NodeStatus::Skipped } else { returned });
        }
        ctx.set_running();
        let status = ctx.tick_child(0)?;
        if status.is_completed() {
            self.returned = Some(status);
            ctx.reset_children()?;
        }
        Ok(status)
    }
}
