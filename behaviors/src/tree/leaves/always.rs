//! `AlwaysSuccess` and `AlwaysFailure`.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// Returns SUCCESS.
///
/// ```xml
/// <AlwaysSuccess/>
/// ```
#[derive(Debug, Default)]
pub struct AlwaysSuccess;

impl Behavior for AlwaysSuccess {
    fn tick(&mut self, _ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        Ok(NodeStatus::Success)
    }
}

/// Returns FAILURE.
///
/// ```xml
/// <AlwaysFailure/>
/// ```
#[derive(Debug, Default)]
pub struct AlwaysFailure;

impl Behavior for AlwaysFailure {
    fn tick(&mut self, _ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        Ok(NodeStatus::Failure)
    }
}
