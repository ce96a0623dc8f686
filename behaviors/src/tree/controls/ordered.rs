//! The shared logic of `Sequence` and `Fallback`: tick the children in
//! order, remembering where it is while a child runs, until one child gives
//! the status that ends the node.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// `Sequence` when `FALLBACK` is false (FAILURE ends it), `Fallback` when
/// true (SUCCESS ends it). See the two type aliases for the node docs.
#[derive(Debug, Default)]
pub struct Ordered<const FALLBACK: bool> {
    current: usize,
    skipped: usize,
}

impl<const FALLBACK: bool> Ordered<FALLBACK> {
    /// The child status that ends the node at once, and the one that moves
    /// on to the next child.
    const fn roles() -> (NodeStatus, NodeStatus) {
        if FALLBACK {
            (NodeStatus::Success, NodeStatus::Failure)
        } else {
            (NodeStatus::Failure, NodeStatus::Success)
        }
    }
}

impl<const FALLBACK: bool> Behavior for Ordered<FALLBACK> {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let (decisive, go_on) = Self::roles();
        let n = ctx.child_count();
        if !ctx.status().is_active() {
            self.skipped = 0;
        }
        ctx.set_running();
        while self.current < n {
            match ctx.tick_child(self.current)? {
                NodeStatus::Running => return Ok(NodeStatus::Running),
                NodeStatus::Skipped => {
                    self.current += 1;
                    self.skipped += 1;
                }
                NodeStatus::Idle => return Err(NodeError::new("a child returned IDLE")),
                status if status == decisive => {
                    ctx.reset_children()?;
                    self.current = 0;
                    return Ok(decisive);
                }
                _ => self.current += 1,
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
            go_on
        })
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.current = 0;
        self.skipped = 0;
    }
}
