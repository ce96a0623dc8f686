//! `WatchSearch` and `SearchComplete`: has every reachable voxel been
//! explored (or can neither arm sweep any more)?

use handsight_planning::BimanualStatus;

use crate::mission::MissionHandle;
use crate::tree::leaves::{ConditionCheck, StatefulAction};
use crate::tree::{NodeError, NodeStatus, TickCtx};

use super::task_context::need;

fn finished(handle: &Option<MissionHandle>, node: &str) -> Result<bool, NodeError> {
    let w = need(handle, node)?.lock();
    Ok(matches!(
        w.search.status(&w.map),
        BimanualStatus::NotFound { .. }
    ))
}

/// Runs beside the two arms' searches and ends the exploration when
/// neither arm sweeps any more (both `Done` at `coverage_done_fraction` of
/// their reachable voxels, `Exhausted` or stopped).
///
/// - RUNNING: at least one arm still sweeps.
/// - FAILURE: both arms' searches are finished.
/// - SUCCESS: never.
/// - halted: nothing to stop.
///
/// No ports.
///
/// ```xml
/// <WatchSearch/>
/// ```
pub struct WatchSearch {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

impl StatefulAction for WatchSearch {
    fn on_start(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        self.on_running(ctx)
    }

    fn on_running(&mut self, _ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        Ok(if finished(&self.handle, "WatchSearch")? {
            NodeStatus::Failure
        } else {
            NodeStatus::Running
        })
    }

    fn on_halted(&mut self, _ctx: &mut TickCtx<'_>) {}
}

/// Whether the search is over (both arms finished, the planner's
/// `BimanualStatus::NotFound` with its coverage).
///
/// - SUCCESS: the search is over.
/// - FAILURE: an arm can still sweep.
///
/// No ports.
///
/// ```xml
/// <SearchComplete/>
/// ```
pub struct SearchComplete {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

impl ConditionCheck for SearchComplete {
    fn check(&mut self, _ctx: &mut TickCtx<'_>) -> Result<bool, NodeError> {
        finished(&self.handle, "SearchComplete")
    }
}
