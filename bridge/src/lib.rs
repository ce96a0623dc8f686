//! The edges: MCAP recording and replay in ROS 2 conventions, and a ROS 2
//! `Robot` over DDS ([`ros2`]). The message types in [`mcap::msgs`] are serde
//! structs in ROS IDL field order, encoded with the CDR crate that
//! ros2-client uses, so the recorder and the live bridge share them.
#![warn(missing_docs)]

mod error;
pub mod mcap;
pub mod ros2;

pub use error::BridgeError;
