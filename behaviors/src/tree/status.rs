//! The status a node returns from a tick.

use std::fmt;

/// What a node is doing, or what its last tick returned.
///
/// The same five values as BehaviorTree.CPP's `NodeStatus`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum NodeStatus {
    /// Not started, or reset after it finished or was halted.
    #[default]
    Idle,
    /// Started and not finished; tick it again.
    Running,
    /// Finished and succeeded.
    Success,
    /// Finished and failed.
    Failure,
    /// Not executed because of a pre-condition; the node stays `Idle`.
    Skipped,
}

impl NodeStatus {
    /// `Success` or `Failure`.
    pub fn is_completed(self) -> bool {
        matches!(self, NodeStatus::Success | NodeStatus::Failure)
    }

    /// Anything but `Idle` and `Skipped` (BT.CPP's `isStatusActive`).
    pub fn is_active(self) -> bool {
        !matches!(self, NodeStatus::Idle | NodeStatus::Skipped)
    }

    /// The name BT.CPP prints: `IDLE`, `RUNNING`, `SUCCESS`, `FAILURE`, `SKIPPED`.
    pub fn as_str(self) -> &'static str {
        match self {
            NodeStatus::Idle => "IDLE",
            NodeStatus::Running => "RUNNING",
            NodeStatus::Success => "SUCCESS",
            NodeStatus::Failure => "FAILURE",
            NodeStatus::Skipped => "SKIPPED",
        }
    }
}

impl fmt::Display for NodeStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}
