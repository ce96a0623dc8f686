//! `IsConfident`: is the contact's single-hand belief confident enough?

use crate::mission::MissionHandle;
use crate::tree::leaves::ConditionCheck;
use crate::tree::{NodeError, PortSpec, TickCtx};

use super::task_context::{
    contact_port, need, policy_port, read_contact, read_policy, threshold_port,
};

/// Combines the contact's pushes under `evidence_policy` and compares the
/// object confidence with `threshold`.
///
/// - SUCCESS: confidence >= threshold.
/// - FAILURE: below it, or no push classified yet.
///
/// Ports: `contact` (int), `threshold` (double, default `{confidence_threshold}`,
/// tau_cls = 0.9), `evidence_policy` (string: max_confidence | fused, default
/// `{evidence_policy}`).
///
/// ```xml
/// <IsConfident contact="{contact}"/>
/// ```
pub struct IsConfident {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![contact_port(), threshold_port(), policy_port()]
}

impl ConditionCheck for IsConfident {
    fn check(&mut self, ctx: &mut TickCtx<'_>) -> Result<bool, NodeError> {
        let id = read_contact(ctx)?;
        let threshold: f64 = ctx.input("threshold")?;
        let policy = read_policy(ctx)?;
        let w = need(&self.handle, "IsConfident")?.lock();
        let c = w
            .contact(id)
            .ok_or_else(|| NodeError::new(format!("IsConfident: no contact {id}")))?;
        let belief = c
            .belief(policy, &w.spec.perception.fusion)
            .map_err(|e| NodeError::new(format!("IsConfident: {e}")))?;
        Ok(belief.is_some_and(|b| b.object_confidence >= threshold))
    }
}
