//! `Sleep`: RUNNING until `msec` milliseconds of tree time have passed.

use std::time::Duration;

use super::kinds::StatefulAction;
use crate::tree::node::{NodeError, Param, TickCtx};
use crate::tree::status::NodeStatus;

/// Waits on the tree's clock (simulated or wall), then returns SUCCESS.
/// Returns SUCCESS at once when `msec` is 0. Halting it cancels the wait.
///
/// Ports: `msec` (input, unsigned, milliseconds).
///
/// ```xml
/// <Sleep msec="200"/>
/// ```
#[derive(Debug)]
pub struct Sleep {
    msec: Param<u64>,
    deadline: Option<Duration>,
}

impl Sleep {
    /// A sleep reading its duration from `msec`.
    pub fn new(msec: Param<u64>) -> Self {
        Self {
            msec,
            deadline: None,
        }
    }
}

impl StatefulAction for Sleep {
    fn on_start(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let msec = ctx.param(&self.msec, "msec")?;
        if msec == 0 {
            return Ok(NodeStatus::Success);
        }
        self.deadline = Some(ctx.now() + Duration::from_millis(msec));
        Ok(NodeStatus::Running)
    }

    fn on_running(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        match self.deadline {
            Some(d) if ctx.now() < d => Ok(NodeStatus::Running),
            _ => {
                self.deadline = None;
                Ok(NodeStatus::Success)
            }
        }
    }

    fn on_halted(&mut self, _ctx: &mut TickCtx<'_>) {
        self.deadline = None;
    }
}
