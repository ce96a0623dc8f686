//! Port declarations: what every node type says about its inputs and outputs.

use std::sync::Arc;

use super::value::{PortType, PortValue};

/// Which way a port carries data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PortDirection {
    /// Read by the node.
    Input,
    /// Written by the node.
    Output,
    /// Read and written.
    InOut,
}

impl PortDirection {
    /// The element name in a `TreeNodesModel`: `input_port`, `output_port`, `inout_port`.
    pub fn model_tag(self) -> &'static str {
        match self {
            PortDirection::Input => "input_port",
            PortDirection::Output => "output_port",
            PortDirection::InOut => "inout_port",
        }
    }

    /// Parses a `TreeNodesModel` element name.
    pub fn from_model_tag(tag: &str) -> Option<Self> {
        match tag {
            "input_port" => Some(PortDirection::Input),
            "output_port" => Some(PortDirection::Output),
            "inout_port" => Some(PortDirection::InOut),
            _ => None,
        }
    }

    /// Whether the node reads the port.
    pub fn reads(self) -> bool {
        !matches!(self, PortDirection::Output)
    }
}

/// One declared port.
#[derive(Clone, Debug)]
pub struct PortSpec {
    /// The attribute name in the XML.
    pub name: Arc<str>,
    /// Which way it carries data.
    pub direction: PortDirection,
    /// The declared type; literals are converted to it when the tree loads.
    pub ty: PortType,
    /// The value used when the XML does not give the port.
    pub default: Option<Arc<str>>,
    /// Whether the XML may leave the port out even without a default.
    pub optional: bool,
    /// What the port means, with its unit.
    pub description: Arc<str>,
}

impl PortSpec {
    fn new(direction: PortDirection, name: &str, ty: PortType, description: &str) -> Self {
        Self {
            name: Arc::from(name),
            direction,
            ty,
            default: None,
            optional: false,
            description: Arc::from(description),
        }
    }

    /// A typed input port.
    pub fn input<T: PortValue>(name: &str, description: &str) -> Self {
        Self::new(PortDirection::Input, name, T::port_type(), description)
    }

    /// A typed output port.
    pub fn output<T: PortValue>(name: &str, description: &str) -> Self {
        Self::new(PortDirection::Output, name, T::port_type(), description)
    }

    /// A typed bidirectional port.
    pub fn inout<T: PortValue>(name: &str, description: &str) -> Self {
        Self::new(PortDirection::InOut, name, T::port_type(), description)
    }

    /// A port of an explicit type (for custom types and `TreeNodesModel` ports).
    pub fn with_type(
        direction: PortDirection,
        name: &str,
        ty: PortType,
        description: &str,
    ) -> Self {
        Self::new(direction, name, ty, description)
    }

    /// Sets the default value (a literal, or `{key}` / `{=}`).
    pub fn default_value(mut self, default: &str) -> Self {
        self.default = Some(Arc::from(default));
        self
    }

    /// Lets the XML leave the port out.
    pub fn optional(mut self) -> Self {
        self.optional = true;
        self
    }

    /// Whether the XML must give the port.
    pub fn is_required(&self) -> bool {
        self.default.is_none() && !self.optional
    }
}

/// How a port's XML value names a blackboard entry: `{key}`, or `{=}` for
/// the entry of the port's own name. `None` for a literal.
pub fn remapped_key<'a>(port_name: &'a str, raw: &'a str) -> Option<&'a str> {
    let t = raw.trim();
    if t == "{=}" || t == "=" {
        return Some(port_name);
    }
    if t.len() >= 3 && t.starts_with('{') && t.ends_with('}') {
        let key = t[1..t.len() - 1].trim();
        return Some(key);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remapping_syntax() {
        assert_eq!(remapped_key("p", "{target}"), Some("target"));
        assert_eq!(remapped_key("p", " {=} "), Some("p"));
        assert_eq!(remapped_key("p", "{@root_key}"), Some("@root_key"));
        assert_eq!(remapped_key("p", "42"), None);
        assert_eq!(remapped_key("p", "{}"), None);
    }
}
