//! Assignments (`:= = += -= *= /=`) with BT.CPP 4.x's rules.
//!
//! - `:=` on a missing entry creates it, empty, *before* the right side runs
//!   (so `x := x + 1` on a new `x` fails with "not initialized", and the
//!   empty entry stays if the right side fails). `=` and the compound
//!   operators fail when the entry does not exist.
//! - An empty entry takes the value as it is (the engine's port type may
//!   still convert it). An entry that holds a value keeps its type: the new
//!   value is converted into it as BT.CPP's `Any::copyInto` does. So after
//!   `x := 3`, `x := 4.0` stores the integer 4 and `x := 4.5` is an error; a
//!   number into a string entry is an error.
//! - A string assigned to an entry holding a number is read as a number
//!   (`true`, `false`, an enum name, or digits) and stored as a real.
//! - Compound operators compute in reals and convert back into the entry's
//!   type (`x += 1` keeps an integer `x` an integer; `x /= 2` on an odd
//!   integer is an error). `+=` with a string appends to a string entry.
//! - The result of an assignment is the entry's value after it.

use super::ast::{AssignOp, Expr};
use super::convert::{is_number, string_to_double, to_double, to_int64};
use super::error::ScriptError;
use super::eval::{eval, not_initialized};
use super::ScriptEnv;
use crate::tree::value::Value;

/// Runs `target op value`.
pub(crate) fn assign(
    op: AssignOp,
    offset: usize,
    target: &Expr,
    value: &Expr,
    env: &mut dyn ScriptEnv,
) -> Result<Value, ScriptError> {
    let symbol = op.symbol();
    let Expr::Name { name, .. } = target else {
        return Err(ScriptError::new(
            offset,
            format!("the left operand of [{symbol}] is not a blackboard entry: expected a variable name"),
        ));
    };
    let name: &str = name;
    let write_error = |e: String| {
        ScriptError::new(
            offset,
            format!("error assigning a value to the entry [{name}]: {e}"),
        )
    };
    if env.get(name).is_none() {
        if op != AssignOp::Create {
            return Err(ScriptError::new(
                offset,
                format!(
                    "the blackboard entry [{name}] doesn't exist yet; to create it, use the operator [:=] instead of [{symbol}]"
                ),
            ));
        }
        env.set(name, Value::Empty, true).map_err(write_error)?;
    }
    let rhs = eval(value, env)?;
    if rhs.is_empty() {
        return Err(not_initialized(offset, "right", symbol));
    }
    let current = env.get(name).unwrap_or_default();
    let new = match op {
        AssignOp::Create | AssignOp::Existing => replace(&current, rhs, env),
        _ => compound(op, offset, &current, &rhs)?,
    }
    .map_err(write_error)?;
    env.set(name, new.clone(), op == AssignOp::Create)
        .map_err(write_error)?;
    Ok(env.get(name).unwrap_or(new))
}

/// The value `=` and `:=` store in an entry that holds `current`.
fn replace(current: &Value, value: Value, env: &dyn ScriptEnv) -> Result<Value, String> {
    match (current, &value) {
        (Value::Empty, _) => Ok(value),
        (c, Value::Str(s)) if is_number(c) => string_to_double(s, env)
            .map(Value::Double)
            .map_err(|e| format!("the entry holds a {}, and {e}", c.type_name())),
        // A task-layer type may know how to read a string: the engine decides.
        (Value::Custom(_), Value::Str(_)) => Ok(value),
        _ => copy_into(current, &value),
    }
}

/// BT.CPP's `Any::copyInto`: `value` converted to the type of `current`.
pub(crate) fn copy_into(current: &Value, value: &Value) -> Result<Value, String> {
    let converted = match (current, value) {
        (Value::Empty, v)
        | (Value::Int(_), v @ Value::Int(_))
        | (Value::Double(_), v @ Value::Double(_))
        | (Value::Bool(_), v @ Value::Bool(_))
        | (Value::Str(_), v @ Value::Str(_)) => Ok(v.clone()),
        (Value::Custom(a), Value::Custom(b)) if a.type_name == b.type_name => Ok(value.clone()),
        (Value::Int(_), v) if is_number(v) => to_int64(v).map(Value::Int),
        (Value::Double(_), v) if is_number(v) => to_double(v).map(Value::Double),
        (Value::Bool(_), v) if is_number(v) => match to_int64(v) {
            Ok(0) => Ok(Value::Bool(false)),
            Ok(1) => Ok(Value::Bool(true)),
            Ok(i) => Err(format!("{i} is not 0 or 1")),
            Err(e) => Err(e),
        },
        _ => Err(String::new()),
    };
    converted.map_err(|detail| {
        let mut message = format!(
            "a {} can't be converted to the entry's type [{}]",
            value.type_name(),
            current.type_name()
        );
        if !detail.is_empty() {
            message.push_str(": ");
            message.push_str(&detail);
        }
        message
    })
}

/// The value `+= -= *= /=` store.
fn compound(
    op: AssignOp,
    offset: usize,
    current: &Value,
    value: &Value,
) -> Result<Result<Value, String>, ScriptError> {
    let symbol = op.symbol();
    if current.is_empty() {
        return Err(not_initialized(offset, "left", symbol));
    }
    if is_number(value) {
        if !is_number(current) {
            return Err(ScriptError::new(
                offset,
                format!(
                    "the operator [{symbol}] can't be used with an entry of the non-numeric type [{}]",
                    current.type_name()
                ),
            ));
        }
        let fail = |e: String| ScriptError::new(offset, e);
        let l = to_double(current).map_err(fail)?;
        let r = to_double(value).map_err(fail)?;
        let result = match op {
            AssignOp::Add => l + r,
            AssignOp::Sub => l - r,
            AssignOp::Mul => l * r,
            _ => l / r,
        };
        return Ok(copy_into(current, &Value::Double(result)));
    }
    if let Value::Str(appended) = value {
        if op != AssignOp::Add {
            return Err(ScriptError::new(
                offset,
                format!("the operator [{symbol}] is not supported for strings"),
            ));
        }
        let Value::Str(existing) = current else {
            return Ok(Err(format!(
                "a string can't be appended to a {}",
                current.type_name()
            )));
        };
        let mut joined = String::with_capacity(existing.len() + appended.len());
        joined.push_str(existing);
        joined.push_str(appended);
        return Ok(Ok(Value::from(joined)));
    }
    // BT.CPP leaves the entry as it is for any other right operand.
    Ok(Ok(current.clone()))
}
