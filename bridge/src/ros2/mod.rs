//! A ROS 2 robot over DDS (ros2-client, pure Rust, no ROS installation):
//! [`Ros2Robot`] is `handsight_robot::Robot` for the mission process, and
//! [`RobotNode`] serves any `Robot` (the simulator in `handsight sim-node`)
//! as the node on the other side. Both read one [`Ros2Config`], the
//! `[ros2]` table of a mission file; the messages are the MCAP recorder's
//! serde structs, one definition per type.
//!
//! Sensors go best effort, commands reliable; the domain comes from
//! `ROS_DOMAIN_ID`; a watchdog refuses stale sensor streams and every
//! message is checked (finite, frame ids, skin layout sizes, stamp order)
//! before use, refusals counted in [`RejectionCounts`].

mod config;
mod dds;
mod messages;
mod rejections;
mod robot_node;
mod ros2_robot;
mod stream_watch;

pub use config::{
    domain_id_from_env, HandTopicsConfig, Ros2Config, WatchdogConfig, MAX_DOMAIN_ID,
    ROS_DOMAIN_ID_ENV,
};
pub use dds::{command_qos, sensor_qos, type_name};
pub use messages::{
    pose_from_msg, pose_to_msg, skin_from_msg, skin_to_msg, twist_from_msg, twist_to_msg,
    wall_stamp_ns, wrench_from_msg, wrench_to_msg,
};
pub use rejections::{RejectReason, Rejection, RejectionCounts};
pub use robot_node::RobotNode;
pub use ros2_robot::Ros2Robot;
pub use stream_watch::StreamWatch;
