//! `EndMission`: the tree's verdict.

use crate::mission::{MissionHandle, MissionOutcome};
use crate::tree::leaves::SyncAction;
use crate::tree::{NodeError, PortSpec, TickCtx};

use super::task_context::need;

/// Ends the mission with `outcome`: `retrieved` or `not_found` (the
/// runtime stops both hands and reports). For `not_found` the reason
/// carries each arm's search coverage (reachable voxels explored, the
/// planner's unreachable-voxel rule).
///
/// - SUCCESS: always, once the verdict is set.
///
/// Ports: `outcome` (string: retrieved | not_found), `reason` (string,
/// optional, added to the report's reason).
///
/// ```xml
/// <EndMission outcome="retrieved"/>
/// ```
pub struct EndMission {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![
        PortSpec::input::<String>("outcome", "retrieved | not_found"),
        PortSpec::input::<String>("reason", "why, for the report").default_value(""),
    ]
}

impl SyncAction for EndMission {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<bool, NodeError> {
        let outcome: String = ctx.input("outcome")?;
        let extra: String = ctx.input("reason")?;
        let mut w = need(&self.handle, "EndMission")?.lock();
        let cov = |arm| w.map.search_coverage(arm, &w.spec.planning);
        let (l, r) = (
            cov(handsight_planning::Arm::Left),
            cov(handsight_planning::Arm::Right),
        );
        let (o, mut reason) = match outcome.as_str() {
            "retrieved" => (
                MissionOutcome::Retrieved,
                format!("target verified, lifted {:.3} m and held {:.2} s", w.lift.0, w.lift.1),
            ),
            "not_found" => (
                MissionOutcome::NotFound,
                format!(
                    "search finished without the target: coverage left {:.2} %, right {:.2} % of the reachable",
                    100.0 * l.fraction(),
                    100.0 * r.fraction()
                ),
            ),
            other => {
                return Err(NodeError::new(format!(
                    "input port [outcome] = '{other}': must be retrieved or not_found"
                )))
            }
        };
        if !extra.is_empty() {
            reason = format!("{reason} ({extra})");
        }
        w.outcome = Some((o, reason));
        Ok(true)
    }
}
