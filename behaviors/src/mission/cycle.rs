//! What one 100 Hz cycle of a mission exposes, for recorders and live
//! status lines.

use handsight_perception::{Label, Posterior, SkinWrenches, TactilePointCloud};
use handsight_planning::MapSnapshot;
use handsight_robot::{Command, Hand, Observation, PerHand};
use serde::{Deserialize, Serialize};

use crate::tree::TransitionRecord;

/// The coarse phase of the mission, for the status line and the report.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MissionPhase {
    /// Both (or one) arms sweep their zig-zag lanes.
    Exploring,
    /// One arm pushes a contact and classifies it.
    Classifying,
    /// Both hands grasp the candidate and classify it together.
    Verifying,
    /// Force allocation, admittance grasp, lift and hold.
    Lifting,
    /// The mission has ended (any outcome).
    Done,
}

/// At which stage a belief was formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BeliefStage {
    /// One hand's push.
    SingleHand,
    /// Both hands' bimanual verification grasp.
    Verification,
}

/// One classification result: a push (or verification grasp) whose windows
/// were classified and voted. Enough to redo it from the recorded
/// observations: the hands, the time span and the stage.
#[derive(Clone, Debug, PartialEq)]
pub struct BeliefEvent {
    /// The contact (object candidate) it is about.
    pub contact_id: u32,
    /// Push number at this contact, from 1 (verification: 0).
    pub push_index: u32,
    /// Stage.
    pub stage: BeliefStage,
    /// The hands whose data went in: one for a push, both for verification.
    pub hands: Vec<Hand>,
    /// First frame of the classified trajectory (observation time), s.
    pub start_time_s: f64,
    /// Last frame of the classified trajectory, s.
    pub end_time_s: f64,
    /// Windows classified.
    pub windows: usize,
    /// This push's (or grasp's) voted posterior.
    pub posterior: Posterior,
    /// This push's decision.
    pub decision: Label,
    /// The vote's confidence for the object (max softmax probability).
    pub object_confidence: f64,
    /// The vote's confidence for the weight.
    pub weight_confidence: f64,
    /// The contact's belief after combining every push so far under the
    /// mission's evidence policy.
    pub combined: Label,
    /// Confidence of `combined` (object).
    pub combined_confidence: f64,
}

/// A verification grasp the hands set out for: the contact and the
/// grasp's centre (world, m), where the planner put the object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraspStart {
    /// The contact (object candidate) verified.
    pub contact_id: u32,
    /// The grasp axis's centre, m.
    pub centre_m: [f64; 3],
}

/// Everything one cycle produced. The runtime overwrites it every cycle;
/// recorders copy what they need.
#[derive(Clone, Debug)]
pub struct CycleRecord {
    /// Cycle number, from 0.
    pub cycle: u64,
    /// The observation this cycle acted on.
    pub observation: Observation,
    /// The command sent this cycle.
    pub command: Command,
    /// Both hands' tactile point cloud (eq. 4-6), 88 points.
    pub point_cloud: TactilePointCloud,
    /// Each hand's virtual wrenches (eq. 7-10), hand frame.
    pub skin_wrenches: PerHand<SkinWrenches>,
    /// Tree transitions during this cycle's tick.
    pub transitions: Vec<TransitionRecord>,
    /// Classifications finished this cycle.
    pub beliefs: Vec<BeliefEvent>,
    /// Verification grasps planned this cycle.
    pub grasps_started: Vec<GraspStart>,
    /// The voxel map, every `map_period_cycles` cycles (and the last one).
    pub map: Option<MapSnapshot>,
    /// Phase after this cycle.
    pub phase: MissionPhase,
    /// Coverage of each arm's region so far, 0..=1.
    pub coverage: PerHand<f64>,
    /// Pushes so far (all contacts).
    pub pushes: u32,
}
