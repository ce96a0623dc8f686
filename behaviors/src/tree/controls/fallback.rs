//! `Fallback`: ticks its children in order until one succeeds.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// Tries the children in order, remembering where it is while a child runs.
///
/// - child FAILURE: go on to the next child; after the last, FAILURE;
/// - child SUCCESS: reset every child and return SUCCESS;
/// - child RUNNING: return RUNNING (earlier children are not ticked again);
/// - child SKIPPED: go on; SKIPPED when every child was skipped.
///
/// ```xml
/// <Fallback>
///   <OpenDoor/>
///   <BreakDoor/>
/// </Fallback>
/// ```
#[derive(Debug, Default)]
pub struct Fallback {
    current: usize,
    skipped: usize,
}

impl Behavior for Fallback {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let n = ctx.child_count();
        if !ctx.status().is_active() {
            self.skipped = 0;
        }
        ctx.set_running();
        while self.current < n {
            match ctx.tick_child(self.current)? {
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Success => {
                    ctx.reset_children()?;
                    self.current = 0;
                    return Ok(NodeStatus::Success);
                }
                NodeStatus::Failure => self.current += 1,
                NodeStatus::Skipped => {
                    self.current += 1;
                    self.skipped += 1;
                }
                NodeStatus::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        let all_skipped = self.skipped == n;
        if self.current == n {
            ctx.reset_children()?;
            self.current = 0;
            self.skipped = 0;
        }
        Ok(if all_skipped {
            NodeStatus::Skipped
        } else {
            NodeStatus::Failure
        })
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.current = 0;
        self.skipped = 0;
    }
}
