//! The tactile retrieval mission (paper 003): what a run is given
//! ([`MissionSpec`]), what each 100 Hz cycle exposes to recorders
//! ([`CycleRecord`]) and what a run reports ([`MissionReport`]).
//!
//! [`Mission`] is the runtime: it owns the robot, the classifier, the
//! tree and the [`MissionWorld`] it shares with the task nodes, and steps
//! them once per cycle.

mod classifier;
mod contact_state;
mod cycle;
mod drag;
mod error;
mod known_contacts;
mod perceive;
pub(crate) use perceive::on_hand;
mod report;
mod report_builder;
mod resume_sweep;
mod riding;
mod runtime;
mod runtime_config;
mod safety;
mod sensor_baseline;
mod spec;
mod stepping;
mod sweep;
mod unfelt;
mod world;

pub use classifier::{MissionClassifier, TruthSource, TRUTH_RADIUS_M};
pub use contact_state::{
    belief_posterior, Belief, ContactState, FeltSide, PushRecord, PushTouch, CENTRE_POINTS,
    MAX_CONTACT_POINTS, PUSH_TOUCH_POINTS,
};
pub use cycle::{BeliefEvent, BeliefStage, CycleRecord, GraspStart, MissionPhase};
pub use drag::{Drag, DragSettings, DragWatch};
pub use error::MissionError;
pub use known_contacts::Recognised;
pub use report::{
    ClassName, ContactReport, GraspCentreError, GroundTruthScore, Identification, LabelConfidence,
    MissionOutcome, MissionReport, PerArm, PushReport,
};
pub use report_builder::{class_name, policy_name};
pub use riding::{RidingSettings, RidingWatch};
pub use runtime::Mission;
pub use runtime_config::RuntimeConfig;
pub use safety::{check_limits, inside_workspace, Peaks};
pub use sensor_baseline::{BaselineSettings, SensorBaseline, WristTare};
pub use spec::{MissionSpec, SafetyLimits};
pub use world::{
    arm_of, hand_of, ArmSlot, ArmTask, ArmTaskKind, BimanualKind, BimanualTask, MissionHandle,
    MissionWorld, MISSION_HANDLE_KEY,
};
