//! The shared logic of `RetryUntilSuccessful` and `Repeat`: tick the
//! child again while it gives one status, up to a number of times.

use crate::tree::node::{Behavior, NodeError, Param, TickCtx};
use crate::tree::status::NodeStatus;

/// `RetryUntilSuccessful` when `RETRY` is true (loops on FAILURE),
/// `Repeat` when false (loops on SUCCESS). See the type aliases for the
/// node docs.
#[derive(Debug)]
pub struct Looping<const RETRY: bool> {
    limit: Param<i64>,
    count: i64,
    all_skipped: bool,
}

impl<const RETRY: bool> Looping<RETRY> {
    /// The port holding the number of loops.
    pub const PORT: &'static str = if RETRY { "num_attempts" } else { "num_cycles" };

    /// A loop reading its limit from [`Self::PORT`] (-1: forever).
    pub fn new(limit: Param<i64>) -> Self {
        Self {
            limit,
            count: 0,
            all_skipped: true,
        }
    }

    /// The child status that loops, and the one that ends the node at once.
    const fn roles() -> (NodeStatus, NodeStatus) {
        if RETRY {
            (NodeStatus::Failure, NodeStatus::Success)
        } else {
            (NodeStatus::Success, NodeStatus::Failure)
        }
    }
}

impl<const RETRY: bool> Behavior for Looping<RETRY> {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let (again, decisive) = Self::roles();
        let max = ctx.param(&self.limit, Self::PORT)?;
        let mut do_loop = self.count < max || max == -1;
        if ctx.status() == NodeStatus::Idle {
            self.all_skipped = true;
        }
        ctx.set_running();
        while do_loop {
            let previous = ctx.child_status(0);
            let status = ctx.tick_child(0)?;
            self.all_skipped &= status == NodeStatus::Skipped;
            match status {
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Skipped => {
                    // Skip too, and keep the count (BT.CPP: "Don't reset the counter").
                    ctx.reset_children()?;
                    return Ok(NodeStatus::Skipped);
                }
                NodeStatus::Idle => return Err(NodeError::new("a child returned IDLE")),
                s if s == decisive => {
                    self.count = 0;
                    ctx.reset_children()?;
                    return Ok(decisive);
                }
                _ => {
                    self.count += 1;
                    do_loop = self.count < max || max == -1;
                    ctx.reset_children()?;
                    // A child that finished on its first tick: yield with a
                    // wake-up so the tree stays responsive (BT.CPP does this).
                    if previous == NodeStatus::Idle && do_loop {
                        ctx.emit_wake_up();
                        return Ok(NodeStatus::Running);
                    }
                }
            }
        }
        self.count = 0;
        Ok(if self.all_skipped {
            NodeStatus::Skipped
        } else {
            again
        })
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.count = 0;
    }
}
