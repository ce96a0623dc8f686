//! The error of parsing or running a script.

/// A script that does not parse, or a statement that fails while it runs.
///
/// `offset` is a byte offset into the script's source: for a parse error the
/// token where something else was expected, for a runtime error the operator
/// or name whose evaluation failed. The engine turns it into an XML line and
/// column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("at byte {offset}: {message}")]
pub struct ScriptError {
    /// Byte offset into the source where the problem is.
    pub offset: usize,
    /// What went wrong, and for a parse error what was expected.
    pub message: String,
}

impl ScriptError {
    /// An error at `offset`.
    pub fn new(offset: usize, message: impl Into<String>) -> Self {
        Self {
            offset,
            message: message.into(),
        }
    }
}
