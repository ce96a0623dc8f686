//! `Repeat`: ticks a succeeding child again, N times.

use crate::tree::node::{Behavior, NodeError, Param, TickCtx};
use crate::tree::status::NodeStatus;

/// - child SUCCESS: run it again until it has succeeded `num_cycles` times
///   (-1: forever), then SUCCESS. After a child that succeeded on its first
///   tick, the node returns RUNNING and asks for an immediate re-tick, as
///   BT.CPP does;
/// - child FAILURE: FAILURE (the count resets);
/// - child RUNNING: RUNNING;
/// - child SKIPPED: SKIPPED (the count is kept).
///
/// Ports: `num_cycles` (int): repetitions, -1 forever.
///
/// ```xml
/// <Repeat num_cycles="3">
///   <SweepLane/>
/// </Repeat>
/// ```
#[derive(Debug)]
pub struct Repeat {
    num_cycles: Param<i64>,
    count: i64,
    all_skipped: bool,
}

impl Repeat {
    /// A repeat reading its count from `num_cycles`.
    pub fn new(num_cycles: Param<i64>) -> Self {
        Self {
            num_cycles,
            count: 0,
            all_skipped: true,
        }
    }
}

impl Behavior for Repeat {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let cycles = ctx.param(&self.num_cycles, "num_cycles")?;
        let mut do_loop = self.count < cycles || cycles == -1;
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
                    self.count += 1;
                    do_loop = self.count < cycles || cycles == -1;
                    ctx.reset_children()?;
                    if previous == NodeStatus::Idle && do_loop {
                        ctx.emit_wake_up();
                        return Ok(NodeStatus::Running);
                    }
                }
                NodeStatus::Failure => {
                    self.count = 0;
                    ctx.reset_children()?;
                    return Ok(NodeStatus::Failure);
                }
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Skipped => {
                    ctx.reset_children()?;
                    return Ok(NodeStatus::Skipped);
                }
                NodeStatus::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        self.count = 0;
        Ok(if self.all_skipped {
            NodeStatus::Skipped
        } else {
            NodeStatus::Success
        })
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.count = 0;
    }
}
