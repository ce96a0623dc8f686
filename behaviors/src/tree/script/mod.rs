//! The BehaviorTree.CPP scripting language: the code of `Script` and
//! `ScriptCondition`, and of the pre- and post-conditions.
//!
//! (Being written: the parser and evaluator land in this module.)

use super::value::Value;

/// What a script reads and writes: the blackboard of the node that runs it,
/// and the registered enum names.
pub trait ScriptEnv {
    /// The value of a variable (a blackboard key; `@key` names the root
    /// blackboard). `None` when no entry has that name.
    fn get(&self, name: &str) -> Option<Value>;
    /// Writes a variable. `create` is true for `:=`, which may create the
    /// entry; `=` (create false) fails when the entry does not exist. Fails
    /// too when the entry's type is locked and the value does not convert.
    fn set(&mut self, name: &str, value: Value, create: bool) -> Result<(), String>;
    /// The integer value of a registered enum name, if there is one.
    fn enum_value(&self, name: &str) -> Option<i64>;
}
