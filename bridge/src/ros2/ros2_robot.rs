//! A robot on the other side of DDS: `handsight_robot::Robot` over ROS 2
//! topics, for the mission process.

use std::time::{Duration, Instant};

use handsight_robot::{
    check_step_dt, Command, Hand, HandCommand, HandObservation, Observation, PerHand, Robot,
    RobotError, SkinLayout, Twist,
};
use ros2_client::{Context, Node, Publisher, Subscription};

use super::dds::{advertise, command_qos, drain, open_node, sensor_qos, subscribe};
use super::messages::{
    pose_from_msg, pose_to_msg, skin_from_msg, twist_from_msg, twist_to_msg, wall_stamp_ns,
    wrench_from_msg,
};
use super::rejections::{RejectReason, Rejection, RejectionCounts};
use super::stream_watch::StreamWatch;
use super::{HandTopicsConfig, Ros2Config};
use crate::mcap::msgs::geometry_msgs::{PoseStamped, TwistStamped, WrenchStamped};
use crate::mcap::msgs::handsight_msgs::SkinFrame as SkinFrameMsg;
use crate::mcap::msgs::std_msgs::Float64;
use crate::BridgeError;

/// Most samples taken from one subscription per observe; more than a few
/// means the robot publishes far faster than the mission runs.
const DRAIN_LIMIT: usize = 1000;

/// Stream indices in [`HandTopicsConfig::sensor_topics`] order.
const WRENCH: usize = 0;
const POSE: usize = 1;
const TWIST: usize = 2;
const SKIN: usize = 3;

/// A checked value and whether it passed, apart.
fn split<T>(parsed: Result<T, Rejection>) -> (Option<T>, Result<(), Rejection>) {
    match parsed {
        Ok(v) => (Some(v), Ok(())),
        Err(r) => (None, Err(r)),
    }
}

struct HandLink {
    topics: HandTopicsConfig,
    wrench: Subscription<WrenchStamped>,
    pose: Subscription<PoseStamped>,
    twist: Subscription<TwistStamped>,
    skin: Subscription<SkinFrameMsg>,
    cmd_twist: Publisher<TwistStamped>,
    cmd_pose: Publisher<PoseStamped>,
    watch: [StreamWatch; 4],
    latest: HandObservation,
}

/// `Robot` over ROS 2: subscribes to each hand's wrench, pose, velocity
/// and skin (best effort), publishes twist or pose commands and the gripper
/// width (reliable), all named in [`Ros2Config`].
///
/// Every received message is checked (finite numbers, frame ids, the skin
/// layout's sizes, stamps in order); refused ones are counted in
/// [`Ros2Robot::rejections`] and never used. `observe_into` fails with
/// `RobotError::Stale` as soon as any sensor stream is older than its
/// watchdog age, and then commands both hands to stop; the caller (the
/// mission) ends there, so nothing acts on old data.
///
/// Time is wall-clock: `time_s` counts from connection on this machine's
/// monotonic clock and `step(dt_s)` sleeps until `dt_s` after the previous
/// step.
pub struct Ros2Robot {
    config: Ros2Config,
    layout: SkinLayout,
    hands: PerHand<HandLink>,
    gripper: Publisher<Float64>,
    rejections: RejectionCounts,
    start: Instant,
    next_step: Option<Instant>,
    sensor_latencies_ms: Option<Vec<f64>>,
    stopped_for_stale: bool,
    // Dropped last: the DDS entities above belong to this node and context.
    _node: Node,
    _context: Context,
}

fn hand_link(
    node: &mut Node,
    config: &Ros2Config,
    hand: Hand,
    layout: &SkinLayout,
) -> Result<HandLink, BridgeError> {
    let topics = config.hands[hand].clone();
    let sq = sensor_qos(config.sensor_depth);
    let cq = command_qos(config.command_depth);
    let ages = config.watchdog.sensor_max_ages_ms();
    let names = topics.sensor_topics();
    let watch = std::array::from_fn(|i| StreamWatch::new(names[i], ages[i]));
    Ok(HandLink {
        wrench: subscribe(node, &topics.wrench_topic, sq.clone())?,
        pose: subscribe(node, &topics.pose_topic, sq.clone())?,
        twist: subscribe(node, &topics.twist_topic, sq.clone())?,
        skin: subscribe(node, &topics.skin_topic, sq)?,
        cmd_twist: advertise(node, &topics.cmd_twist_topic, cq.clone())?,
        cmd_pose: advertise(node, &topics.cmd_pose_topic, cq)?,
        watch,
        latest: HandObservation::idle(Default::default(), layout),
        topics,
    })
}

impl Ros2Robot {
    /// Joins the domain (`ROS_DOMAIN_ID` unless the config names one),
    /// sets up every topic, and waits up to `watchdog.startup_timeout_s` for
    /// the first usable sample of every sensor stream; the error names the
    /// streams that never started. Uses the TOMM hand layout.
    pub fn connect(config: Ros2Config) -> Result<Self, BridgeError> {
        Self::connect_with_layout(config, SkinLayout::tomm_hand())
    }

