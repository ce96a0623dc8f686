//! `Timeout`: halts a child that runs for too long.

use std::time::Duration;

use crate::tree::node::{Behavior, NodeError, Param, TickCtx};
use crate::tree::status::NodeStatus;

/// Ticks the child; if it is still RUNNING when `msec` milliseconds of tree
/// time have passed since it started, the child is halted and the node
/// returns FAILURE on that tick. 0 means no limit.
///
/// - child SUCCESS / FAILURE before the deadline: the same;
/// - child RUNNING: RUNNING, until the deadline: FAILURE;
/// - child SKIPPED: SKIPPED.
///
/// Ports: `msec` (unsigned, milliseconds).
///
/// ```xml
/// <Timeout msec="5000">
///   <GraspObject/>
/// </Timeout>
/// ```
#[derive(Debug)]
pub struct Timeout {
    msec: Param<u64>,
    deadline: Option<Duration>,
    started: bool,
}

impl Timeout {
    /// A timeout reading its limit from `msec`.
    pub fn new(msec: Param<u64>) -> Self {
        Self {
            msec,
            deadline: None,
            started: false,
        }
    }
}

impl Behavior for Timeout {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        if !self.started {
            let msec = ctx.param(&self.msec, "msec")?;
            self.started = true;
            ctx.set_running();
            self.deadline = (msec > 0).then(|| ctx.now() + Duration::from_millis(msec));
        }
        if let Some(deadline) = self.deadline {
            if ctx.now() >= deadline && ctx.child_status(0) == NodeStatus::Running {
                ctx.halt_child(0)?;
                self.started = false;
                return Ok(NodeStatus::Failure);
            }
        }
        let status = ctx.tick_child(0)?;
        if status.is_completed() {
            self.started = false;
            ctx.reset_children()?;
        }
        Ok(status)
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.started = false;
        self.deadline = None;
    }
}
