//! The topics of a handsight recording, their message types and the QoS
//! they are offered with. One name per thing, so recordings, the live
//! bridge and the Python checks agree.
//!
//! | topic | type | rate |
//! | --- | --- | --- |
//! | `/tf` | `tf2_msgs/msg/TFMessage` (world -> each hand) | control |
//! | `/{left,right}/wrench` | `geometry_msgs/msg/WrenchStamped` (wrist F/T) | control |
//! | `/{left,right}/ee_pose` | `geometry_msgs/msg/PoseStamped` | control |
//! | `/{left,right}/velocity` | `geometry_msgs/msg/TwistStamped` (measured) | control |
//! | `/{left,right}/cmd_twist` | `geometry_msgs/msg/TwistStamped` | control |
//! | `/{left,right}/cmd_pose` | `geometry_msgs/msg/PoseStamped` (pose targets) | when commanded |
//! | `/{left,right}/skin/cell_poses` | `geometry_msgs/msg/PoseArray` (cell frames in the hand) | on change |
//! | `/{left,right}/skin/raw` | `handsight_msgs/msg/SkinFrame` | control |
//! | `/{left,right}/skin/cloud` | `sensor_msgs/msg/PointCloud2` (x, y, z, r, g, b) | control |
//! | `/{left,right}/virtual_wrench` | `geometry_msgs/msg/WrenchStamped` | control |
//! | `/gripper/state`, `/gripper/command` | `sensor_msgs/msg/JointState` | control, when present |
//! | `/map/voxels` | `visualization_msgs/msg/MarkerArray` | 1 Hz |
//! | `/perception/beliefs` | `handsight_msgs/msg/ClassifierBelief` | when updated |
//! | `/tree/transitions` | `handsight_msgs/msg/TreeTransition` | on change |
//! | `/mission/outcome` | `handsight_msgs/msg/MissionOutcome` | once, at the end |
//!
//! The mission's configuration is an MCAP metadata record named
//! [`MISSION_CONFIG_METADATA`].

use super::QosProfile;

/// The two hands, as they appear in topic names and frames.
pub const HANDS: [&str; 2] = ["left", "right"];
/// Transforms from `world` to each hand's frame.
pub const TF: &str = "/tf";
/// Voxel map as cube lists.
pub const MAP_VOXELS: &str = "/map/voxels";
/// Classifier beliefs.
pub const BELIEFS: &str = "/perception/beliefs";
/// Behaviour-tree status transitions.
pub const TREE_TRANSITIONS: &str = "/tree/transitions";
/// How the mission ended.
pub const MISSION_OUTCOME: &str = "/mission/outcome";
/// Name of the metadata record holding the mission configuration.
pub const MISSION_CONFIG_METADATA: &str = "handsight.mission_config";

/// A per-hand topic: `/{hand}/{leaf}`, e.g. `hand_topic("left", "wrench")`
/// is `/left/wrench`.
pub fn hand_topic(hand: &str, leaf: &str) -> String {
    format!("/{hand}/{leaf}")
}

/// Per-hand topic leaves: wrist wrench.
pub const WRENCH: &str = "wrench";
/// Per-hand topic leaves: end-effector pose.
pub const EE_POSE: &str = "ee_pose";
/// Per-hand topic leaves: commanded twist.
pub const CMD_TWIST: &str = "cmd_twist";
/// Per-hand topic leaves: measured hand twist.
pub const VELOCITY: &str = "velocity";
/// Per-hand topic leaves: commanded pose target.
pub const CMD_POSE: &str = "cmd_pose";
/// Per-hand topic leaves: the skin cell frames in the hand frame.
pub const SKIN_CELL_POSES: &str = "skin/cell_poses";
/// The gripper's measured width and force.
pub const GRIPPER_STATE: &str = "/gripper/state";
/// The gripper's commanded width.
pub const GRIPPER_COMMAND: &str = "/gripper/command";
/// Per-hand topic leaves: raw skin frame.
pub const SKIN_RAW: &str = "skin/raw";
/// Per-hand topic leaves: tactile point cloud.
pub const SKIN_CLOUD: &str = "skin/cloud";
/// Per-hand topic leaves: virtual wrench from the skin.
pub const VIRTUAL_WRENCH: &str = "virtual_wrench";

/// The QoS for sensor streams at the control rate.
pub const SENSOR_QOS: QosProfile = QosProfile::SENSOR_DATA;
/// The QoS for commands and the map.
pub const COMMAND_QOS: QosProfile = QosProfile::DEFAULT;
/// The QoS for events that must all arrive (transitions, beliefs, outcome).
pub const EVENT_QOS: QosProfile = QosProfile::EVENTS;
/// The QoS for rarely changing state a late subscriber needs.
pub const LATCHED_QOS: QosProfile = QosProfile::LATCHED;
