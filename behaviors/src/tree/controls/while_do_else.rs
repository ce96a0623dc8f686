//! `WhileDoElse`: a reactive if-then-else.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// Two or three children. The condition (first child) is ticked at every
/// tick; when its result changes, the branch that was running is halted.
///
/// - condition RUNNING: RUNNING;
/// - condition SUCCESS: halt the "else" branch, tick the second child;
/// - condition FAILURE: halt the "then" branch and tick the third child, or
///   return FAILURE when there are two children;
/// - a branch RUNNING: RUNNING; a branch done: reset all, return its status.
///
/// ```xml
/// <WhileDoElse>
///   <ObjectInHand/>
///   <CarryToBin/>
///   <SearchForObject/>
/// </WhileDoElse>
/// ```
#[derive(Debug, Default)]
pub struct WhileDoElse;

impl Behavior for WhileDoElse {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let n = ctx.child_count();
        ctx.set_running();
        let status = match ctx.tick_child(0)? {
            NodeStatus::Running => return Ok(NodeStatus::Running),
            NodeStatus::Success => {
                if n == 3 {
                    ctx.halt_child(2)?;
                }
                ctx.tick_child(1)?
            }
            NodeStatus::Failure if n == 3 => {
                ctx.halt_child(1)?;
                ctx.tick_child(2)?
            }
            NodeStatus::Failure => NodeStatus::Failure,
            other => {
                return Err(NodeError::new(format!(
                    "the condition of a WhileDoElse returned {other}"
                )))
            }
        };
        if status == NodeStatus::Running {
            return Ok(NodeStatus::Running);
        }
        ctx.reset_children()?;
        Ok(status)
    }
}
