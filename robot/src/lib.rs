//! The hardware boundary: observation and command types, the `Robot` trait,
//! units and frames. Every backend (the simulator, ROS 2) implements it, and
//! nothing above this crate knows which backend it is talking to.
//!
//! Frames: the world frame has z up; each hand frame sits at the centre of
//! the hand's box with x along the fingers, y across the palm and z out of
//! the palm ([`SkinLayout`]); each skin cell frame has z along the cell's
//! outward normal. All quantities in SI units, named with their unit.
#![warn(missing_docs)]

mod command;
mod dummy_robot;
mod ee_pose;
mod error;
mod gripper_observation;
mod hand;
mod hand_observation;
mod observation;
mod robot;
mod skin_cell_reading;
mod skin_frame;
mod skin_layout;
mod twist;
mod wrench;

pub use command::{Command, HandCommand};
pub use dummy_robot::DummyRobot;
pub use ee_pose::EePose;
pub use error::RobotError;
pub use gripper_observation::GripperObservation;
pub use hand::{Hand, PerHand};
pub use hand_observation::HandObservation;
pub use observation::Observation;
pub use robot::{check_step_dt, Robot};
pub use skin_cell_reading::SkinCellReading;
pub use skin_frame::SkinFrame;
pub use skin_layout::{SkinCellPose, SkinLayout, SkinRegion, CELLS_PER_HAND};
pub use twist::Twist;
pub use wrench::Wrench;
