//! ROS 2 message types as serde structs in IDL field order, one file per
//! package. Each implements [`RosMessage`](super::RosMessage) with its name
//! and the `.msg` text in `bridge/msg/<pkg>/<Type>.msg`.
//!
//! ROS `uint8[]` fields that carry bulk data (`PointCloud2::data`) go
//! through a byte-string serde adapter, which writes the same CDR bytes as a sequence
//! of `u8` but in one copy.

/// Implements `RosMessage` for a type from its package, name and the
/// message types its fields use.
macro_rules! ros_message {
    ($ty:ty, $pkg:literal, $name:literal, [$($dep:ty),* $(,)?]) => {
        impl $crate::mcap::RosMessage for $ty {
            const DEFINITION: $crate::mcap::MsgDefinition = $crate::mcap::MsgDefinition {
                name: concat!($pkg, "/msg/", $name),
                text: include_str!(concat!(
                    env!("CARGO_MANIFEST_DIR"), "/msg/", $pkg, "/", $name, ".msg"
                )),
                dependencies: &[$(&<$dep as $crate::mcap::RosMessage>::DEFINITION),*],
            };
        }
    };
}

pub mod builtin_interfaces;
pub(crate) mod byte_sequence;
pub mod geometry_msgs;
pub mod handsight_msgs;
pub mod sensor_msgs;
pub mod std_msgs;
pub mod tf2_msgs;
pub mod visualization_msgs;
