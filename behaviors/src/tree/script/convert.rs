//! The conversions BT.CPP's `Any::cast<T>()` makes, which decide what the
//! script operators accept.
//!
//! BT.CPP keeps every integer (and `bool`) as an `int64_t` and every real as a
//! `double`, so [`Value::Bool`] counts as an integer here. The casts are
//! strict where BT.CPP's are: an integer becomes a bool only when it is 0 or
//! 1, a real becomes an integer only when it is whole, an integer becomes a
//! real only when it is exact (|i| < 2^53), and a string never becomes a bool.
//! Strings become numbers the way `std::from_chars` reads them: the longest
//! number at the start of the string (`"3abc"` is 3), no leading space or `+`.

use std::borrow::Cow;

use super::ScriptEnv;
use crate::tree::value::Value;

/// The largest integer a double holds exactly, as BT.CPP's check has it.
const MAX_EXACT_INT: u64 = (1 << f64::MANTISSA_DIGITS) - 1;

/// Whether BT.CPP's `Any::isNumber()` holds: integers, reals and booleans.
pub(crate) fn is_number(value: &Value) -> bool {
    matches!(value, Value::Int(_) | Value::Double(_) | Value::Bool(_))
}

/// Whether the value is a string.
pub(crate) fn is_string(value: &Value) -> bool {
    matches!(value, Value::Str(_))
}

fn no_conversion(value: &Value, target: &str) -> String {
    match value {
        Value::Empty => "the value is empty (not initialized)".to_string(),
        v => format!(
            "no known safe conversion between [{}] and [{target}]",
            v.type_name()
        ),
    }
}

/// `Any::cast<double>()`.
pub(crate) fn to_double(value: &Value) -> Result<f64, String> {
    match value {
        Value::Double(d) => Ok(*d),
        Value::Int(i) if i.unsigned_abs() > MAX_EXACT_INT => Err(format!(
            "loss of precision when converting the large integer {i} to a real"
        )),
        Value::Int(i) => Ok(*i as f64),
        Value::Bool(b) => Ok(f64::from(u8::from(*b))),
        Value::Str(s) => {
            parse_double_prefix(s).ok_or_else(|| format!("the string '{s}' is not a number"))
        }
        v => Err(no_conversion(v, "double")),
    }
}

/// `Any::cast<int64_t>()` of a number.
pub(crate) fn to_int64(value: &Value) -> Result<i64, String> {
    match value {
        Value::Int(i) => Ok(*i),
        Value::Bool(b) => Ok(i64::from(*b)),
        // `i64::MAX as f64` is 2^63, which does not fit: the bound is strict.
        Value::Double(d) if d.fract() == 0.0 && *d >= i64::MIN as f64 && *d < i64::MAX as f64 => {
            Ok(*d as i64)
        }
        Value::Double(d) => Err(format!("the real {d} is not an integer")),
        v => Err(no_conversion(v, "int64_t")),
    }
}

/// `Any::cast<bool>()`: what conditions and `&&`/`||` accept.
pub(crate) fn to_bool(value: &Value) -> Result<bool, String> {
    match value {
        Value::Bool(b) => Ok(*b),
        Value::Int(0) => Ok(false),
        Value::Int(1) => Ok(true),
        Value::Int(i) => Err(format!(
            "implicit casting of the integer {i} to bool is not allowed (only 0 and 1)"
        )),
        // A real converts by truncation: any non-zero value (NaN too) is true.
        Value::Double(d) => Ok(*d != 0.0),
        v => Err(no_conversion(v, "bool")),
    }
}

/// `Any::cast<std::string>()`: reals print as C's `%f` (`2.500000`).
pub(crate) fn to_text(value: &Value) -> Result<Cow<'_, str>, String> {
    match value {
        Value::Str(s) => Ok(Cow::Borrowed(s)),
        Value::Int(i) => Ok(Cow::Owned(i.to_string())),
        Value::Bool(b) => Ok(Cow::Borrowed(if *b { "1" } else { "0" })),
        Value::Double(d) => Ok(Cow::Owned(format_double(*d))),
        v => Err(no_conversion(v, "std::string")),
    }
}

/// `std::to_string(double)`, which is `printf("%f")`.
pub(crate) fn format_double(d: f64) -> String {
    if d.is_nan() {
        if d.is_sign_negative() { "-nan" } else { "nan" }.to_string()
    } else if d.is_infinite() {
        if d < 0.0 { "-inf" } else { "inf" }.to_string()
    } else {
        format!("{d:.6}")
    }
}

