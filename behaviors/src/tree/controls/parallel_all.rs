//! `ParallelAll`: runs every child to completion, then counts failures.

use super::parallel::threshold;
use crate::tree::node::{Behavior, NodeError, Param, TickCtx};
use crate::tree::status::NodeStatus;

/// Ticks every unfinished child at every tick until all have finished;
/// then returns FAILURE if at least `max_failures` failed, else SUCCESS.
/// A negative `max_failures` counts from the end (-1: all children).
///
/// - child SUCCESS / FAILURE: recorded; not ticked again until done;
/// - child RUNNING: keep going;
/// - child SKIPPED: counts as finished for this tick; SKIPPED when all
///   children were skipped.
///
/// Ports: `max_failures` (int, default 1).
///
/// ```xml
/// <ParallelAll max_failures="1">
///   <CalibrateLeft/>
///   <CalibrateRight/>
/// </ParallelAll>
/// ```
#[derive(Debug)]
pub struct ParallelAll {
    max_failures: Param<i64>,
    completed: Vec<bool>,
    completed_count: usize,
    failure_count: usize,
}

impl ParallelAll {
    /// A node over `children` children.
    pub fn new(max_failures: Param<i64>, children: usize) -> Self {
        Self {
            max_failures,
            completed: vec![false; children],
            completed_count: 0,
            failure_count: 0,
        }
    }

    fn clear(&mut self) {
        self.completed.iter_mut().for_each(|c| *c = false);
        self.completed_count = 0;
        self.failure_count = 0;
    }
}

impl Behavior for ParallelAll {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let max_failures = ctx.param(&self.max_failures, "max_failures")?;
        let n = ctx.child_count();
        let failure_threshold = threshold(max_failures, n);
        if n < failure_threshold {
            return Err(NodeError::new(format!(
                "max_failures {max_failures} needs {failure_threshold} children, there are {n}: it can never fail"
            )));
        }
        ctx.set_running();
        let mut skipped = 0;
        for i in 0..n {
            if self.completed[i] {
                continue;
            }
            match ctx.tick_child(i)? {
                NodeStatus::Success => {
                    self.completed[i] = true;
                    self.completed_count += 1;
                }
                NodeStatus::Failure => {
                    self.completed[i] = true;
                    self.completed_count += 1;
                    self.failure_count += 1;
                }
                NodeStatus::Running => {}
                NodeStatus::Skipped => skipped += 1,
                NodeStatus::Idle => return Err(NodeError::new("a child returned IDLE")),
            }
        }
        if skipped == n {
            return Ok(NodeStatus::Skipped);
        }
        if skipped + self.completed_count >= n {
            ctx.reset_children()?;
            let status = if self.failure_count >= failure_threshold {
                NodeStatus::Failure
            } else {
                NodeStatus::Success
            };
            self.clear();
            return Ok(status);
        }
        Ok(NodeStatus::Running)
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.clear();
    }
}
