//! `IfThenElse`: the first child decides which of the others runs.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// Two or three children: the condition, the "then" branch and an optional
/// "else" branch. The condition is ticked only until it finishes; the
/// chosen branch then runs to completion without the condition being
/// re-checked (use `WhileDoElse` for that).
///
/// - condition RUNNING: RUNNING;
/// - condition SUCCESS: tick the second child, return what it returns;
/// - condition FAILURE: tick the third child, or return FAILURE with two;
/// - a branch RUNNING: RUNNING; a branch done: reset all, return its status.
///
/// ```xml
/// <IfThenElse>
///   <IsGraspStable/>
///   <Lift/>
///   <Regrasp/>
/// </IfThenElse>
/// ```
#[derive(Debug, Default)]
pub struct IfThenElse {
    child: usize,
}

impl Behavior for IfThenElse {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let n = ctx.child_count();
        ctx.set_running();
        if self.child == 0 {
            match ctx.tick_child(0)? {
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Success => self.child = 1,
                NodeStatus::Failure if n == 3 => self.child = 2,
                NodeStatus::Failure => return Ok(NodeStatus::Failure),
                other => {
                    return Err(NodeError::new(format!(
                        "the condition of an IfThenElse returned {other}"
                    )))
                }
            }
        }
        match ctx.tick_child(self.child)? {
            NodeStatus::Running => Ok(NodeStatus::Running),
            status => {
                ctx.reset_children()?;
                self.child = 0;
                Ok(status)
            }
        }
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.child = 0;
    }
}
