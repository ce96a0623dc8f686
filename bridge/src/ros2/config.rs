//! The `[ros2]` table of a mission file: node, domain, topic names, frames,
//! QoS depths and the sensor watchdog. Both sides use it: [`Ros2Robot`]
//! (the mission) and [`RobotNode`] (the robot, e.g. `handsight sim-node`),
//! so one file makes them agree.
//!
//! [`Ros2Robot`]: super::Ros2Robot
//! [`RobotNode`]: super::RobotNode

use handsight_robot::PerHand;
use serde::{Deserialize, Serialize};

use crate::BridgeError;

/// The environment variable ROS 2 reads the domain id from.
pub const ROS_DOMAIN_ID_ENV: &str = "ROS_DOMAIN_ID";
/// The largest DDS domain id (the RTPS port formula overflows past it).
pub const MAX_DOMAIN_ID: u16 = 232;

/// Topic names and frames of one hand. Topics are absolute ROS names; on
/// the wire DDS carries them as `rt/<name>`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandTopicsConfig {
    /// Wrist F/T, `geometry_msgs/WrenchStamped` in `hand_frame`, about the
    /// hand origin.
    pub wrench_topic: String,
    /// End-effector pose, `geometry_msgs/PoseStamped` in the world frame.
    pub pose_topic: String,
    /// Measured end-effector velocity, `geometry_msgs/TwistStamped` in the
    /// world frame at the hand origin.
    pub twist_topic: String,
    /// Raw skin, `handsight_msgs/SkinFrame` in `hand_frame`.
    pub skin_topic: String,
    /// Twist command, `geometry_msgs/TwistStamped` in the world frame.
    pub cmd_twist_topic: String,
    /// Pose command, `geometry_msgs/PoseStamped` in the world frame.
    pub cmd_pose_topic: String,
    /// The hand's frame id (wrench and skin messages must carry it).
    pub hand_frame: String,
}

impl HandTopicsConfig {
    /// The defaults for `hand` (`left` or `right`): `/<hand>/wrench`,
    /// `/<hand>/ee_pose`, `/<hand>/ee_twist`, `/<hand>/skin/raw`,
    /// `/<hand>/cmd_twist`, `/<hand>/cmd_pose`, frame `<hand>_hand`; the
    /// same names the MCAP recorder uses.
    pub fn for_hand(hand: &str) -> Self {
        Self {
            wrench_topic: format!("/{hand}/wrench"),
            pose_topic: format!("/{hand}/ee_pose"),
            twist_topic: format!("/{hand}/ee_twist"),
            skin_topic: format!("/{hand}/skin/raw"),
            cmd_twist_topic: format!("/{hand}/cmd_twist"),
            cmd_pose_topic: format!("/{hand}/cmd_pose"),
            hand_frame: format!("{hand}_hand"),
        }
    }

    /// The four sensor topics, in the order wrench, pose, twist, skin.
    pub fn sensor_topics(&self) -> [&str; 4] {
        [
            &self.wrench_topic,
            &self.pose_topic,
            &self.twist_topic,
            &self.skin_topic,
        ]
    }
}

/// How old each sensor stream's newest sample may be, measured on the
/// receiver's monotonic clock from its arrival (so clocks of different
/// machines need not agree). Past it, observing fails with
/// `RobotError::Stale` and the bridge commands both hands to stop.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WatchdogConfig {
    /// Wrist wrench, ms (default 100: ten periods at 100 Hz).
    pub wrench_max_age_ms: f64,
    /// End-effector pose, ms (default 100).
    pub pose_max_age_ms: f64,
    /// Measured velocity, ms (default 100).
    pub twist_max_age_ms: f64,
    /// Skin, ms (default 100).
    pub skin_max_age_ms: f64,
    /// Robot side: with no command for this long the node holds both hands,
    /// ms (default 200), so a mission that dies cannot leave a hand moving.
    pub command_max_age_ms: f64,
    /// How long connecting waits for the first sample of every sensor
    /// stream, s (default 10: DDS discovery takes about a second).
    pub startup_timeout_s: f64,
}

impl Default for WatchdogConfig {
    fn default() -> Self {
        Self {
            wrench_max_age_ms: 100.0,
            pose_max_age_ms: 100.0,
            twist_max_age_ms: 100.0,
            skin_max_age_ms: 100.0,
            command_max_age_ms: 200.0,
            startup_timeout_s: 10.0,
        }
    }
}

