//! `Delay`: waits before ticking the child for the first time.

use std::time::Duration;

use crate::tree::node::{Behavior, NodeError, Param, TickCtx};
use crate::tree::status::NodeStatus;

/// RUNNING for `delay_msec` milliseconds of tree time, then ticks the child
/// and returns what it returns; the delay starts again once the child
/// finishes or the node is halted.
///
/// Ports: `delay_msec` (unsigned, milliseconds).
///
/// ```xml
/// <Delay delay_msec="500">
///   <ReadSettledWeight/>
/// </Delay>
/// ```
#[derive(Debug)]
pub struct Delay {
    msec: Param<u64>,
    ready_at: Option<Duration>,
}

impl Delay {
    /// A delay reading its length from `delay_msec`.
    pub fn new(msec: Param<u64>) -> Self {
        Self {
            msec,
            ready_at: None,
        }
    }
}

impl Behavior for Delay {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let ready_at = match self.ready_at {
            Some(t) => t,
            None => {
                let msec = ctx.param(&self.msec, "delay_msec")?;
                ctx.set_running();
                let t = ctx.now() + Duration::from_millis(msec);
                self.ready_at = Some(t);
                t
            }
        };
        if ctx.now() < ready_at {
            return Ok(NodeStatus::Running);
        }
        let status = ctx.tick_child(0)?;
        if status.is_completed() {
            self.ready_at = None;
            ctx.reset_children()?;
        }
        Ok(status)
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.ready_at = None;
    }
}
