//! The robot's side of the bridge: any `Robot` served as a ROS 2 node
//! (`handsight sim-node` serves the simulator with it). Each cycle takes
//! the newest commands, steps the robot and publishes its sensors.

use std::time::Instant;

use handsight_robot::{Command, Hand, HandCommand, Observation, PerHand, Robot, RobotError};
use ros2_client::{Context, Node, Publisher, Subscription};

use super::dds::{advertise, command_qos, drain, open_node, sensor_qos, subscribe};
use super::messages::{
    pose_from_msg, pose_to_msg, skin_to_msg, twist_from_msg, twist_to_msg, wall_stamp_ns,
    wrench_to_msg,
};
use super::rejections::{RejectReason, Rejection, RejectionCounts};
use super::stream_watch::StreamWatch;
use super::{HandTopicsConfig, Ros2Config};
use crate::mcap::msgs::geometry_msgs::{PoseStamped, TwistStamped, WrenchStamped};
use crate::mcap::msgs::handsight_msgs::SkinFrame as SkinFrameMsg;
use crate::mcap::msgs::std_msgs::Float64;
use crate::BridgeError;

const DRAIN_LIMIT: usize = 1000;

struct NodeHand {
    topics: HandTopicsConfig,
    wrench: Publisher<WrenchStamped>,
    pose: Publisher<PoseStamped>,
    twist: Publisher<TwistStamped>,
    skin: Publisher<SkinFrameMsg>,
    cmd_twist: Subscription<TwistStamped>,
    cmd_pose: Subscription<PoseStamped>,
    command_watch: StreamWatch,
    command: HandCommand,
}

/// A `Robot` served over ROS 2 with the topics of a [`Ros2Config`]: sensors
/// published best effort, stamped with this machine's clock (ns since the
/// Unix epoch, as ROS 2 drivers stamp); commands taken reliable.
///
/// Commands are checked as the mission side checks sensors (finite, world
/// frame, in order) and refused ones counted. The newest command of each
/// hand holds until `watchdog.command_max_age_ms` after it arrived; then
/// the hand holds still, so a mission that dies cannot leave a hand moving.
pub struct RobotNode<R: Robot> {
    robot: R,
    config: Ros2Config,
    hands: PerHand<NodeHand>,
    gripper: Subscription<Float64>,
    gripper_width_m: Option<f64>,
    rejections: RejectionCounts,
    observation: Observation,
    commands_taken: u64,
    _node: Node,
    _context: Context,
}

fn node_hand(node: &mut Node, config: &Ros2Config, hand: Hand) -> Result<NodeHand, BridgeError> {
    let topics = config.hands[hand].clone();
    let sq = sensor_qos(config.sensor_depth);
    let cq = command_qos(config.command_depth);
    Ok(NodeHand {
        wrench: advertise(node, &topics.wrench_topic, sq.clone())?,
        pose: advertise(node, &topics.pose_topic, sq.clone())?,
        twist: advertise(node, &topics.twist_topic, sq.clone())?,
        skin: advertise(node, &topics.skin_topic, sq)?,
        cmd_twist: subscribe(node, &topics.cmd_twist_topic, cq.clone())?,
        cmd_pose: subscribe(node, &topics.cmd_pose_topic, cq)?,
        command_watch: StreamWatch::new(
            &format!("{} commands", hand.name()),
            config.watchdog.command_max_age_ms,
        ),
        command: HandCommand::Hold,
        topics,
    })
}

fn publish_error(topic: &str, e: impl std::fmt::Debug) -> RobotError {
    RobotError::Backend {
        backend: "ros2",
        message: format!("publishing {topic}: {e:?}"),
    }
}

impl<R: Robot> RobotNode<R> {
    /// Serves `robot` as the node `config.robot_node_name` in the configured
    /// domain.
    pub fn new(config: Ros2Config, mut robot: R) -> Result<Self, BridgeError> {
        let (context, mut node) = open_node(&config, &config.robot_node_name.clone())?;
        let hands = PerHand {
            left: node_hand(&mut node, &config, Hand::Left)?,
            right: node_hand(&mut node, &config, Hand::Right)?,
        };
        let gripper = subscribe(
            &mut node,
            &config.gripper_width_topic,
            command_qos(config.command_depth),
        )?;
        let observation = robot.observe().map_err(|e| BridgeError::Ros2 {
            what: format!("first observation of robot `{}`", robot.name()),
            reason: e.to_string(),
        })?;
        Ok(Self {
            robot,
            config,
            hands,
            gripper,
            gripper_width_m: None,
            rejections: RejectionCounts::default(),
            observation,
            commands_taken: 0,
            _node: node,
            _context: context,
        })
    }

    /// The robot served.
    pub fn robot(&self) -> &R {
        &self.robot
    }

    /// The robot served, mutably.
    pub fn robot_mut(&mut self) -> &mut R {
        &mut self.robot
    }