impl WatchdogConfig {
    /// The allowed ages of wrench, pose, twist and skin, ms, in the order of
    /// [`HandTopicsConfig::sensor_topics`].
    pub fn sensor_max_ages_ms(&self) -> [f64; 4] {
        [
            self.wrench_max_age_ms,
            self.pose_max_age_ms,
            self.twist_max_age_ms,
            self.skin_max_age_ms,
        ]
    }
}

/// The ROS 2 bridge's settings, the `[ros2]` table of a mission file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Ros2Config {
    /// DDS domain; `None` (the default) reads `ROS_DOMAIN_ID`, and 0 when
    /// that is unset, as ROS 2 does.
    pub domain_id: Option<u16>,
    /// Node name of the mission side (default `handsight_mission`).
    pub node_name: String,
    /// Node name of the robot side (default `handsight_robot`).
    pub robot_node_name: String,
    /// Node namespace (default `/`).
    pub namespace: String,
    /// The world frame id of poses, velocities and commands (default
    /// `world`).
    pub world_frame: String,
    /// Gripper width command, `std_msgs/Float64` in m (default
    /// `/gripper/cmd_width`).
    pub gripper_width_topic: String,
    /// Each hand's topics and frame.
    pub hands: PerHand<HandTopicsConfig>,
    /// History depth of the best-effort sensor streams (default 4).
    pub sensor_depth: usize,
    /// History depth of the reliable command streams (default 10).
    pub command_depth: usize,
    /// Sensor and command ages.
    pub watchdog: WatchdogConfig,
}

impl Default for Ros2Config {
    fn default() -> Self {
        Self {
            domain_id: None,
            node_name: "handsight_mission".into(),
            robot_node_name: "handsight_robot".into(),
            namespace: "/".into(),
            world_frame: "world".into(),
            gripper_width_topic: "/gripper/cmd_width".into(),
            hands: PerHand::new(
                HandTopicsConfig::for_hand("left"),
                HandTopicsConfig::for_hand("right"),
            ),
            sensor_depth: 4,
            command_depth: 10,
            watchdog: WatchdogConfig::default(),
        }
    }
}

fn bad(field: impl Into<String>, value: impl ToString, allowed: &'static str) -> BridgeError {
    BridgeError::Ros2Config {
        field: field.into(),
        value: value.to_string(),
        allowed,
    }
}

fn check_age(field: &str, value: f64, max: f64, allowed: &'static str) -> Result<(), BridgeError> {
    if value.is_finite() && value > 0.0 && value <= max {
        Ok(())
    } else {
        Err(bad(format!("ros2.watchdog.{field}"), value, allowed))
    }
}

fn check_topic(field: String, topic: &str) -> Result<(), BridgeError> {
    if ros2_client::Name::parse(topic).is_err() || !topic.starts_with('/') {
        return Err(bad(
            field,
            format!("{topic:?}"),
            "an absolute ROS name: /segment/segment, letters, digits and single underscores",
        ));
    }
    Ok(())
}

