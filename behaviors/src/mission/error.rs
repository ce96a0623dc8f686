//! The mission crate's error: what stops a mission from being built or
//! stepped. Expected endings (a safety limit crossed, the time limit, stale
//! or invalid sensor data) are not errors: the mission ends `Aborted` with a
//! reason.

use handsight_control::ControlError;
use handsight_perception::PerceptionError;
use handsight_planning::PlanningError;
use handsight_robot::RobotError;

/// Why a mission could not be built or could not go on.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MissionError {
    /// The tree file could not be loaded or checked; the engine's error
    /// lists every diagnostic with its file, line and column.
    #[error("tree {path}: {source}")]
    Tree {
        /// The tree file.
        path: String,
        /// The engine's error.
        source: crate::Error,
    },
    /// A node failed while ticking (a missing input, a bad value).
    #[error("tree tick: {0}")]
    Tick(crate::Error),
    /// A configuration field is outside its allowed range.
    #[error("{field} = {value}: {expected}")]
    Config {
        /// The field, with its section (`runtime.skills.sweep_speed_m_per_s`).
        field: String,
        /// The value given.
        value: String,
        /// The allowed range.
        expected: String,
    },
    /// The robot refused a command or a step (not a sensor-data problem,
    /// which aborts the mission instead).
    #[error("robot: {0}")]
    Robot(#[from] RobotError),
    /// Perception rejected an input or a configuration.
    #[error("perception: {0}")]
    Perception(#[from] PerceptionError),
    /// Planning rejected an input or a configuration.
    #[error("planning: {0}")]
    Planning(#[from] PlanningError),
    /// Control rejected an input or a configuration.
    #[error("control: {0}")]
    Control(#[from] ControlError),
    /// A skill was asked for something it cannot do.
    #[error("skill {skill}: {message}")]
    Skill {
        /// The skill.
        skill: &'static str,
        /// What was wrong.
        message: String,
    },
}

impl MissionError {
    /// A configuration error naming `field`, its `value` and the `expected` range.
    pub fn config(
        field: impl Into<String>,
        value: impl ToString,
        expected: impl Into<String>,
    ) -> Self {
        Self::Config {
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// A skill error.
    pub fn skill(skill: &'static str, message: impl Into<String>) -> Self {
        Self::Skill {
            skill,
            message: message.into(),
        }
    }
}
