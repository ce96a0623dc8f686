//! The hardware boundary: observation and command types, the `Robot` trait,
//! units and frames. Every backend (the simulator, ROS 2) implements it, and
//! nothing above this crate knows which backend it is talking to.
#![warn(missing_docs)]

mod twist;
mod wrench;

pub use twist::Twist;
pub use wrench::Wrench;
