//! `IsTarget`: does the contact's single-hand belief name the target?

use crate::mission::MissionHandle;
use crate::tree::leaves::ConditionCheck;
use crate::tree::{NodeError, PortSpec, TickCtx};

use super::task_context::{
    contact_port, need, policy_port, read_contact, read_policy, threshold_port,
};

/// Combines the contact's pushes under `evidence_policy`: the target when
/// both the object class and the weight class are the mission's target
/// and the object confidence is at least `threshold`. Marks the contact as
/// taken for the target.
///
/// - SUCCESS: a confident target.
/// - FAILURE: another class or weight, or not confident.
///
/// Ports: `contact` (int), `threshold` (double, default `{confidence_threshold}`),
/// `evidence_policy` (string, default `{evidence_policy}`).
///
/// ```xml
/// <IsTarget contact="{contact}"/>
/// ```
pub struct IsTarget {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![contact_port(), threshold_port(), policy_port()]
}

impl ConditionCheck for IsTarget {
    fn check(&mut self, ctx: &mut TickCtx<'_>) -> Result<bool, NodeError> {
        let id = read_contact(ctx)?;
        let threshold: f64 = ctx.input("threshold")?;
        let policy = read_policy(ctx)?;
        let mut w = need(&self.handle, "IsTarget")?.lock();
        let target = w.spec.target;
        let fusion = w.spec.perception.fusion.clone();
        let c = w
            .contact_mut(id)
            .ok_or_else(|| NodeError::new(format!("IsTarget: no contact {id}")))?;
        let belief = c
            .belief(policy, &fusion)
            .map_err(|e| NodeError::new(format!("IsTarget: {e}")))?;
        let yes = belief.is_some_and(|b| b.label == target && b.object_confidence >= threshold);
        c.taken_as_target = yes;
        Ok(yes)
    }
}
