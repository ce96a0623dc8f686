//! `RetryUntilSuccessful`: ticks a failing child again, up to N attempts.

use crate::tree::node::{Behavior, NodeError, Param, TickCtx};
use crate::tree::status::NodeStatus;

/// - child SUCCESS: SUCCESS (the attempt count resets);
/// - child FAILURE: try again until `num_attempts` attempts have failed,
///   then FAILURE; -1 tries forever. After a child that failed on its first
///   tick, the node returns RUNNING and asks for an immediate re-tick (as
///   BT.CPP does with its wake-up signal), so the tree stays responsive and
///   one executor tick still runs every synchronous attempt;
/// - child RUNNING: RUNNING;
/// - child SKIPPED: SKIPPED (the count is kept).
///
/// Ports: `num_attempts` (int): attempts before giving up, -1 forever.
///
/// ```xml
/// <RetryUntilSuccessful num_attempts="3">
///   <PushAndClassify/>
/// </RetryUntilSuccessful>
/// ```
#[derive(Debug)]
pub struct RetryUntilSuccessful {
    num_attempts: Param<i64>,
    tries: i64,
    all_skipped: bool,
}

impl RetryUntilSuccessful {
    /// A retry reading its limit from `num_attempts`.
    pub fn new(num_attempts: Param<i64>) -> Self {
        Self {
            num_attempts,
            tries: 0,
            all_skipped: true,
        }
    }
}

impl Behavior for RetryUntilSuccessful {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let max = ctx.param(&self.num_attempts, "num_attempts")?;
        let mut do_loop = self.tries < max || max == -1;
        if ctx.status() == NodeStatus::Idle {
            self.all_skipped = true;
        }
        ctx.set_running();
        while do_loop {
            let previous = ctx.child_status(0);
            let status = ctx.tick_child(0)?;
            self.all_skipped &= status == NodeStatus::Skipped;
            match status {
                NodeStatus::Success => {
                    self.tries = 0;
                    ctx.reset_children()?;
                    return Ok(NodeStatus::Success);
                }
                NodeStatus::Failure => {
                    self.tries += 1;
                    do_loop = self.tries < max || max == -1;
                    ctx.reset_children()?;
                    if previous == NodeStatus::Idle && do_loop {
                        ctx.emit_wake_up();
                        return Ok(NodeStatus::Running);
                    }
                }
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Skipped => {
                    ctx.reset_children()?;
                    return Ok(NodeStatus::Skipped);
                }
                NodeStatus::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        self.tries = 0;
        Ok(if self.all_skipped {
            NodeStatus::Skipped
        } else {
            NodeStatus::Failure
        })
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.tries = 0;
    }
}