    /// Commands taken and refused so far.
    pub fn rejections(&self) -> &RejectionCounts {
        &self.rejections
    }

    /// Commands taken and used so far (twist, pose and gripper).
    pub fn commands_taken(&self) -> u64 {
        self.commands_taken
    }

    /// The command the robot is following now.
    pub fn current_command(&self) -> Command {
        Command {
            hands: PerHand::from_fn(|h| self.hands[h].command),
            gripper_width_m: self.gripper_width_m,
        }
    }

    /// Publishes the newest observation of every sensor, stamped now.
    pub fn publish_sensors(&self) -> Result<(), RobotError> {
        let stamp = wall_stamp_ns();
        let world = &self.config.world_frame;
        for hand in Hand::BOTH {
            let link = &self.hands[hand];
            let obs = &self.observation.hands[hand];
            let t = &link.topics;
            link.wrench
                .publish(wrench_to_msg(&obs.wrist_wrench, stamp, &t.hand_frame))
                .map_err(|e| publish_error(&t.wrench_topic, e))?;
            link.pose
                .publish(pose_to_msg(&obs.pose, stamp, world))
                .map_err(|e| publish_error(&t.pose_topic, e))?;
            link.twist
                .publish(twist_to_msg(&obs.twist, stamp, world))
                .map_err(|e| publish_error(&t.twist_topic, e))?;
            link.skin
                .publish(skin_to_msg(&obs.skin, hand.name(), stamp, &t.hand_frame))
                .map_err(|e| publish_error(&t.skin_topic, e))?;
        }
        Ok(())
    }

    fn take_commands(&mut self, now: Instant) {
        let world = self.config.world_frame.clone();
        for hand in Hand::BOTH {
            let link = &mut self.hands[hand];
            let NodeHand {
                topics,
                cmd_twist,
                cmd_pose,
                command_watch,
                command,
                ..
            } = link;
            let rejections = &mut self.rejections;
            let taken = &mut self.commands_taken;
            let mut bad = drain(cmd_twist, DRAIN_LIMIT, |m, _| {
                let stamp = m.header.stamp.as_nanos();
                match twist_from_msg(&m, &topics.cmd_twist_topic, &world)
                    .and_then(|t| command_watch.check_order(stamp).map(|()| t))
                {
                    Ok(t) => {
                        command_watch.mark(stamp, now);
                        *command = HandCommand::Twist(t);
                        *taken += 1;
                        rejections.accepted += 1;
                    }
                    Err(r) => rejections.record(&r),
                }
            });
            bad += drain(cmd_pose, DRAIN_LIMIT, |m, _| {
                let stamp = m.header.stamp.as_nanos();
                match pose_from_msg(&m, &topics.cmd_pose_topic, &world)
                    .and_then(|p| command_watch.check_order(stamp).map(|()| p))
                {
                    Ok(p) => {
                        command_watch.mark(stamp, now);
                        *command = HandCommand::Pose(p);
                        *taken += 1;
                        rejections.accepted += 1;
                    }
                    Err(r) => rejections.record(&r),
                }
            });
            for _ in 0..bad {
                rejections.record(&Rejection {
                    reason: RejectReason::Undecodable,
                    detail: format!(
                        "{} command topic: a sample could not be decoded",
                        hand.name()
                    ),
                });
            }
            if command_watch.check_fresh(now).is_err() {
                *command = HandCommand::Hold;
            }
        }
        let topic = self.config.gripper_width_topic.clone();
        let rejections = &mut self.rejections;
        let width = &mut self.gripper_width_m;
        let taken = &mut self.commands_taken;
        let bad = drain(&self.gripper, DRAIN_LIMIT, |m, _| {
            if m.data.is_finite() && (0.0..=1.0).contains(&m.data) {
                *width = Some(m.data);
                *taken += 1;
                rejections.accepted += 1;
            } else {
                rejections.record(&Rejection {
                    reason: if m.data.is_finite() {
                        RejectReason::OutOfRange
                    } else {
                        RejectReason::NonFinite
                    },
                    detail: format!("{topic}: data is {}, allowed [0, 1] m", m.data),
                });
            }
        });
        if bad > 0 {
            rejections.record(&Rejection {
                reason: RejectReason::Undecodable,
                detail: format!("{topic}: a sample could not be decoded"),
            });
        }
    }

    /// One cycle: take the newest commands (holding any hand whose command
    /// is too old), step the robot by `dt_s`, observe it and publish the
    /// sensors. The caller paces cycles on the wall clock.
    pub fn cycle(&mut self, dt_s: f64) -> Result<(), RobotError> {
        self.take_commands(Instant::now());
        let command = self.current_command();
        self.robot.command(&command)?;
        self.robot.step(dt_s)?;
        self.robot.observe_into(&mut self.observation)?;
        self.publish_sensors()
    }
}
