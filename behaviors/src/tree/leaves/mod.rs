//! Leaves: the ways task code writes actions and conditions, and the
//! built-in leaves of BT.CPP.

mod always;
mod kinds;
mod script;
mod set_blackboard;
mod sleep;

pub use always::{AlwaysFailure, AlwaysSuccess};
pub use kinds::{Condition, ConditionCheck, Stateful, StatefulAction, Sync, SyncAction};
pub use script::{ScriptCondition, ScriptNode};
pub use set_blackboard::SetBlackboard;
pub use sleep::Sleep;
