//! How a skill stands after a step.

/// A skill's state, polled by the task node that started it.
#[derive(Clone, Debug, PartialEq)]
pub enum SkillStatus {
    /// Still moving or recording.
    Running,
    /// Finished as intended.
    Succeeded,
    /// Could not finish; the reason says why (timeout, lost contact, ...).
    /// The skill then commands a stop.
    Failed(String),
}

impl SkillStatus {
    /// Whether the skill will do no more.
    pub fn is_finished(&self) -> bool {
        !matches!(self, SkillStatus::Running)
    }
}
