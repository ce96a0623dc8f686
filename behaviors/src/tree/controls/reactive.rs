//! The shared logic of `ReactiveSequence` and `ReactiveFallback`: tick
//! every child from the first at every tick.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// `ReactiveSequence` when `FALLBACK` is false (FAILURE ends it),
/// `ReactiveFallback` when true (SUCCESS ends it). See the type aliases for
/// the node docs.
#[derive(Debug, Default)]
pub struct Reactive<const FALLBACK: bool> {
    running_child: Option<usize>,
}

impl<const FALLBACK: bool> Reactive<FALLBACK> {
    const NAME: &'static str = if FALLBACK {
        "ReactiveFallback"
    } else {
        "ReactiveSequence"
    };

    /// The child status that ends the node at once, and the one it returns
    /// when every child gave the other.
    const fn roles() -> (NodeStatus, NodeStatus) {
        if FALLBACK {
            (NodeStatus::Success, NodeStatus::Failure)
        } else {
            (NodeStatus::Failure, NodeStatus::Success)
        }
    }
}

impl<const FALLBACK: bool> Behavior for Reactive<FALLBACK> {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let (decisive, go_on) = Self::roles();
        let mut all_skipped = true;
        if ctx.status() == NodeStatus::Idle {
            self.running_child = None;
        }
        ctx.set_running();
        for index in 0..ctx.child_count() {
            let status = ctx.tick_child(index)?;
            all_skipped &= status == NodeStatus::Skipped;
            match status {
                NodeStatus::Running => {
                    for other in 0..ctx.child_count() {
                        if other != index {
                            ctx.halt_child(other)?;
                        }
                    }
                    match self.running_child {
                        None => self.running_child = Some(index),
                        Some(r) if r != index => {
                            return Err(NodeError::new(format!(
                                "only a single child of a {} can return RUNNING",
                                Self::NAME
                            )))
                        }
                        Some(_) => {}
                    }
                    return Ok(NodeStatus::Running);
                }
                NodeStatus::Skipped => ctx.halt_child(index)?,
                NodeStatus::Idle => return Err(NodeError::new("a child returned IDLE")),
                s if s == decisive => {
                    ctx.reset_children()?;
                    return Ok(decisive);
                }
                _ => {}
            }
        }
        ctx.reset_children()?;
        Ok(if all_skipped {
            NodeStatus::Skipped
        } else {
            go_on
        })
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.running_child = None;
    }
}
