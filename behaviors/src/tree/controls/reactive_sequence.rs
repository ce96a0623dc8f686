//! `ReactiveSequence`: a sequence that re-checks every child at every tick.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// Ticks every child from the first at every tick, so conditions before a
/// running action are re-evaluated and can preempt it.
///
/// - child SUCCESS: go on; after the last, reset and return SUCCESS;
/// - child FAILURE: reset every child (halting a running one), FAILURE;
/// - child RUNNING: halt every other child, return RUNNING. Only one child
///   may ever be the running one: a second is an error, as in BT.CPP;
/// - child SKIPPED: reset it and go on; SKIPPED when all were skipped.
///
/// ```xml
/// <ReactiveSequence>
///   <BatteryOk/>
///   <FollowPath path="{path}"/>
/// </ReactiveSequence>
/// ```
#[derive(Debug, Default)]
pub struct ReactiveSequence {
    running_child: Option<usize>,
}

impl Behavior for ReactiveSequence {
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
                                "only a single child of a ReactiveSequence can return RUNNING",
                            ))
                        }
                        Some(_) => {}
                    }
                    return Ok(NodeStatus::Running);
                }
                NodeStatus::Failure => {
                    ctx.reset_children()?;
                    return Ok(NodeStatus::Failure);
                }
                NodeStatus::Success => {}
                NodeStatus::Skipped => ctx.halt_child(index)?,
                NodeStatus::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        ctx.reset_children()?;
        Ok(if all_skipped {
            NodeStatus::Skipped
        } else {
            NodeStatus::Success
        })
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.running_child = None;
    }
}
