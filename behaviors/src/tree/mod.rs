//! A BehaviorTree.CPP v4 compatible behaviour-tree engine.

pub mod script;
pub mod value;
