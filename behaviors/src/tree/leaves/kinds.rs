//! The three kinds of leaf task code writes: synchronous actions,
//! conditions, and stateful (asynchronous) actions.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// An action that finishes within one tick: `Ok(true)` is SUCCESS,
/// `Ok(false)` FAILURE. It cannot return RUNNING.
pub trait SyncAction: Send {
    /// Does the work.
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<bool, NodeError>;
}

impl<F> SyncAction for F
where
    F: FnMut(&mut TickCtx<'_>) -> Result<bool, NodeError> + Send,
{
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<bool, NodeError> {
        self(ctx)
    }
}

/// Runs a [`SyncAction`] as a node.
pub struct Sync<A>(pub A);

impl<A: SyncAction> Behavior for Sync<A> {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        Ok(if self.0.tick(ctx)? {
            NodeStatus::Success
        } else {
            NodeStatus::Failure
        })
    }
}

/// A check that reads the world without changing it: `Ok(true)` is SUCCESS.
pub trait ConditionCheck: Send {
    /// Checks.
    fn check(&mut self, ctx: &mut TickCtx<'_>) -> Result<bool, NodeError>;
}

impl<F> ConditionCheck for F
where
    F: FnMut(&mut TickCtx<'_>) -> Result<bool, NodeError> + Send,
{
    fn check(&mut self, ctx: &mut TickCtx<'_>) -> Result<bool, NodeError> {
        self(ctx)
    }
}

/// Runs a [`ConditionCheck`] as a node.
pub struct Condition<C>(pub C);

impl<C: ConditionCheck> Behavior for Condition<C> {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        Ok(if self.0.check(ctx)? {
            NodeStatus::Success
        } else {
            NodeStatus::Failure
        })
    }
}

/// An action that runs over many ticks (BT.CPP's `StatefulActionNode`):
/// it starts a skill in `on_start`, polls it in `on_running`, and stops it
/// safely in `on_halted`.
pub trait StatefulAction: Send {
    /// The first tick: start the work. RUNNING, SUCCESS or FAILURE.
    fn on_start(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError>;
    /// Later ticks while RUNNING: poll the work.
    fn on_running(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError>;
    /// The node was halted while RUNNING: stop the work.
    fn on_halted(&mut self, ctx: &mut TickCtx<'_>);
}

/// Runs a [`StatefulAction`] as a node.
pub struct Stateful<A>(pub A);

impl<A: StatefulAction> Behavior for Stateful<A> {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        match ctx.status() {
            NodeStatus::Idle => self.0.on_start(ctx),
            NodeStatus::Running => self.0.on_running(ctx),
            // Finished and not yet reset by the parent: report the same result.
            done => Ok(done),
        }
    }

    fn halt(&mut self, ctx: &mut TickCtx<'_>) {
        if ctx.status() == NodeStatus::Running {
            self.0.on_halted(ctx);
        }
    }
}
