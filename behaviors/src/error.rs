//! The crate's error type.

use crate::tree::xml::Diagnostic;

/// Errors from loading or running a behaviour tree.
///
/// Expected outcomes (a node's FAILURE, a skipped branch) are statuses, not
/// errors; these are the cases where a tree cannot be built or cannot go on.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The tree file has problems; every one found is listed.
    #[error("{}", list(.diagnostics))]
    Load {
        /// Each problem with its file, line and column.
        diagnostics: Vec<Diagnostic>,
    },
    /// A node failed while ticking or halting (a missing input, a value that
    /// does not convert, a script error).
    #[error("{path} ({id}): {message}")]
    Runtime {
        /// The node's full path.
        path: String,
        /// The node's registration ID.
        id: String,
        /// What went wrong.
        message: String,
    },
    /// A node type could not be registered.
    #[error("registration: {0}")]
    Registration(String),
}

fn list(diagnostics: &[Diagnostic]) -> String {
    let mut out = String::new();
    for (i, d) in diagnostics.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str(&d.to_string());
    }
    out
}
