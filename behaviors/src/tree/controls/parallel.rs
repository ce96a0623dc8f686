//! `Parallel`: ticks every child at every tick and counts results.

use crate::tree::node::{Behavior, NodeError, Param, TickCtx};
use crate::tree::status::NodeStatus;

/// Ticks every child that has not finished yet, in order, at every tick.
/// Returns SUCCESS as soon as `success_count` children have succeeded and
/// FAILURE as soon as `failure_count` have failed, or when success is no
/// longer reachable; then it halts the children still running. A negative
/// count counts from the end: -1 means all children, -2 all but one.
///
/// - child SUCCESS / FAILURE: counted; the child is not ticked again until
///   the node finishes;
/// - child RUNNING: keep going;
/// - child SKIPPED: with a negative `success_count`, a skipped child counts
///   toward success; SKIPPED when every child was skipped.
///
/// Ports: `success_count` (int, default -1), `failure_count` (int, default 1).
///
/// ```xml
/// <Parallel success_count="2" failure_count="1">
///   <MoveLeftArm/>
///   <MoveRightArm/>
/// </Parallel>
/// ```
#[derive(Debug)]
pub struct Parallel {
    success_param: Param<i64>,
    failure_param: Param<i64>,
    completed: Vec<bool>,
    success_count: usize,
    failure_count: usize,
}

impl Parallel {
    /// A parallel node over `children` children.
    pub fn new(success: Param<i64>, failure: Param<i64>, children: usize) -> Self {
        Self {
            success_param: success,
            failure_param: failure,
            completed: vec![false; children],
            success_count: 0,
            failure_count: 0,
        }
    }

    fn clear(&mut self) {
        self.completed.iter_mut().for_each(|c| *c = false);
        self.success_count = 0;
        self.failure_count = 0;
    }
}

/// BT.CPP's threshold rule: negative values count from the end.
pub(crate) fn threshold(value: i64, children: usize) -> usize {
    if value < 0 {
        (children as i64 + value + 1).max(0) as usize
    } else {
        value as usize
    }
}

impl Behavior for Parallel {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let success_value = ctx.param(&self.success_param, "success_count")?;
        let failure_value = ctx.param(&self.failure_param, "failure_count")?;
        let n = ctx.child_count();
        let required_success = threshold(success_value, n);
        let required_failure = threshold(failure_value, n);
        if n < required_success {
            return Err(NodeError::new(format!(
                "success_count {success_value} needs {required_success} children, there are {n}: it can never succeed"
            )));
        }
        if n < required_failure {
            return Err(NodeError::new(format!(
                "failure_count {failure_value} needs {required_failure} children, there are {n}: it can never fail"
            )));
        }
        ctx.set_running();
        let mut skipped = 0;
        for i in 0..n {
            if !self.completed[i] {
                match ctx.tick_child(i)? {
                    NodeStatus::Skipped => skipped += 1,
                    NodeStatus::Success => {
                        self.completed[i] = true;
                        self.success_count += 1;
                    }
                    NodeStatus::Failure => {
                        self.completed[i] = true;
                        self.failure_count += 1;
                    }
                    NodeStatus::Running => {}
                    NodeStatus::Idle => return Err(NodeError::new("a child returned IDLE")),
                }
            }
            if self.success_count >= required_success
                || (success_value < 0 && self.success_count + skipped >= required_success)
            {
                self.clear();
                ctx.reset_children()?;
                return Ok(NodeStatus::Success);
            }
            if n - self.failure_count < required_success || self.failure_count == required_failure {
                self.clear();
                ctx.reset_children()?;
                return Ok(NodeStatus::Failure);
            }
        }
        Ok(if skipped == n {
            NodeStatus::Skipped
        } else {
            NodeStatus::Running
        })
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.clear();
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn negative_thresholds_count_from_the_end() {
        assert_eq!(super::threshold(-1, 4), 4);
        assert_eq!(super::threshold(-2, 3), 2);
        assert_eq!(super::threshold(-9, 3), 0);
        assert_eq!(super::threshold(2, 3), 2);
    }
}
