//! The error a node's tick returns, and how errors travel up the tree.

use crate::error::Error;

/// An error travelling up the tree: boxed, so that the `Result` of every
/// tick stays two words wide on the hot path.
pub(crate) type Fault = Box<Error>;

/// A failure inside a node's tick: a missing input, a value that does not
/// convert, a broken invariant. It stops the tick and reaches the caller as
/// [`Error::Runtime`] with the node's path.
#[derive(Debug)]
pub struct NodeError(pub(crate) NodeErrorRepr);

#[derive(Debug)]
pub(crate) enum NodeErrorRepr {
    Message(Box<str>),
    /// An error of a descendant, travelling up unchanged: it already names
    /// the node it happened in.
    Descendant(Fault),
}

impl NodeError {
    /// A node error with a message.
    pub fn new(message: impl Into<String>) -> Self {
        NodeError(NodeErrorRepr::Message(message.into().into_boxed_str()))
    }

    pub(crate) fn descendant(e: Fault) -> Self {
        NodeError(NodeErrorRepr::Descendant(e))
    }
}

impl std::fmt::Display for NodeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            NodeErrorRepr::Message(m) => f.write_str(m),
            NodeErrorRepr::Descendant(e) => write!(f, "{e}"),
        }
    }
}
