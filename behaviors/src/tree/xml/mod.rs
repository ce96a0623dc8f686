//! BehaviorTree.CPP v4 XML: reading files, checking them against the
//! registry, and building trees from them.

mod builder;
mod diagnostic;
mod document;
mod models;
pub(crate) mod suggest;

pub use diagnostic::Diagnostic;
pub use document::TreeDocument;

pub(crate) use builder::Builder;
pub(crate) use models::check_models;
