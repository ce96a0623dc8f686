//! What a mission reports (`report.json`).

use handsight_robot::Hand;
use serde::{Deserialize, Serialize};

/// How a mission ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MissionOutcome {
    /// The identified target was verified, grasped, lifted and held.
    Retrieved,
    /// Full coverage without a verified target.
    NotFound,
    /// An object was lifted as the target that (in simulation, by ground
    /// truth) is not the target. Set by the ground-truth scoring.
    WrongObject,
    /// Stopped early: a safety limit, the time limit, an interrupt, stale
    /// sensors or an error; the reason says which.
    Aborted,
}

impl MissionOutcome {
    /// The outcome's report name, as `report.json` spells it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Retrieved => "retrieved",
            Self::NotFound => "not_found",
            Self::WrongObject => "wrong_object",
            Self::Aborted => "aborted",
        }
    }
}

impl std::fmt::Display for MissionOutcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A class pair by name, as the user wrote the target.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ClassName {
    /// Object class name (catalogue name, or `negative`).
    pub object: String,
    /// Weight class name (`none`, `light`, `medium`, `heavy`).
    pub weight: String,
}

/// A decision with its confidences.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LabelConfidence {
    /// The decision.
    pub label: ClassName,
    /// Object confidence (max softmax probability of the vote).
    pub object_confidence: f64,
    /// Weight confidence.
    pub weight_confidence: f64,
}

/// What the mission took as the target.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Identification {
    /// The contact it came from.
    pub contact_id: u32,
    /// The single-hand stage's decision (the evidence policy's choice).
    pub single_hand: LabelConfidence,
    /// The bimanual verification's decision under the evidence policy (the
    /// squeeze's own vote, or fused with the pushes), if verification ran.
    pub verification: Option<LabelConfidence>,
}

/// One push at a contact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PushReport {
    /// The pushing hand.
    pub hand: Hand,
    /// Push start position of the hand (world), m.
    pub start_m: [f64; 3],
    /// The contact normal `n` of eq. 3 (unit, world): from the contact
    /// points towards the hand. The push moved the hand along `-n`.
    pub normal: [f64; 3],
    /// This push's decision.
    pub decision: LabelConfidence,
}

/// One object candidate met during the search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactReport {
    /// Its id (as in the map and the belief events).
    pub id: u32,
    /// The hand that met it.
    pub hand: Hand,
    /// Estimated object centre (world), m.
    pub centre_m: [f64; 3],
    /// The pushes, in order (1 to 4: the first and up to three re-pushes).
    pub pushes: Vec<PushReport>,
    /// The combined single-hand belief under the evidence policy.
    pub belief: LabelConfidence,
    /// Whether the mission took it for the target after the single-hand stage.
    pub taken_as_target: bool,
    /// Verification's decision, if it was verified.
    pub verification: Option<LabelConfidence>,
    /// The centre of each verification grasp planned for it, in order
    /// (world, m).
    #[serde(default)]
    pub grasp_centres_m: Vec<[f64; 3]>,
    /// The load the wrists carried when a lift weighed it outside what the
    /// target weighs (it was set down again), N.
    #[serde(default)]
    pub weighed_out_n: Option<f64>,
}

/// How far a verification grasp's centre lay from the nearest object's
/// true centre, in the table plane, as the grasp was planned (simulator
/// only).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GraspCentreError {
    /// The contact verified.
    pub contact_id: u32,
    /// The grasp's centre, m.
    pub centre_m: [f64; 3],
    /// Distance to the nearest object's centre in the table plane, m.
    pub distance_m: f64,
    /// That object's class.
    pub nearest: ClassName,
}

/// A value per arm.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PerArm {
    /// Left arm.
    pub left: f64,
    /// Right arm.
    pub right: f64,
}

/// Scoring against the simulator's ground truth (simulator only).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroundTruthScore {
    /// Whether a target-class object (object and weight) was in the scene.
    pub target_present: bool,
    /// The true class of the object that was lifted, if any rose.
    pub lifted: Option<ClassName>,
    /// The true class of each contact, by contact id (`negative` for none).
    pub contacts: Vec<(u32, ClassName)>,
    /// Single-hand decision of the identified contact was right (object, weight).
    pub single_hand_correct: Option<[bool; 2]>,
    /// Verification decision of the identified contact was right (object, weight).
    pub verification_correct: Option<[bool; 2]>,
    /// Each verification grasp's centre against the objects where they
    /// stood as it was planned, in the order planned.
    #[serde(default)]
    pub grasp_centre_errors: Vec<GraspCentreError>,
}

/// The whole `report.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MissionReport {
    /// Mission name.
    pub mission: String,
    /// The seed the run used.
    pub seed: u64,
    /// How it ended.
    pub outcome: MissionOutcome,
    /// Why (always filled; for `aborted` it names the limit or error).
    pub reason: String,
    /// The target asked for.
    pub target: ClassName,
    /// The classifier used (`learned:<model dir>` or `calibrated`).
    pub classifier: String,
    /// The evidence policy used (`max_confidence` or `fused`).
    pub evidence_policy: String,
    /// What was identified as the target, if anything.
    pub identified: Option<Identification>,
    /// Every contact met, in order.
    pub contacts: Vec<ContactReport>,
    /// Explored share of each arm's region at the end, 0..=1.
    pub coverage: PerArm,
    /// Explored share of the whole reachable workspace, 0..=1.
    pub coverage_total: f64,
    /// Simulated (robot clock) time, s.
    pub sim_time_s: f64,
    /// Wall-clock time, s.
    pub wall_time_s: f64,
    /// Hand path length per arm, m.
    pub path_length_m: PerArm,
    /// Each hand's path, top view `[x, y]`, decimated to at most one point
    /// per 5 mm of travel.
    pub paths_m: Vec<(Hand, Vec<[f64; 2]>)>,
    /// Largest skin cell force seen, N.
    pub peak_skin_cell_force_n: f64,
    /// Largest wrist F/T force magnitude seen, N.
    pub peak_wrist_force_n: f64,
    /// Grip force the allocation asked of each hand, N (0 if no grasp).
    pub grip_force_n: PerArm,
    /// Height the object was held at above its start, m (0 if no lift).
    pub lift_height_m: f64,
    /// How long it was held at that height, s.
    pub hold_time_s: f64,
    /// The weight the wrists took up by the lift, N: their summed vertical
    /// force holding against gripping on the table (`None` without a
    /// finished hold). A grasp holding less than
    /// `skills.min_carried_load_n` failed: nothing came up.
    #[serde(default)]
    pub carried_load_n: Option<f64>,
    /// The mission's time-stamped notes, in order: each contact met again,
    /// re-planned pass over, refused push, failed skill and its reason.
    #[serde(default)]
    pub notes: Vec<String>,
    /// Ground-truth scoring (simulator only).
    pub ground_truth: Option<GroundTruthScore>,
}
