//! Values held by the blackboard and passed through ports, and the types a
//! port may declare.
//!
//! BehaviorTree.CPP stores a type-erased `Any`; handsight stores a [`Value`],
//! whose variants cover what the XML and the scripting language can express
//! (booleans, integers, reals, strings) plus [`CustomValue`] for the task
//! layer's own types (poses, percepts). Cloning a value never allocates:
//! strings and custom values are reference counted.

use std::any::{Any, TypeId};
use std::fmt;
use std::sync::Arc;

/// A value on the blackboard or in a port.
#[derive(Clone, Debug, Default)]
pub enum Value {
    /// No value yet (an entry declared by a port but never written).
    #[default]
    Empty,
    /// A boolean.
    Bool(bool),
    /// A signed integer (BT.CPP's `int`, `int64_t`, enum values).
    Int(i64),
    /// A real number (BT.CPP's `double`).
    Double(f64),
    /// A string.
    Str(Arc<str>),
    /// A value of a type that the task layer defines.
    Custom(CustomValue),
}

impl Value {
    /// A string value.
    pub fn str(s: &str) -> Self {
        Value::Str(Arc::from(s))
    }

    /// Whether this is [`Value::Empty`].
    pub fn is_empty(&self) -> bool {
        matches!(self, Value::Empty)
    }

    /// Whether this is a number (integer or real; booleans count, as in BT.CPP).
    pub fn is_number(&self) -> bool {
        matches!(self, Value::Int(_) | Value::Double(_) | Value::Bool(_))
    }

    /// The number this value holds, as a real, if it holds one.
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            Value::Int(i) => Some(i as f64),
            Value::Double(d) => Some(d),
            Value::Bool(b) => Some(if b { 1.0 } else { 0.0 }),
            _ => None,
        }
    }

    /// The name of this value's type, as BT.CPP and Groot2 spell it.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Empty => "empty",
            Value::Bool(_) => "bool",
            Value::Int(_) => "int",
            Value::Double(_) => "double",
            Value::Str(_) => "std::string",
            Value::Custom(c) => c.type_name,
        }
    }

    /// Converts to a boolean the way BT.CPP's `Any::cast<bool>()` does:
    /// numbers are true when non-zero, strings `true`/`false`/`1`/`0`.
    pub fn to_bool(&self) -> Result<bool, String> {
        match self {
            Value::Bool(b) => Ok(*b),
            Value::Int(i) => Ok(*i != 0),
            Value::Double(d) => Ok(*d != 0.0),
            Value::Str(s) => parse_bool(s),
            Value::Empty => Err("the value is empty".to_string()),
            Value::Custom(c) => Err(format!("a {} is not a boolean", c.type_name)),
        }
    }
}

impl PartialEq for Value {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Value::Empty, Value::Empty) => true,
            (Value::Str(a), Value::Str(b)) => a == b,
            (Value::Custom(a), Value::Custom(b)) => Arc::ptr_eq(&a.value, &b.value),
            (a, b) => match (a.as_f64(), b.as_f64()) {
                (Some(x), Some(y)) => x == y,
                _ => false,
            },
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Empty => f.write_str(""),
            Value::Bool(b) => write!(f, "{b}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Double(d) => write!(f, "{d}"),
            Value::Str(s) => f.write_str(s),
            Value::Custom(c) => write!(f, "<{}>", c.type_name),
        }
    }
}

impl From<bool> for Value {
    fn from(v: bool) -> Self {
        Value::Bool(v)
    }
}
impl From<i64> for Value {
    fn from(v: i64) -> Self {
        Value::Int(v)
    }
}
impl From<i32> for Value {
    fn from(v: i32) -> Self {
        Value::Int(v.into())
    }
}
impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Value::Double(v)
    }
}
impl From<&str> for Value {
    fn from(v: &str) -> Self {
        Value::str(v)
    }
}
impl From<String> for Value {
    fn from(v: String) -> Self {
        Value::Str(Arc::from(v))
    }
}

/// A value of a task-layer type, shared by reference count.
#[derive(Clone)]
pub struct CustomValue {
    /// The type's name, as it appears in `TreeNodesModel` and errors.
    pub type_name: &'static str,
    /// The value itself.
    pub value: Arc<dyn Any + Send + Sync>,
}

impl CustomValue {
    /// Wraps a value of a task-layer type.
    pub fn new<T: Any + Send + Sync>(type_name: &'static str, value: T) -> Self {
        Self {
            type_name,
            value: Arc::new(value),
        }
    }

