//! What every recorded message type knows about itself: its ROS name and
//! its `.msg` text, with the types it uses.

use serde::{de::DeserializeOwned, Serialize};

/// A ROS 2 message type's definition: its name, its `.msg` text (from
/// `bridge/msg/<pkg>/<Type>.msg`) and the message types its fields use.
#[derive(Debug)]
pub struct MsgDefinition {
    /// The full ROS name, `pkg/msg/Type`.
    pub name: &'static str,
    /// The `.msg` text.
    pub text: &'static str,
    /// The definitions of the non-primitive field types, direct ones only.
    pub dependencies: &'static [&'static MsgDefinition],
}

/// A ROS 2 message: a serde struct in IDL field order, so CDR encodes it as
/// rclcpp and ros2-client do.
pub trait RosMessage: Serialize + DeserializeOwned {
    /// The type's definition.
    const DEFINITION: MsgDefinition;
}

/// The `ros2msg` schema data for a type, as rosbag2 writes it: the type's
/// own text, then for every type it uses (transitively, each once, in
/// depth-first order) a line of 80 `=`, a line `MSG: pkg/msg/Type` and that
/// type's text.
pub fn schema_text(definition: &MsgDefinition) -> String {
    let mut seen: Vec<&'static str> = Vec::new();
    let mut out = String::from(definition.text.trim_end());
    for dependency in definition.dependencies {
        append_dependency(dependency, &mut seen, &mut out);
    }
    out.push('\n');
    out
}

fn append_dependency(
    definition: &'static MsgDefinition,
    seen: &mut Vec<&'static str>,
    out: &mut String,
) {
    if seen.contains(&definition.name) {
        return;
    }
    seen.push(definition.name);
    out.push('\n');
    out.push_str(&"=".repeat(80));
    out.push_str("\nMSG: ");
    out.push_str(definition.name);
    out.push('\n');
    out.push_str(definition.text.trim_end());
    for dependency in definition.dependencies {
        append_dependency(dependency, seen, out);
    }
}
