//! Evaluates expressions with BT.CPP 4.x's rules (`scripting/operators.hpp`).
//!
//! The rules the engine and tree authors meet:
//!
//! - Arithmetic (`+ - * /`), unary `-`, `!`, `~`, bitwise operators,
//!   comparisons, `&&` and `||` all give reals ([`Value::Double`]); a
//!   comparison or logic result is 1.0 or 0.0. Division is real (`5/2` is
//!   2.5) and dividing by zero gives an infinity or NaN, not an error.
//! - Both sides of every binary operator are evaluated: `&&` and `||` do not
//!   short-circuit. A comparison chain stops at the first link that fails.
//! - `+` adds numbers or joins two strings; `..` joins strings with strings or
//!   numbers (an integer prints as `3`, a real as `3.000000`); `..` between
//!   two numbers gives an empty value.
//! - `&&` and `||` need operands that cast to bool: a real (non-zero is true)
//!   or the integers 0 and 1. Bitwise operators need whole numbers.
//! - `==` and `!=` on numbers allow an error of `f32::EPSILON`; strings
//!   compare byte-wise; a string compared with a number is read as a number
//!   (`true`, `false`, an enum name, or digits), and anything else mixed is
//!   an error.
//! - A name is looked up among the enums first, then on the blackboard; an
//!   enum value is a real. A missing variable is an error; an entry without a
//!   value is "not initialized" when an operator uses it.
//! - The ternary condition is read as a real: a string condition must hold a
//!   number.

use std::cmp::Ordering;

use super::assign::assign;
use super::ast::{BinaryOp, CompareLink, CompareOp, Expr, UnaryOp};
use super::convert::{
    is_number, is_string, string_to_double, to_bool, to_double, to_int64, to_text,
};
use super::error::ScriptError;
use super::ScriptEnv;
use crate::tree::value::Value;

/// The tolerance of `==` and `!=` between numbers (BT.CPP uses float epsilon).
const EQUALITY_TOLERANCE: f64 = f32::EPSILON as f64;

/// Evaluates one expression.
pub(crate) fn eval(expr: &Expr, env: &mut dyn ScriptEnv) -> Result<Value, ScriptError> {
    match expr {
        Expr::Literal { value, .. } => Ok(value.clone()),
        Expr::Name { name, offset } => lookup(name, *offset, env),
        Expr::Unary {
            op,
            offset,
            operand,
        } => {
            let value = eval(operand, env)?;
            unary(*op, *offset, &value)
        }
        Expr::Binary {
            op,
            offset,
            lhs,
            rhs,
        } => {
            let left = eval(lhs, env)?;
            let right = eval(rhs, env)?;
            binary(*op, *offset, &left, &right)
        }
        Expr::Compare { first, links } => compare(first, links, env),
        Expr::Ternary {
            offset,
            condition,
            then,
            otherwise,
        } => {
            let value = eval(condition, env)?;
            let truth = to_double(&value).map_err(|e| {
                ScriptError::new(
                    *offset,
                    format!("the condition of [?] is not a number: {e}"),
                )
            })?;
            eval(if truth != 0.0 { then } else { otherwise }, env)
        }
        Expr::Assign {
            op,
            offset,
            target,
            value,
        } => assign(*op, *offset, target, value, env),
    }
}

fn lookup(name: &str, offset: usize, env: &dyn ScriptEnv) -> Result<Value, ScriptError> {
    if let Some(v) = env.enum_value(name) {
        return Ok(Value::Double(v as f64));
    }
    env.get(name).ok_or_else(|| {
        ScriptError::new(
            offset,
            format!("variable not found: [{name}] is neither a blackboard entry nor an enum"),
        )
    })
}

/// BT.CPP's "The left operand of the operator [+] is not initialized".
pub(crate) fn not_initialized(offset: usize, side: &str, op: &str) -> ScriptError {
    ScriptError::new(
        offset,
        format!("the {side} operand of the operator [{op}] is not initialized"),
    )
}

fn unary(op: UnaryOp, offset: usize, value: &Value) -> Result<Value, ScriptError> {
    let fail = |message: String| ScriptError::new(offset, message);
    if is_number(value) {
        let v = to_double(value).map_err(fail)?;
        return Ok(Value::Double(match op {
            UnaryOp::Negate => -v,
            UnaryOp::Complement => {
                if !(-(2f64.powi(63))..=2f64.powi(63)).contains(&v) {
                    return Err(fail(format!(
                        "the operand {v} of [~] is out of range for a bitwise operation"
                    )));
                }
                !(v as i64) as f64
            }
            UnaryOp::Not => {
                if v != 0.0 {
                    0.0
                } else {
                    1.0
                }
            }
        }));
    }
    Err(fail(match value {
        Value::Empty => format!(
            "the operand of the operator [{}] is not initialized",
            op.symbol()
        ),
        v => format!(
            "the operator [{}] cannot be applied to a {}",
            op.symbol(),
            v.type_name()
        ),
    }))
}

