//! The `SubTree` node: the root of another `<BehaviorTree>`, in its own scope.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// Ticks the subtree's root and returns what it returns; resets it when it
/// finishes. The subtree's nodes use their own blackboard scope, connected
/// to the parent's through the `SubTree` element's port remapping or
/// `_autoremap="true"`.
///
/// ```xml
/// <SubTree ID="PushAndClassify" hand="{active_hand}" result="{belief}"/>
/// ```
#[derive(Debug, Default)]
pub struct SubTreeNode;

impl Behavior for SubTreeNode {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        if ctx.status() == NodeStatus::Idle {
            ctx.set_running();
        }
        let status = ctx.tick_child(0)?;
        if status.is_completed() {
            ctx.reset_children()?;
        }
        Ok(status)
    }
}
