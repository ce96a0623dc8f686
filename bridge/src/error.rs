//! The bridge's error type.

use std::path::PathBuf;

/// What went wrong while encoding, writing or opening a recording. Damage
/// found while reading a recording is not an error but a
/// [`ReadStop`](crate::mcap::ReadStop): the messages before it are still good.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BridgeError {
    /// A message could not be CDR-encoded or decoded.
    #[error("CDR {action} of {type_name} failed: {reason}")]
    Cdr {
        /// `encoding` or `decoding`.
        action: &'static str,
        /// The ROS type name, e.g. `geometry_msgs/msg/WrenchStamped`.
        type_name: &'static str,
        /// What the CDR crate said.
        reason: String,
    },
    /// CDR data did not start with the little-endian encapsulation header
    /// `00 01 00 00`.
    #[error("{type_name}: CDR data starts with {found:02x?}, expected the little-endian header [00, 01, 00, 00]")]
    Encapsulation {
        /// The ROS type name.
        type_name: &'static str,
        /// The first bytes found (up to four).
        found: Vec<u8>,
    },
    /// The MCAP library refused a write.
    #[error("MCAP write of {what} to {path} failed: {source}")]
    Mcap {
        /// What was being written (topic, metadata name, ...).
        what: String,
        /// The recording's path, or `<memory>`.
        path: String,
        /// The MCAP library's error.
        #[source]
        source: ::mcap::McapError,
    },
    /// A file could not be created or opened.
    #[error("{action} {path}: {source}")]
    Io {
        /// `creating` or `opening` ...
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// A topic was registered twice, or a handle used with another recorder.
    #[error("topic {topic}: {reason}")]
    Topic {
        /// The topic name.
        topic: String,
        /// Why it was refused.
        reason: String,
    },
    /// A recorded message decoded but does not make a valid robot value
    /// (wrong array length, a bad quaternion, a negative time...).
    #[error("{topic} at {time_ns} ns: {field}: {reason}")]
    BadRecordedValue {
        /// The topic.
        topic: String,
        /// The message's log time, ns.
        time_ns: u64,
        /// The field, e.g. `forces_n`.
        field: String,
        /// What is wrong and what was allowed.
        reason: String,
    },
    /// A value to record cannot be represented (a negative or non-finite
    /// time, a robot value that fails its own validation).
    #[error("cannot record {what}: {reason}")]
    Unrecordable {
        /// What was being recorded, e.g. `observation.time_s`.
        what: String,
        /// Why, with the allowed range.
        reason: String,
    },
    /// A ROS 2 bridge setting is outside its allowed range.
    #[error("ros2 config: {field} is {value}, allowed {allowed}")]
    Ros2Config {
        /// The field, e.g. `ros2.watchdog.wrench_max_age_ms`.
        field: String,
        /// The value found.
        value: String,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The DDS middleware refused to set something up (participant, node,
    /// topic, reader, writer), or a sensor stream never started.
    #[error("ros2: {what}: {reason}")]
    Ros2 {
        /// What was being set up, e.g. `subscription to /left/wrench`.
        what: String,
        /// What the middleware said.
        reason: String,
    },
    /// A message on a topic had a type other than the one asked for.
    #[error("topic {topic} carries {found}, not {expected}")]
    WrongType {
        /// The topic name.
        topic: String,
        /// The type asked for.
        expected: &'static str,
        /// The schema name in the recording.
        found: String,
    },
}
