//! `SequenceWithMemory`: a sequence that does not start over after a failure.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// Like `Sequence`, but a failing child does not send it back to the start:
/// the next tick resumes at the child that failed. Halting keeps the
/// position too, as in BT.CPP.
///
/// - child SUCCESS: go on; after the last, reset and return SUCCESS;
/// - child FAILURE: halt the children from this one on, return FAILURE;
/// - child RUNNING: return RUNNING;
/// - child SKIPPED: go on; SKIPPED when every child was skipped.
///
/// ```xml
/// <SequenceWithMemory>
///   <GoTo goal="{a}"/>
///   <GoTo goal="{b}"/>
/// </SequenceWithMemory>
/// ```
#[derive(Debug, Default)]
pub struct SequenceWithMemory {
    current: usize,
    skipped: usize,
}

impl Behavior for SequenceWithMemory {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let n = ctx.child_count();
        if !ctx.status().is_active() {
            self.skipped = 0;
        }
        ctx.set_running();
        while self.current < n {
            match ctx.tick_child(self.current)? {
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Failure => {
                    ctx.halt_children_from(self.current)?;
                    return Ok(NodeStatus::Failure);
                }
                NodeStatus::Success => self.current += 1,
                NodeStatus::Skipped => {
                    self.current += 1;
                    self.skipped += 1;
                }
                NodeStatus::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        if self.current == n {
            ctx.reset_children()?;
            self.current = 0;
        }
        Ok(if self.skipped == n {
            NodeStatus::Skipped
        } else {
            NodeStatus::Success
        })
    }
}
