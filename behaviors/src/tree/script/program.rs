//! A parsed script, ready to run against a blackboard.

use std::sync::Arc;

use super::ast::Expr;
use super::convert::to_bool;
use super::error::ScriptError;
use super::eval::eval;
use super::parser::parse;
use super::ScriptEnv;
use crate::tree::value::Value;

/// A parsed script: the code of a `Script` or `ScriptCondition` node, or of a
/// pre- or post-condition attribute.
///
/// Parse once when the tree is built, run on every tick. Cloning is cheap
/// (the statements are shared). Evaluating a script whose literals and
/// variables are numbers and booleans does not allocate.
///
/// ```
/// use handsight_behaviors::tree::script::Script;
/// let script = Script::parse("x := 3; y := x * 2; y > 5").unwrap();
/// assert_eq!(script.source(), "x := 3; y := x * 2; y > 5");
/// ```
#[derive(Clone, Debug)]
pub struct Script {
    source: Arc<str>,
    statements: Arc<[Expr]>,
}

impl Script {
    /// Parses `source`; the error says what was expected and at which byte.
    /// A script with no statement (empty or only whitespace) is an error, as
    /// in BT.CPP.
    pub fn parse(source: &str) -> Result<Script, ScriptError> {
        let statements = parse(source)?;
        Ok(Script {
            source: Arc::from(source),
            statements: statements.into(),
        })
    }

    /// The text the script was parsed from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Runs every statement in order; returns the value of the last one. The
    /// first statement that fails stops the script (earlier writes stay).
    pub fn eval(&self, env: &mut dyn ScriptEnv) -> Result<Value, ScriptError> {
        let mut result = Value::Empty;
        for statement in self.statements.iter() {
            result = eval(statement, env)?;
        }
        Ok(result)
    }

    /// [`Script::eval`], then converts the result to a boolean as BT.CPP's
    /// `Any::cast<bool>()` does for conditions: a real is true when non-zero,
    /// an integer must be 0 or 1, and a string or an empty value is an error.
    pub fn eval_bool(&self, env: &mut dyn ScriptEnv) -> Result<bool, ScriptError> {
        let value = self.eval(env)?;
        to_bool(&value).map_err(|e| {
            let offset = self.statements.last().map_or(0, Expr::offset);
            ScriptError::new(offset, format!("the script's result is not a boolean: {e}"))
        })
    }
}

impl std::fmt::Display for Script {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.source)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send_sync_clone<T: Send + Sync + Clone + std::fmt::Debug>() {}

    #[test]
    fn script_is_shareable() {
        assert_send_sync_clone::<Script>();
    }
}
