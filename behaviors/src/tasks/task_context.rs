//! What every task node needs: the mission handle (found on the root
//! blackboard when the node is built) and typed readers for the ports the
//! nodes share (`hand`, `contact`, `evidence_policy`).

use handsight_perception::FusionRule;
use handsight_robot::Hand;

use crate::mission::{MissionHandle, MISSION_HANDLE_KEY};
use crate::tree::{BuildCtx, NodeError, PortSpec, TickCtx, Value};

/// The handle the runtime left on the root blackboard, if the tree was
/// built by a mission (a tree built for checking or for Groot2 has none).
pub fn mission_handle(ctx: &BuildCtx<'_>) -> Option<MissionHandle> {
    match ctx.blackboard().root().get(MISSION_HANDLE_KEY)? {
        Value::Custom(c) => c.downcast_ref::<MissionHandle>().cloned(),
        _ => None,
    }
}

/// The handle, or the error a node ticked outside a mission returns.
pub fn need<'a>(h: &'a Option<MissionHandle>, node: &str) -> Result<&'a MissionHandle, NodeError> {
    h.as_ref().ok_or_else(|| {
        NodeError::new(format!(
            "{node} is a mission task node: it runs only in a tree built by handsight_behaviors::mission::Mission"
        ))
    })
}

/// The `hand` port: `left` or `right`.
pub fn hand_port() -> PortSpec {
    PortSpec::input::<String>("hand", "which arm: left | right")
}

/// The `contact` input port.
pub fn contact_port() -> PortSpec {
    PortSpec::input::<i64>("contact", "the contact (object candidate) id")
}

/// The `evidence_policy` port, defaulting to the mission's.
pub fn policy_port() -> PortSpec {
    PortSpec::input::<String>(
        "evidence_policy",
        "how pushes combine: max_confidence (paper 003: the most confident push) | fused (product of the pushes' posteriors, each its windows' mean; the classifier's training prior counted once)",
    )
    .default_value("{evidence_policy}")
}

/// The `threshold` port, defaulting to the mission's tau_cls.
pub fn threshold_port() -> PortSpec {
    PortSpec::input::<f64>(
        "threshold",
        "tau_cls: object confidence (max softmax probability) needed, in (0, 1]",
    )
    .default_value("{confidence_threshold}")
}

/// Reads the `hand` port.
pub fn read_hand(ctx: &TickCtx<'_>) -> Result<Hand, NodeError> {
    let s: String = ctx.input("hand")?;
    match s.as_str() {
        "left" => Ok(Hand::Left),
        "right" => Ok(Hand::Right),
        other => Err(NodeError::new(format!(
            "input port [hand] = '{other}': must be left or right"
        ))),
    }
}

/// Reads the `contact` port.
pub fn read_contact(ctx: &TickCtx<'_>) -> Result<u32, NodeError> {
    let id: i64 = ctx.input("contact")?;
    u32::try_from(id)
        .map_err(|_| NodeError::new(format!("input port [contact] = {id}: must be >= 0")))
}

/// Reads the `evidence_policy` port.
pub fn read_policy(ctx: &TickCtx<'_>) -> Result<FusionRule, NodeError> {
    let s: String = ctx.input("evidence_policy")?;
    match s.as_str() {
        "max_confidence" => Ok(FusionRule::MaxConfidence),
        "fused" => Ok(FusionRule::Fused),
        other => Err(NodeError::new(format!(
            "input port [evidence_policy] = '{other}': must be max_confidence or fused"
        ))),
    }
}
