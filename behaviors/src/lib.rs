//! The behaviour-tree engine and the task nodes.
//!
//! [`tree`] is a BehaviorTree.CPP v4 compatible engine: it reads the same XML,
//! follows the same tick and halt semantics, and runs the same scripting
//! language. Task nodes ([`tasks`]) wire perception, planning and control
//! into trees by starting [`skills`] and polling them; [`mission`] is the
//! runtime that steps the robot, the map, the tree and the skills.
#![warn(missing_docs)]

pub mod error;
pub mod mission;
pub mod skills;
pub mod tasks;
pub mod tree;

pub use error::Error;
