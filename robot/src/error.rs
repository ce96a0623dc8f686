//! The robot boundary's error type.

use thiserror::Error;

/// What went wrong at the robot boundary: a bad observation or command, or a
/// backend that cannot go on. Expected outcomes (a slipping grasp, a hand at
/// its workspace limit) are values in the observation, not errors.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum RobotError {
    /// A number that must be finite is NaN or infinite.
    #[error("{what} is {value}, must be finite")]
    NonFinite {
        /// Which field, e.g. `left.skin.cells[3].forces_n[1]`.
        what: String,
        /// The value found.
        value: f64,
    },
    /// A list has the wrong length.
    #[error("{what} has {actual} entries, expected {expected}")]
    WrongSize {
        /// Which list.
        what: String,
        /// How many entries it must have.
        expected: usize,
        /// How many it has.
        actual: usize,
    },
    /// A number is outside its allowed range.
    #[error("{what} is {value}, allowed range {range}")]
    OutOfRange {
        /// Which field.
        what: String,
        /// The value found.
        value: f64,
        /// The allowed range, e.g. `(0, 0.1] s`.
        range: &'static str,
    },
    /// A sensor stream went quiet: its newest sample is older than its
    /// allowed age (or none ever came), so nothing may act on it; the
    /// caller must bring the robot to a safe stop.
    #[error(
        "sensor `{what}` is stale: newest sample {age_ms:.1} ms old, allowed {max_age_ms:.1} ms"
    )]
    Stale {
        /// Which stream, e.g. the topic `/left/wrench`.
        what: String,
        /// Age of its newest sample, ms (infinite when none arrived).
        age_ms: f64,
        /// The allowed age, ms.
        max_age_ms: f64,
    },
    /// The backend failed (simulation blew up, connection lost, ...).
    #[error("robot backend `{backend}`: {message}")]
    Backend {
        /// Which backend, e.g. `sim` or `ros2`.
        backend: &'static str,
        /// What happened.
        message: String,
    },
}

pub(crate) fn check_finite(what: impl FnOnce() -> String, value: f64) -> Result<(), RobotError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(RobotError::NonFinite {
            what: what(),
            value,
        })
    }
}
