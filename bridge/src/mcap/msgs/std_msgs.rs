//! `std_msgs`: the header, a colour and a plain number.

use serde::{Deserialize, Serialize};

use super::builtin_interfaces::Time;

/// `std_msgs/msg/Header`: when the data was taken and in which frame.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Acquisition time.
    pub stamp: Time,
    /// The coordinate frame, e.g. `left_hand`.
    pub frame_id: String,
}

impl Header {
    /// A header stamped `stamp_ns` nanoseconds after the clock's zero.
    pub fn new(stamp_ns: u64, frame_id: impl Into<String>) -> Self {
        Self {
            stamp: Time::from_nanos(stamp_ns),
            frame_id: frame_id.into(),
        }
    }
}

/// `std_msgs/msg/ColorRGBA`: a colour, each component in `[0, 1]`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ColorRGBA {
    /// Red.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
    /// Opacity.
    pub a: f32,
}

/// `std_msgs/msg/Float64`: one number (the gripper width command, m).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Float64 {
    /// The value.
    pub data: f64,
}

ros_message!(Header, "std_msgs", "Header", [Time]);
ros_message!(Float64, "std_msgs", "Float64", []);
ros_message!(ColorRGBA, "std_msgs", "ColorRGBA", []);