    /// The wrapped value, if it has type `T`.
    pub fn downcast_ref<T: Any>(&self) -> Option<&T> {
        self.value.downcast_ref::<T>()
    }
}

impl fmt::Debug for CustomValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "CustomValue<{}>", self.type_name)
    }
}

/// The type a port declares, or a blackboard entry is locked to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PortType {
    /// Anything: the entry takes the type of its first typed write.
    Any,
    /// `bool`.
    Bool,
    /// A signed integer.
    Int,
    /// A non-negative integer (BT.CPP's `unsigned`, e.g. milliseconds).
    UInt,
    /// A real number.
    Double,
    /// A string.
    String,
    /// A task-layer type.
    Custom {
        /// The type's name.
        name: &'static str,
        /// The Rust type, to check writes.
        id: TypeId,
    },
}

impl PortType {
    /// The name Groot2 and BT.CPP's `TreeNodesModel` use for this type.
    pub fn name(&self) -> &'static str {
        match self {
            PortType::Any => "BT::AnyTypeAllowed",
            PortType::Bool => "bool",
            PortType::Int => "int",
            PortType::UInt => "unsigned int",
            PortType::Double => "double",
            PortType::String => "std::string",
            PortType::Custom { name, .. } => name,
        }
    }

    /// Whether values of this type are strongly typed (everything but `Any`).
    pub fn is_strongly_typed(&self) -> bool {
        !matches!(self, PortType::Any)
    }

    /// Parses a string literal (from XML or a `SetBlackboard`) into this type,
    /// as BT.CPP's `convertFromString` does.
    pub fn parse(&self, text: &str) -> Result<Value, String> {
        let t = text.trim();
        match self {
            PortType::Any | PortType::String => Ok(Value::str(text)),
            PortType::Bool => parse_bool(t).map(Value::Bool),
            PortType::Int => parse_int(t).map(Value::Int),
            PortType::UInt => match parse_int(t)? {
                i if i < 0 => Err(format!("'{text}' is negative; expected 0 or more")),
                i => Ok(Value::Int(i)),
            },
            PortType::Double => t
                .parse::<f64>()
                .map(Value::Double)
                .map_err(|_| format!("'{text}' is not a real number")),
            PortType::Custom { name, .. } => Err(format!(
                "a string cannot be converted to the custom type {name}"
            )),
        }
    }

    /// Converts `value` to this type if the conversion is safe: numbers to
    /// numbers without loss, strings parsed. Returns the converted value.
    pub fn coerce(&self, value: &Value) -> Result<Value, String> {
        match (self, value) {
            (PortType::Any, v) => Ok(v.clone()),
            (_, Value::Empty) => Ok(Value::Empty),
            (_, Value::Str(s)) if !matches!(self, PortType::String) => self.parse(s),
            (PortType::String, Value::Str(_)) => Ok(value.clone()),
            (PortType::String, Value::Custom(c)) => Err(format!(
                "a {} cannot be stored in a std::string entry",
                c.type_name
            )),
            (PortType::String, v) => Ok(Value::from(v.to_string())),
            (PortType::Bool, Value::Bool(_)) => Ok(value.clone()),
            (PortType::Bool, v) => match v.as_f64() {
                Some(x) if x == 0.0 || x == 1.0 => Ok(Value::Bool(x == 1.0)),
                _ => Err(format!("{v} is not a boolean")),
            },
            (PortType::Int | PortType::UInt, v) => {
                let x = v
                    .as_f64()
                    .ok_or_else(|| format!("a {} is not a number", v.type_name()))?;
                let lower = if *self == PortType::UInt {
                    0.0
                } else {
                    -9.2e18
                };
                if x.fract() != 0.0 || !(lower..=9.2e18).contains(&x) {
                    return Err(format!("{v} does not fit an {} without loss", self.name()));
                }
                match v {
                    Value::Int(i) => Ok(Value::Int(*i)),
                    _ => Ok(Value::Int(x as i64)),
                }
            }
            (PortType::Double, v) => v
                .as_f64()
                .map(Value::Double)
                .ok_or_else(|| format!("a {} is not a number", v.type_name())),
            (PortType::Custom { name, .. }, Value::Custom(c)) if c.type_name == *name => {
                Ok(value.clone())
            }
            (PortType::Custom { name, .. }, v) => {
                Err(format!("a {} is not a {name}", v.type_name()))
            }
        }
    }
}

