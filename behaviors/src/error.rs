//! The crate's error type.

/// Errors from loading or running a behaviour tree.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Placeholder while the engine is written.
    #[error("{0}")]
    Other(String),
}