/// BT.CPP's `StringToDouble`: `true` and `false`, then enum names, then a
/// number; used where a string meets a number.
pub(crate) fn string_to_double(text: &str, env: &dyn ScriptEnv) -> Result<f64, String> {
    match text {
        "true" => Ok(1.0),
        "false" => Ok(0.0),
        _ => match env.enum_value(text) {
            Some(v) => Ok(v as f64),
            None => parse_double_prefix(text).ok_or_else(|| {
                format!("the string '{text}' is not a number, true, false or an enum name")
            }),
        },
    }
}

/// `std::from_chars` for a double in general format: the longest number at
/// the start of `text`, `None` when there is none or it is out of range.
pub(crate) fn parse_double_prefix(text: &str) -> Option<f64> {
    let bytes = text.as_bytes();
    let negative = bytes.first() == Some(&b'-');
    let mut i = usize::from(negative);
    let starts_with = |word: &[u8]| {
        bytes
            .get(i..i + word.len())
            .is_some_and(|b| b.eq_ignore_ascii_case(word))
    };
    // "inf", "infinity", "nan" and "nan(...)" all read from their first letters.
    let special = if starts_with(b"inf") {
        Some(f64::INFINITY)
    } else if starts_with(b"nan") {
        Some(f64::NAN)
    } else {
        None
    };
    if let Some(value) = special {
        return Some(if negative { -value } else { value });
    }
    let mut digits = 0;
    let mut nonzero = false;
    while i < bytes.len() && bytes[i].is_ascii_digit() {
        nonzero |= bytes[i] != b'0';
        digits += 1;
        i += 1;
    }
    if i < bytes.len() && bytes[i] == b'.' {
        i += 1;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            nonzero |= bytes[i] != b'0';
            digits += 1;
            i += 1;
        }
    }
    if digits == 0 {
        return None;
    }
    if i < bytes.len() && matches!(bytes[i], b'e' | b'E') {
        let mut j = i + 1;
        if j < bytes.len() && matches!(bytes[j], b'+' | b'-') {
            j += 1;
        }
        if j < bytes.len() && bytes[j].is_ascii_digit() {
            while j < bytes.len() && bytes[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    let value: f64 = text[..i].parse().ok()?;
    // from_chars reports overflow and underflow as out of range.
    if value.is_infinite() || (value == 0.0 && nonzero) {
        return None;
    }
    Some(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strings_read_like_from_chars() {
        assert_eq!(parse_double_prefix("3"), Some(3.0));
        assert_eq!(parse_double_prefix("3abc"), Some(3.0));
        assert_eq!(parse_double_prefix("-2.5e1x"), Some(-25.0));
        assert_eq!(parse_double_prefix("1e"), Some(1.0));
        assert_eq!(parse_double_prefix(".5"), Some(0.5));
        assert_eq!(parse_double_prefix("5."), Some(5.0));
        assert_eq!(parse_double_prefix("0x10"), Some(0.0));
        assert_eq!(parse_double_prefix("inf"), Some(f64::INFINITY));
        assert!(parse_double_prefix("nan").unwrap().is_nan());
        for bad in ["", " 3", "+3", ".", "-", "abc", "1e999", "1e-999"] {
            assert_eq!(parse_double_prefix(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn casts_are_as_strict_as_bt_cpp() {
        assert_eq!(to_bool(&Value::Int(1)), Ok(true));
        assert!(to_bool(&Value::Int(2)).is_err());
        assert_eq!(to_bool(&Value::Double(2.0)), Ok(true));
        assert!(to_bool(&Value::str("true")).is_err());
        assert_eq!(to_int64(&Value::Double(3.0)), Ok(3));
        assert!(to_int64(&Value::Double(3.5)).is_err());
        assert!(to_int64(&Value::Double(9.3e18)).is_err());
        assert!(to_double(&Value::Int(1 << 53)).is_err());
        assert_eq!(
            to_double(&Value::Int((1 << 53) - 1)),
            Ok(9007199254740991.0)
        );
    }

    #[test]
    fn reals_print_like_printf_f() {
        assert_eq!(format_double(2.5), "2.500000");
        assert_eq!(format_double(-0.1 - 0.2), "-0.300000");
        assert_eq!(format_double(1e20), "100000000000000000000.000000");
        assert_eq!(format_double(f64::NEG_INFINITY), "-inf");
    }
}