fn parse_bool(t: &str) -> Result<bool, String> {
    match t {
        "true" | "TRUE" | "True" | "1" => Ok(true),
        "false" | "FALSE" | "False" | "0" => Ok(false),
        _ => Err(format!("'{t}' is not a boolean (true, false, 1 or 0)")),
    }
}

fn parse_int(t: &str) -> Result<i64, String> {
    if let Some(hex) = t.strip_prefix("0x").or_else(|| t.strip_prefix("0X")) {
        return i64::from_str_radix(hex, 16).map_err(|_| format!("'{t}' is not an integer"));
    }
    t.parse::<i64>()
        .map_err(|_| format!("'{t}' is not an integer"))
}

/// A Rust type that can pass through a port.
pub trait PortValue: Sized {
    /// The declared type of ports of this Rust type.
    fn port_type() -> PortType;
    /// Reads the value out of a [`Value`] already coerced to [`Self::port_type`].
    fn from_value(value: &Value) -> Result<Self, String>;
    /// Wraps the value.
    fn into_value(self) -> Value;
}

macro_rules! int_port_value {
    ($($t:ty => $pt:expr),*) => {$(
        impl PortValue for $t {
            fn port_type() -> PortType {
                $pt
            }
            fn from_value(value: &Value) -> Result<Self, String> {
                match $pt.coerce(value)? {
                    Value::Int(i) => <$t>::try_from(i)
                        .map_err(|_| format!("{i} is out of range for {}", stringify!($t))),
                    v => Err(format!("a {} is not an integer", v.type_name())),
                }
            }
            fn into_value(self) -> Value {
                Value::Int(self as i64)
            }
        }
    )*};
}
int_port_value!(i64 => PortType::Int, i32 => PortType::Int, u32 => PortType::UInt,
    u64 => PortType::UInt, usize => PortType::UInt);

impl PortValue for f64 {
    fn port_type() -> PortType {
        PortType::Double
    }
    fn from_value(value: &Value) -> Result<Self, String> {
        PortType::Double
            .coerce(value)?
            .as_f64()
            .ok_or_else(|| format!("a {} is not a number", value.type_name()))
    }
    fn into_value(self) -> Value {
        Value::Double(self)
    }
}

impl PortValue for bool {
    fn port_type() -> PortType {
        PortType::Bool
    }
    fn from_value(value: &Value) -> Result<Self, String> {
        value.to_bool()
    }
    fn into_value(self) -> Value {
        Value::Bool(self)
    }
}

impl PortValue for String {
    fn port_type() -> PortType {
        PortType::String
    }
    fn from_value(value: &Value) -> Result<Self, String> {
        match value {
            Value::Str(s) => Ok(s.to_string()),
            Value::Empty => Err("the value is empty".to_string()),
            v => Ok(v.to_string()),
        }
    }
    fn into_value(self) -> Value {
        Value::from(self)
    }
}

impl PortValue for Arc<str> {
    fn port_type() -> PortType {
        PortType::String
    }
    fn from_value(value: &Value) -> Result<Self, String> {
        match value {
            Value::Str(s) => Ok(s.clone()),
            Value::Empty => Err("the value is empty".to_string()),
            v => Ok(Arc::from(v.to_string())),
        }
    }
    fn into_value(self) -> Value {
        Value::Str(self)
    }
}

impl PortValue for Value {
    fn port_type() -> PortType {
        PortType::Any
    }
    fn from_value(value: &Value) -> Result<Self, String> {
        Ok(value.clone())
    }
    fn into_value(self) -> Value {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn string_literals_convert_to_declared_types() {
        assert_eq!(PortType::Int.parse(" 42 ").unwrap(), Value::Int(42));
        assert_eq!(PortType::Double.parse("2.5").unwrap(), Value::Double(2.5));
        assert_eq!(PortType::Bool.parse("true").unwrap(), Value::Bool(true));
        assert!(PortType::UInt.parse("-1").is_err());
        assert!(PortType::Int.parse("4.5").is_err());
    }

    #[test]
    fn numbers_coerce_only_without_loss() {
        assert_eq!(
            PortType::Int.coerce(&Value::Double(3.0)).unwrap(),
            Value::Int(3)
        );
        assert!(PortType::Int.coerce(&Value::Double(3.5)).is_err());
        assert!(PortType::UInt.coerce(&Value::Int(-3)).is_err());
        assert_eq!(
            PortType::String.coerce(&Value::Int(3)).unwrap(),
            Value::str("3")
        );
        assert_eq!(u32::from_value(&Value::str("7")).unwrap(), 7);
    }
}
