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
/// The language and its rules are BT.CPP 4.x's:
///
/// - Statements are separated by `;` (any number). Literals: integers
///   (`42`, `0x2A`), reals (`4.2`, `4e2`), single-quoted strings without
///   escapes, `true` and `false` (which are the reals 1.0 and 0.0). Names
///   are `[A-Za-z_@][A-Za-z0-9_]*`; an enum name wins over a blackboard key.
/// - Operators, loosest first: assignment `:= = += -= *= /=`, ternary
///   `? :`, `||`, `&&`, comparisons (chained: `a < b < c`), `| ^`, `&`,
///   `+ - ..`, `* /`, prefix `- ! ~`. There are no `and`/`or`/`not` words.
/// - Every computed number is a real: `5 / 2` is 2.5, comparisons and logic
///   give 1.0 or 0.0, dividing by zero is an infinity, not an error. `&&`
///   and `||` evaluate both sides.
/// - `:=` creates a missing entry; `=` and the compound operators need it to
///   exist. An entry that holds a value keeps its type (`x := 3; x := 4.5`
///   is an error); a string written to a number entry is read as a number.
/// - Runtime errors: a missing variable, an empty operand, types an operator
///   does not take (`'a' - 1`; `'abc' < 1`, as a string meeting a number
///   must read as one), a non-integer operand of a bitwise operator, an
///   integer other than 0 or 1 in `&&`/`||`, and writes the entry's type
///   refuses.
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
