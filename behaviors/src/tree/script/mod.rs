//! The BehaviorTree.CPP 4.x scripting language: the code of `Script` and
//! `ScriptCondition`, and of the pre- and post-conditions (`_skipIf`,
//! `_successIf`, `_failureIf`, `_while`, `_onSuccess`, `_onFailure`,
//! `_onHalted`, `_post`). [`Script::parse`] reads the source once;
//! [`Script::eval`] runs it against a [`ScriptEnv`], with BT.CPP's rules for
//! types, conversions and errors (see the `eval` and `assign` modules' docs).

mod assign;
mod ast;
mod convert;
mod error;
mod eval;
mod lexer;
mod parser;
mod program;

pub use error::ScriptError;
pub use program::Script;

use super::value::Value;

/// What a script reads and writes: the blackboard of the node that runs it,
/// and the registered enum names.
///
/// The script applies BT.CPP's operator rules itself, including converting an
/// assigned value into the type the entry already holds (`Any::copyInto`);
/// the environment only stores, and applies its own port-type lock.
pub trait ScriptEnv {
    /// The value of a variable (a blackboard key; `@key` names the root
    /// blackboard). `None` when no entry has that name; `Some(Value::Empty)`
    /// for an entry that exists but holds no value yet.
    fn get(&self, name: &str) -> Option<Value>;
    /// Writes a variable. `create` is true for `:=`, which may create the
    /// entry; `=` (create false) fails when the entry does not exist. Fails
    /// too when the entry's type is locked and the value does not convert.
    ///
    /// `:=` on a missing entry first calls `set(name, Value::Empty, true)`,
    /// which must create the entry without a value (BT.CPP creates it before
    /// evaluating the right side), then sets the value.
    fn set(&mut self, name: &str, value: Value, create: bool) -> Result<(), String>;
    /// The integer value of a registered enum name, if there is one.
    fn enum_value(&self, name: &str) -> Option<i64>;
}