impl Ros2Config {
    /// Checks every field, naming the bad one (`ros2.<field>`) and its range.
    pub fn validate(&self) -> Result<(), BridgeError> {
        if let Some(id) = self.domain_id {
            if id > MAX_DOMAIN_ID {
                return Err(bad("ros2.domain_id", id, "[0, 232]"));
            }
        }
        for (field, name) in [
            ("ros2.node_name", &self.node_name),
            ("ros2.robot_node_name", &self.robot_node_name),
        ] {
            if ros2_client::NodeName::new(&self.namespace, name).is_err() {
                return Err(bad(
                    field,
                    format!("{name:?} in namespace {:?}", self.namespace),
                    "a ROS node name (letters, digits, _) in an absolute namespace",
                ));
            }
        }
        if self.world_frame.is_empty() {
            return Err(bad("ros2.world_frame", "\"\"", "a non-empty frame id"));
        }
        check_topic("ros2.gripper_width_topic".into(), &self.gripper_width_topic)?;
        let mut all_topics = vec![self.gripper_width_topic.as_str()];
        for (hand, t) in self.hands.iter() {
            let h = hand.name();
            for (leaf, topic) in [
                ("wrench_topic", &t.wrench_topic),
                ("pose_topic", &t.pose_topic),
                ("twist_topic", &t.twist_topic),
                ("skin_topic", &t.skin_topic),
                ("cmd_twist_topic", &t.cmd_twist_topic),
                ("cmd_pose_topic", &t.cmd_pose_topic),
            ] {
                check_topic(format!("ros2.hands.{h}.{leaf}"), topic)?;
                if all_topics.contains(&topic.as_str()) {
                    return Err(bad(
                        format!("ros2.hands.{h}.{leaf}"),
                        format!("{topic:?}"),
                        "a topic no other field uses",
                    ));
                }
                all_topics.push(topic);
            }
            if t.hand_frame.is_empty() || t.hand_frame == self.world_frame {
                return Err(bad(
                    format!("ros2.hands.{h}.hand_frame"),
                    format!("{:?}", t.hand_frame),
                    "a non-empty frame id other than the world frame",
                ));
            }
        }
        if !(1..=1000).contains(&self.sensor_depth) {
            return Err(bad("ros2.sensor_depth", self.sensor_depth, "[1, 1000]"));
        }
        if !(1..=1000).contains(&self.command_depth) {
            return Err(bad("ros2.command_depth", self.command_depth, "[1, 1000]"));
        }
        let w = &self.watchdog;
        for (field, value) in [
            ("wrench_max_age_ms", w.wrench_max_age_ms),
            ("pose_max_age_ms", w.pose_max_age_ms),
            ("twist_max_age_ms", w.twist_max_age_ms),
            ("skin_max_age_ms", w.skin_max_age_ms),
            ("command_max_age_ms", w.command_max_age_ms),
        ] {
            check_age(field, value, 10_000.0, "(0, 10000] ms")?;
        }
        check_age(
            "startup_timeout_s",
            w.startup_timeout_s,
            600.0,
            "(0, 600] s",
        )
    }

    /// The domain id to join: `domain_id` if set, else `ROS_DOMAIN_ID` read
    /// from the environment, else 0.
    pub fn resolve_domain_id(&self) -> Result<u16, BridgeError> {
        if let Some(id) = self.domain_id {
            return Ok(id);
        }
        domain_id_from_env(std::env::var(ROS_DOMAIN_ID_ENV).ok().as_deref())
    }
}

/// The domain id from the value of `ROS_DOMAIN_ID` (`None` or empty when
/// unset: domain 0, as ROS 2 does).
pub fn domain_id_from_env(value: Option<&str>) -> Result<u16, BridgeError> {
    let Some(text) = value.map(str::trim).filter(|t| !t.is_empty()) else {
        return Ok(0);
    };
    match text.parse::<u16>() {
        Ok(id) if id <= MAX_DOMAIN_ID => Ok(id),
        _ => Err(bad(
            ROS_DOMAIN_ID_ENV,
            format!("{text:?}"),
            "an integer in [0, 232]",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_match_the_recorder_names() {
        let c = Ros2Config::default();
        c.validate().unwrap();
        assert_eq!(c.hands.left.wrench_topic, "/left/wrench");
        assert_eq!(c.hands.right.skin_topic, "/right/skin/raw");
    }

    #[test]
    fn bad_fields_are_named() {
        let mut c = Ros2Config::default();
        c.watchdog.skin_max_age_ms = 0.0;
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("ros2.watchdog.skin_max_age_ms"), "{e}");
        let mut c = Ros2Config::default();
        c.hands.right.pose_topic = "/left/ee_pose".into();
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("ros2.hands.right.pose_topic"), "{e}");
        let mut c = Ros2Config::default();
        c.hands.left.skin_topic = "left skin".into();
        assert!(c.validate().is_err());
        c = Ros2Config {
            domain_id: Some(300),
            ..Ros2Config::default()
        };
        assert!(c.validate().unwrap_err().to_string().contains("[0, 232]"));
    }

    #[test]
    fn domain_id_comes_from_the_environment_value() {
        assert_eq!(domain_id_from_env(None).unwrap(), 0);
        assert_eq!(domain_id_from_env(Some("")).unwrap(), 0);
        assert_eq!(domain_id_from_env(Some(" 42 ")).unwrap(), 42);
        let e = domain_id_from_env(Some("x")).unwrap_err().to_string();
        assert!(e.contains("ROS_DOMAIN_ID"), "{e}");
        assert!(domain_id_from_env(Some("233")).is_err());
    }

    #[test]
    fn unknown_fields_are_refused() {
        let e = toml_like_json("{\"domian_id\": 3}");
        assert!(e.contains("domian_id"), "{e}");
    }

    fn toml_like_json(text: &str) -> String {
        serde_json::from_str::<Ros2Config>(text)
            .unwrap_err()
            .to_string()
    }
}
