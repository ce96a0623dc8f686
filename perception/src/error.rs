//! The perception crate's error type.

use thiserror::Error;

/// What went wrong in perception: bad input (wrong shapes, non-finite
/// numbers), a bad configuration, a model file that is missing or does not
/// fit the architecture. Expected outcomes (a trajectory too short to give a
/// window, a low-confidence vote) are values, not errors.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PerceptionError {
    /// An input has the wrong number of entries.
    #[error("{what} has {actual} entries, expected {expected}")]
    WrongShape {
        /// Which input, e.g. `window.point_cloud`.
        what: String,
        /// How many entries it must have.
        expected: usize,
        /// How many it has.
        actual: usize,
    },
    /// A number that must be finite is NaN or infinite.
    #[error("{what} is {value}, must be finite")]
    NonFinite {
        /// Which value, e.g. `window.pose[12]`.
        what: String,
        /// The value found.
        value: f64,
    },
    /// A configuration value is outside its range.
    #[error("config {field} is {value}, allowed {range}")]
    BadConfig {
        /// The field, e.g. `windowing.stride_frames`.
        field: String,
        /// The value found, as text.
        value: String,
        /// The allowed range.
        range: String,
    },
    /// An input is well-formed but cannot be used, e.g. a window whose hand
    /// mask has no active point while its point cloud is marked available.
    #[error("{what}: {reason}")]
    BadInput {
        /// Which input.
        what: String,
        /// Why it cannot be used.
        reason: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A file could be read but its contents are not what was expected.
    #[error("{path}: {reason}")]
    BadFile {
        /// The file.
        path: String,
        /// What is wrong with it.
        reason: String,
    },
    /// Saved weights do not fit the architecture they are loaded into.
    #[error("model {path} does not fit the architecture: {reason}")]
    ArchitectureMismatch {
        /// The weights file.
        path: String,
        /// The first difference found (missing tensor, shape, extra tensor).
        reason: String,
    },
    /// The calibrated classifier was asked for a prediction before it was
    /// given the ground truth of the current trial.
    #[error("the calibrated classifier has no ground truth for this trial (call set_truth first)")]
    NoGroundTruth,
    /// The tensor library failed.
    #[error("candle: {0}")]
    Candle(#[from] candle_core::Error),
}

/// Checks that `value` is finite; `what` names it in the error.
pub(crate) fn check_finite(
    what: impl FnOnce() -> String,
    value: f64,
) -> Result<(), PerceptionError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PerceptionError::NonFinite {
            what: what(),
            value,
        })
    }
}

/// Checks that `data` has `expected` entries, all finite.
pub(crate) fn check_slice(
    what: &str,
    data: &[f32],
    expected: usize,
) -> Result<(), PerceptionError> {
    if data.len() != expected {
        return Err(PerceptionError::WrongShape {
            what: what.to_string(),
            expected,
            actual: data.len(),
        });
    }
    if let Some((i, v)) = data.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(PerceptionError::NonFinite {
            what: format!("{what}[{i}]"),
            value: f64::from(*v),
        });
    }
    Ok(())
}

/// A [`PerceptionError::BadConfig`] for `field` with `value` outside `range`.
pub(crate) fn bad_config(
    field: &str,
    value: impl std::fmt::Display,
    range: &str,
) -> PerceptionError {
    PerceptionError::BadConfig {
        field: field.to_string(),
        value: value.to_string(),
        range: range.to_string(),
    }
}