    /// As [`Ros2Robot::connect`], with the skin layout the robot declares:
    /// skin messages whose sizes differ from it are refused.
    pub fn connect_with_layout(
        config: Ros2Config,
        layout: SkinLayout,
    ) -> Result<Self, BridgeError> {
        let mut robot = Self::open(config, layout)?;
        let deadline =
            Instant::now() + Duration::from_secs_f64(robot.config.watchdog.startup_timeout_s);
        loop {
            robot.take_samples(Instant::now());
            let missing = robot.streams_not_started();
            if missing.is_empty() {
                return Ok(robot);
            }
            if Instant::now() >= deadline {
                return Err(BridgeError::Ros2 {
                    what: format!(
                        "waiting {} s for the robot's sensors (domain {})",
                        robot.config.watchdog.startup_timeout_s,
                        robot.config.resolve_domain_id().unwrap_or(0)
                    ),
                    reason: format!(
                        "no usable sample on {}{}",
                        missing.join(", "),
                        robot
                            .rejections
                            .last
                            .as_ref()
                            .map(|r| format!("; last refused: {r}"))
                            .unwrap_or_default()
                    ),
                });
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// Sets everything up without waiting for the sensors.
    pub fn open(config: Ros2Config, layout: SkinLayout) -> Result<Self, BridgeError> {
        let (context, mut node) = open_node(&config, &config.node_name.clone())?;
        let hands = PerHand {
            left: hand_link(&mut node, &config, Hand::Left, &layout)?,
            right: hand_link(&mut node, &config, Hand::Right, &layout)?,
        };
        let gripper = advertise(
            &mut node,
            &config.gripper_width_topic,
            command_qos(config.command_depth),
        )?;
        Ok(Self {
            config,
            layout,
            hands,
            gripper,
            rejections: RejectionCounts::default(),
            start: Instant::now(),
            next_step: None,
            sensor_latencies_ms: None,
            stopped_for_stale: false,
            _node: node,
            _context: context,
        })
    }

    /// The configuration in use.
    pub fn config(&self) -> &Ros2Config {
        &self.config
    }

    /// Messages taken and refused so far, by cause.
    pub fn rejections(&self) -> &RejectionCounts {
        &self.rejections
    }

    /// From now on, note for every accepted sensor message how long after
    /// its header stamp it was taken, ms (meaningful when both clocks are
    /// one machine's, e.g. on loopback).
    pub fn record_sensor_latencies(&mut self) {
        self.sensor_latencies_ms = Some(Vec::new());
    }

    /// The latencies noted since [`Ros2Robot::record_sensor_latencies`],
    /// emptied.
    pub fn take_sensor_latencies_ms(&mut self) -> Vec<f64> {
        self.sensor_latencies_ms
            .as_mut()
            .map(std::mem::take)
            .unwrap_or_default()
    }

    /// The sensor streams that never delivered a usable sample.
    pub fn streams_not_started(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (_, link) in self.hands.iter() {
            for w in &link.watch {
                if !w.started() {
                    out.push(w.topic().to_string());
                }
            }
        }
        out
    }

    fn take_samples(&mut self, now: Instant) {
        let layout = &self.layout;
        let rejections = &mut self.rejections;
        let latencies = &mut self.sensor_latencies_ms;
        let wall_now_ns = latencies.as_ref().map(|_| wall_stamp_ns());
        for hand in Hand::BOTH {
            let link = &mut self.hands[hand];
            let HandLink {
                topics,
                wrench,
                pose,
                twist,
                skin,
                watch,
                latest,
                ..
            } = link;
            let world = &self.config.world_frame;
            let mut take =
                |w: &mut StreamWatch, stamp_ns: u64, result: Result<(), Rejection>| match result
                    .and_then(|()| w.check_order(stamp_ns))
                {
                    Ok(()) => {
                        w.mark(stamp_ns, now);
                        rejections.accepted += 1;
                        if let (Some(l), Some(wall)) = (latencies.as_mut(), wall_now_ns) {
                            l.push((wall as f64 - stamp_ns as f64) / 1e6);
                        }
                        true
                    }
                    Err(r) => {
                        rejections.record(&r);
                        w.refused(&r);
                        false
                    }
                };
            let mut bad = drain(wrench, DRAIN_LIMIT, |m, _| {
                let stamp = m.header.stamp.as_nanos();
                let parsed = wrench_from_msg(&m, &topics.wrench_topic, &topics.hand_frame);
                let (value, result) = split(parsed);
                if take(&mut watch[WRENCH], stamp, result) {
                    latest.wrist_wrench = value.unwrap_or(latest.wrist_wrench);
                }
            });
            bad += drain(pose, DRAIN_LIMIT, |m, _| {
                let stamp = m.header.stamp.as_nanos();
                let (value, result) = split(pose_from_msg(&m, &topics.pose_topic, world));
                if take(&mut watch[POSE], stamp, result) {
                    latest.pose = value.unwrap_or(latest.pose);
                }
            });
            bad += drain(twist, DRAIN_LIMIT, |m, _| {
                let stamp = m.header.stamp.as_nanos();
                let (value, result) = split(twist_from_msg(&m, &topics.twist_topic, world));
                if take(&mut watch[TWIST], stamp, result) {
                    latest.twist = value.unwrap_or(latest.twist);
                }
            });
            bad += drain(skin, DRAIN_LIMIT, |m, _| {
                let stamp = m.header.stamp.as_nanos();
                // Order first: a refused message must leave the frame alone,
                // and skin_from_msg writes it when it accepts.
                if let Err(r) = watch[SKIN].check_order(stamp) {
                    take(&mut watch[SKIN], stamp, Err(r));
                    return;
                }
                let result = skin_from_msg(
                    &m,
                    &topics.skin_topic,
                    hand.name(),
                    &topics.hand_frame,
                    layout,
                    &mut latest.skin,
                );
                take(&mut watch[SKIN], stamp, result);
            });
            for _ in 0..bad {
                rejections.record(&Rejection {
                    reason: RejectReason::Undecodable,
                    detail: format!(
                        "{} sensor topic: a sample could not be decoded",
                        hand.name()
                    ),
                });
            }
        }
    }

    fn check_fresh(&self, now: Instant) -> Result<(), RobotError> {
        for (_, link) in self.hands.iter() {
            for w in &link.watch {
                w.check_fresh(now)?;
            }
        }
        Ok(())
    }

    fn publish_twist(&self, hand: Hand, twist: &Twist, stamp_ns: u64) -> Result<(), RobotError> {
        let link = &self.hands[hand];
        let msg = twist_to_msg(twist, stamp_ns, &self.config.world_frame);
        link.cmd_twist
            .publish(msg)
            .map_err(|e| RobotError::Backend {
                backend: "ros2",
                message: format!("publishing {}: {e:?}", link.topics.cmd_twist_topic),
            })
    }

    /// Commands both hands to a zero twist (the safe stop), ignoring
    /// publishing errors: it is the last thing done before giving up.
    pub fn stop_hands(&self) {
        let stamp = wall_stamp_ns();
        for hand in Hand::BOTH {
            let _ = self.publish_twist(hand, &Twist::zero(), stamp);
        }
    }
}

impl Robot for Ros2Robot {
    fn name(&self) -> &str {
        "ros2"
    }

    fn skin_layout(&self, _hand: Hand) -> &SkinLayout {
        &self.layout
    }

    fn time_s(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    fn observe_into(&mut self, out: &mut Observation) -> Result<(), RobotError> {
        let now = Instant::now();
        self.take_samples(now);
        if let Err(e) = self.check_fresh(now) {
            if !self.stopped_for_stale {
                self.stop_hands();
                self.stopped_for_stale = true;
            }
            return Err(e);
        }
        self.stopped_for_stale = false;
        out.time_s = now.duration_since(self.start).as_secs_f64();
        for hand in Hand::BOTH {
            out.hands[hand].clone_from(&self.hands[hand].latest);
        }
        out.gripper = None;
        Ok(())
    }

    fn command(&mut self, command: &Command) -> Result<(), RobotError> {
        command.validate()?;
        let stamp = wall_stamp_ns();
        for hand in Hand::BOTH {
            match &command.hands[hand] {
                HandCommand::Hold => self.publish_twist(hand, &Twist::zero(), stamp)?,
                HandCommand::Twist(t) => self.publish_twist(hand, t, stamp)?,
                HandCommand::Pose(p) => {
                    let link = &self.hands[hand];
                    let msg = pose_to_msg(p, stamp, &self.config.world_frame);
                    link.cmd_pose
                        .publish(msg)
                        .map_err(|e| RobotError::Backend {
                            backend: "ros2",
                            message: format!("publishing {}: {e:?}", link.topics.cmd_pose_topic),
                        })?;
                }
            }
        }
        if let Some(width_m) = command.gripper_width_m {
            self.gripper
                .publish(Float64 { data: width_m })
                .map_err(|e| RobotError::Backend {
                    backend: "ros2",
                    message: format!("publishing {}: {e:?}", self.config.gripper_width_topic),
                })?;
        }
        Ok(())
    }

    fn step(&mut self, dt_s: f64) -> Result<(), RobotError> {
        check_step_dt(dt_s)?;
        let now = Instant::now();
        let target = self.next_step.unwrap_or(now) + Duration::from_secs_f64(dt_s);
        if target > now {
            std::thread::sleep(target - now);
            self.next_step = Some(target);
        } else {
            // Behind schedule (a slow cycle): start a new schedule from now
            // rather than rush to catch up.
            self.next_step = Some(now);
        }
        Ok(())
    }
}

impl Drop for Ros2Robot {
    fn drop(&mut self) {
        self.stop_hands();
    }
}
