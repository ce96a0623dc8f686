//! The tactile retrieval mission (paper 003): what a run is given
//! ([`MissionSpec`]), what each 100 Hz cycle exposes to recorders
//! ([`CycleRecord`]) and what a run reports ([`MissionReport`]).
//!
//! The runtime that owns the robot, the perception pipeline, the voxel map,
//! the skills and the tree, and steps them once per cycle, lives beside
//! these types.

mod cycle;
mod error;
mod report;
mod runtime_config;
mod spec;

pub use cycle::{BeliefEvent, BeliefStage, CycleRecord, MissionPhase};
pub use error::MissionError;
pub use report::{
    ClassName, ContactReport, GroundTruthScore, Identification, LabelConfidence, MissionOutcome,
    MissionReport, PerArm, PushReport,
};
pub use runtime_config::RuntimeConfig;
pub use spec::{MissionSpec, SafetyLimits};