fn binary(op: BinaryOp, offset: usize, left: &Value, right: &Value) -> Result<Value, ScriptError> {
    let symbol = op.symbol();
    if left.is_empty() {
        return Err(not_initialized(offset, "left", symbol));
    }
    if right.is_empty() {
        return Err(not_initialized(offset, "right", symbol));
    }
    let fail = |message: String| ScriptError::new(offset, message);
    if is_number(left) && is_number(right) {
        let l = to_double(left).map_err(fail)?;
        let r = to_double(right).map_err(fail)?;
        return Ok(match op {
            BinaryOp::Add => Value::Double(l + r),
            BinaryOp::Sub => Value::Double(l - r),
            BinaryOp::Mul => Value::Double(l * r),
            BinaryOp::Div => Value::Double(l / r),
            // BT.CPP falls through to an empty value for `number .. number`.
            BinaryOp::Concat => Value::Empty,
            BinaryOp::BitAnd | BinaryOp::BitOr | BinaryOp::BitXor => {
                let (l, r) = match (to_int64(left), to_int64(right)) {
                    (Ok(l), Ok(r)) => (l, r),
                    (Err(e), _) | (_, Err(e)) => {
                        return Err(fail(format!(
                            "binary operators are not allowed if one of the operands is not an integer: {e}"
                        )))
                    }
                };
                let bits = match op {
                    BinaryOp::BitAnd => l & r,
                    BinaryOp::BitOr => l | r,
                    _ => l ^ r,
                };
                Value::Double(bits as f64)
            }
            BinaryOp::And | BinaryOp::Or => {
                let (l, r) = match (to_bool(left), to_bool(right)) {
                    (Ok(l), Ok(r)) => (l, r),
                    (Err(e), _) | (_, Err(e)) => {
                        return Err(fail(format!(
                            "logic operators are not allowed if one of the operands is not castable to bool: {e}"
                        )))
                    }
                };
                let truth = if op == BinaryOp::And { l && r } else { l || r };
                Value::Double(if truth { 1.0 } else { 0.0 })
            }
        });
    }
    let joins = match op {
        BinaryOp::Add => is_string(left) && is_string(right),
        BinaryOp::Concat => {
            (is_string(left) || is_number(left)) && (is_string(right) || is_number(right))
        }
        _ => false,
    };
    if joins {
        let l = to_text(left).map_err(fail)?;
        let r = to_text(right).map_err(fail)?;
        let mut joined = String::with_capacity(l.len() + r.len());
        joined.push_str(&l);
        joined.push_str(&r);
        return Ok(Value::from(joined));
    }
    Err(fail(format!(
        "operation not permitted: [{symbol}] between a {} and a {}",
        left.type_name(),
        right.type_name()
    )))
}

/// Whether `l op r` holds. BT.CPP writes `a < b` as "not `a >= b`", so an
/// unordered pair (a NaN) satisfies every ordering comparison.
fn holds<T: PartialOrd>(l: &T, r: &T, op: CompareOp, same: bool) -> bool {
    let order = l.partial_cmp(r);
    match op {
        CompareOp::Eq => same,
        CompareOp::Ne => !same,
        CompareOp::Lt => !matches!(order, Some(Ordering::Greater | Ordering::Equal)),
        CompareOp::Gt => !matches!(order, Some(Ordering::Less | Ordering::Equal)),
        CompareOp::Le => order != Some(Ordering::Greater),
        CompareOp::Ge => order != Some(Ordering::Less),
    }
}

fn compare_numbers(l: f64, r: f64, op: CompareOp) -> bool {
    holds(&l, &r, op, (l - r).abs() <= EQUALITY_TOLERANCE)
}

fn compare(
    first: &Expr,
    links: &[CompareLink],
    env: &mut dyn ScriptEnv,
) -> Result<Value, ScriptError> {
    let mut left = eval(first, env)?;
    for link in links {
        let right = eval(&link.rhs, env)?;
        let symbol = link.op.symbol();
        if left.is_empty() {
            return Err(not_initialized(link.offset, "left", symbol));
        }
        if right.is_empty() {
            return Err(not_initialized(link.offset, "right", symbol));
        }
        let fail = |message: String| ScriptError::new(link.offset, message);
        let ok = match (&left, &right) {
            (Value::Str(l), Value::Str(r)) => holds(l, r, link.op, l == r),
            (Value::Str(l), r) if is_number(r) => compare_numbers(
                string_to_double(l, env).map_err(fail)?,
                to_double(r).map_err(fail)?,
                link.op,
            ),
            (l, Value::Str(r)) if is_number(l) => compare_numbers(
                to_double(l).map_err(fail)?,
                string_to_double(r, env).map_err(fail)?,
                link.op,
            ),
            (l, r) if is_number(l) && is_number(r) => compare_numbers(
                to_double(l).map_err(fail)?,
                to_double(r).map_err(fail)?,
                link.op,
            ),
            (l, r) => {
                return Err(fail(format!(
                "can't mix different types in a comparison: left operand [{}], right operand [{}]",
                l.type_name(),
                r.type_name()
            )))
            }
        };
        if !ok {
            return Ok(Value::Double(0.0));
        }
        left = right;
    }
    Ok(Value::Double(1.0))
}
