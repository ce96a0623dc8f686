//! The behaviour-tree engine and the task nodes.
//!
//! [`tree`] is a BehaviorTree.CPP v4 compatible engine: it reads the same XML,
//! follows the same tick and halt semantics, and runs the same scripting
//! language. Task nodes (later, `tasks`) wire perception, planning and control
//! into trees by starting skills and polling them.
#![warn(missing_docs)]

pub mod error;
pub mod mission;
pub mod skills;
pub mod tree;

pub use error::Error;
