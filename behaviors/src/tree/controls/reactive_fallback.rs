//! `ReactiveFallback`: a fallback that re-tries every child at every tick.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// Ticks every child from the first at every tick, so a higher-priority
/// child that starts to succeed preempts a running lower-priority one.
///
/// - child FAILURE: go on; after the last, reset and return FAILURE;
/// - child SUCCESS: reset every child (halting a running one), SUCCESS;
/// - child RUNNING: halt every other child, return RUNNING. Only one child
///   may ever be the running one: a second is an error, as in BT.CPP;
/// - child SKIPPED: reset it and go on; SKIPPED when all were skipped.
///
/// ```xml
/// <ReactiveFallback>
///   <IsGoalReached/>
///   <MoveTowardsGoal/>
/// </ReactiveFallback>
/// ```
#[derive(Debug, Default)]
pub struct ReactiveFallback {
    running_child: Option<usize>,
}

impl Behavior for ReactiveFallback {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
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
                            return Err(NodeError::new(
                                "only a single child of a ReactiveFallback can return RUNNING",
                            ))
                        }
                        Some(_) => {}
                    }
                    return Ok(NodeStatus::Running);
                }
                NodeStatus::Success => {
                    ctx.reset_children()?;
                    return Ok(NodeStatus::Success);
                }
                NodeStatus::Failure => {}
                NodeStatus::Skipped => ctx.halt_child(index)?,
                NodeStatus::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        ctx.reset_children()?;
        Ok(if all_skipped {
            NodeStatus::Skipped
        } else {
            NodeStatus::Failure
        })
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.running_child = None;
    }
}
