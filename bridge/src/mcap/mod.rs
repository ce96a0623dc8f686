//! MCAP recordings in ROS 2 conventions, as rosbag2 writes them: profile
//! `ros2`, `ros2msg` schemas (the `.msg` text with each dependency after a
//! line of 80 `=` and `MSG: pkg/msg/Type`), channels encoded `cdr` with
//! `offered_qos_profiles` metadata, zstd chunks and a summary with
//! statistics.
//!
//! Write with [`Recorder`]: register each topic once with its message type
//! and QoS, then [`Recorder::write`] typed messages. Read with
//! [`RecordingReader`], which streams messages and stops cleanly at damage,
//! or summarise with [`summarize`].
//!
//! The robot boundary maps onto topics with [`ObservationWriter`] (an
//! `Observation` and a `Command` per cycle) and back with
//! [`ObservationReader`] / [`ObservationAssembler`].

mod cdr;
pub mod msgs;
mod observation_reader;
mod observation_writer;
mod qos;
mod reader;
mod recorder;
mod robot_messages;
mod ros_message;
pub mod sample;
mod summary;
pub mod topics;

pub use cdr::{decode_cdr, encode_cdr, encode_cdr_into, CDR_LE_HEADER};
pub use observation_reader::{ObservationAssembler, ObservationReader};
pub use observation_writer::{ObservationWriter, GRIPPER_JOINT};
pub use qos::{Durability, History, QosProfile, Reliability};
pub use reader::{ReadStop, RecordedMessage, RecordingReader, StopCause};
pub use recorder::{Recorder, RecorderOptions, TopicHandle};
pub use robot_messages::{
    ee_pose_from_msg, ee_pose_msg, hand_frame, ns_to_time_s, time_s_to_ns, twist_msg, wrench_msg,
    WORLD_FRAME,
};
pub use ros_message::{schema_text, MsgDefinition, RosMessage};
pub use summary::{
    summarize, summarize_reader, MissionOutcomeSummary, RecordingSummary, TopicSummary,
};
