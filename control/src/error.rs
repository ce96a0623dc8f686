//! The control crate's error type: bad input and bad configuration.
//!
//! How a solve ended (solved, infeasible, numerical trouble) is not an error:
//! see [`crate::AllocationOutcome`].

use thiserror::Error;

/// Everything that can go wrong in `handsight-control` because of its input.
#[non_exhaustive]
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ControlError {
    /// A configuration or problem field is outside its allowed range.
    #[error("invalid `{field}` = {value}: must be {expected}")]
    InvalidField {
        /// The field's path, e.g. `admittance.free_motion.mass_kg[2]`.
        field: String,
        /// The offending value, printed.
        value: String,
        /// The allowed range, in words.
        expected: String,
    },
    /// A configuration file does not parse (the message names the key).
    #[error("configuration: {0}")]
    Config(String),
    /// A grasp problem has no contacts.
    #[error("the grasp problem has no contacts")]
    NoContacts,
    /// An update does not match the structure the solver was built for.
    #[error("update does not match the problem the solver was built for: {0}")]
    StructureMismatch(String),
    /// Clarabel refused the problem data (a bug in this crate if it happens).
    #[error("the solver refused the problem data: {0}")]
    Solver(String),
}

impl ControlError {
    /// Shorthand for [`ControlError::InvalidField`].
    pub fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> Self {
        Self::InvalidField {
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }
}
