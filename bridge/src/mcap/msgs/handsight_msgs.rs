//! `handsight_msgs`: what no standard message carries. The definitions are
//! in `bridge/msg/handsight_msgs/`; a ROS 2 workspace can build that folder
//! as an interface package.

use serde::{Deserialize, Serialize};

use super::builtin_interfaces::Time;
use super::std_msgs::Header;

/// `handsight_msgs/msg/SkinFrame`: one hand's raw skin readings for one
/// frame, one entry per cell in layout order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SkinFrame {
    /// Time and the hand's frame.
    pub header: Header,
    /// `left` or `right`.
    pub hand: String,
    /// Raw proximity per cell, dimensionless, in `[0, 1]`.
    pub proximity_raw: Vec<f64>,
    /// Calibrated distance per cell, m; NaN when nothing is in range.
    pub distance_m: Vec<f64>,
    /// Three sub-electrode forces per cell, N; cell k at `3k..3k+3`.
    pub forces_n: Vec<f64>,
    /// False where the cell's data did not arrive this frame.
    pub valid: Vec<bool>,
}

/// `handsight_msgs/msg/ClassifierBelief`: one classifier's belief over its
/// labels.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClassifierBelief {
    /// Time and frame.
    pub header: Header,
    /// Which classifier: `object`, `weight`, `grasp_state`.
    pub classifier: String,
    /// The labels.
    pub labels: Vec<String>,
    /// One probability per label.
    pub probabilities: Vec<f32>,
    /// The decided label, empty while undecided.
    pub decision: String,
    /// Probability of the decided label, 0 while undecided.
    pub confidence: f32,
    /// Windows that contributed.
    pub window_count: u32,
    /// The contact (object candidate) the belief is about.
    pub contact_id: u32,
    /// Push number at the contact, from 1; 0 for the verification grasp.
    pub push_index: u32,
    /// `single_hand` or `verification` (empty when not a push belief).
    pub stage: String,
    /// The hands whose frames were classified (`left`, `right`).
    pub hands: Vec<String>,
    /// Stamp of the first classified frame.
    pub start: Time,
    /// Stamp of the last classified frame.
    pub end: Time,
    /// The contact's combined belief under the evidence policy (empty when
    /// there is none).
    pub combined_decision: String,
    /// Probability of `combined_decision`, 0 when there is none.
    pub combined_confidence: f32,
}

/// `handsight_msgs/msg/TreeTransition`: a behaviour-tree node changing
/// status.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TreeTransition {
    /// Time of the transition.
    pub header: Header,
    /// The tree's ID.
    pub tree_id: String,
    /// The node's unique ID in the tree.
    pub node_uid: u16,
    /// The node's name.
    pub node_name: String,
    /// The node's path in the tree.
    pub node_path: String,
    /// Status before, one of `TreeTransition::IDLE ..= SKIPPED`.
    pub previous_status: u8,
    /// Status after.
    pub status: u8,
}

impl TreeTransition {
    /// Not ticked yet, or halted.
    pub const IDLE: u8 = 0;
    /// Ticked and not finished.
    pub const RUNNING: u8 = 1;
    /// Finished successfully.
    pub const SUCCESS: u8 = 2;
    /// Finished unsuccessfully.
    pub const FAILURE: u8 = 3;
    /// Skipped by a pre-condition.
    pub const SKIPPED: u8 = 4;
}

/// `handsight_msgs/msg/MissionOutcome`: how a mission ended, written once
/// on [`topics::MISSION_OUTCOME`](crate::mcap::topics::MISSION_OUTCOME).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MissionOutcome {
    /// When the mission ended.
    pub header: Header,
    /// The mission's name.
    pub mission: String,
    /// `MissionOutcome::SUCCEEDED`, `FAILED` or `ABORTED`.
    pub result: u8,
    /// Why, in a person's words.
    pub reason: String,
    /// Mission time from start to the outcome, s.
    pub duration_s: f64,
}

impl MissionOutcome {
    /// The mission reached its goal.
    pub const SUCCEEDED: u8 = 0;
    /// The mission ended without reaching its goal.
    pub const FAILED: u8 = 1;
    /// The mission was stopped from outside (operator, fault).
    pub const ABORTED: u8 = 2;

    /// The result as a word: `succeeded`, `failed`, `aborted`, or
    /// `unknown result N`.
    pub fn result_name(&self) -> String {
        match self.result {
            Self::SUCCEEDED => "succeeded".into(),
            Self::FAILED => "failed".into(),
            Self::ABORTED => "aborted".into(),
            other => format!("unknown result {other}"),
        }
    }
}

ros_message!(SkinFrame, "handsight_msgs", "SkinFrame", [Header]);
ros_message!(
    ClassifierBelief,
    "handsight_msgs",
    "ClassifierBelief",
    [Header, Time]
);
ros_message!(TreeTransition, "handsight_msgs", "TreeTransition", [Header]);
ros_message!(MissionOutcome, "handsight_msgs", "MissionOutcome", [Header]);
