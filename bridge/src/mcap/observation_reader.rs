//! Rebuilds the robot's [`Observation`]s from a recording written by
//! [`ObservationWriter`](super::ObservationWriter), frame by frame.
//!
//! A frame is the messages of the observation topics logged at one time:
//! it is complete once both hands' pose, velocity, wrist wrench and raw
//! skin have arrived (with the hand's latest cell frames, and the
//! gripper's state if it came). A frame that misses a part when the next
//! one begins, or when the file ends (a crash, a truncation), is dropped
//! and counted, never half-built.

use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

use handsight_robot::{
    EePose, GripperObservation, Hand, HandObservation, Observation, PerHand, SkinFrame, Twist,
    Wrench,
};
use nalgebra::Isometry3;

use super::msgs::geometry_msgs::{PoseArray, PoseStamped, TwistStamped, WrenchStamped};
use super::msgs::handsight_msgs::SkinFrame as SkinFrameMsg;
use super::msgs::sensor_msgs::JointState;
use super::observation_writer::GRIPPER_JOINT;
use super::robot_messages::{
    ee_pose_from_msg, isometry_from_msg, ns_to_time_s, skin_cells_from_msg, twist_from_msg,
    wrench_from_msg,
};
use super::topics::{self, hand_topic};
use super::{ReadStop, RecordedMessage, RecordingReader};
use crate::BridgeError;

#[derive(Debug)]
struct HandTopicNames {
    cell_poses: String,
    ee_pose: String,
    velocity: String,
    wrench: String,
    skin: String,
}

#[derive(Debug, Default)]
struct PartialHand {
    pose: Option<EePose>,
    twist: Option<Twist>,
    wrench: Option<Wrench>,
    skin: Option<SkinFrame>,
}

#[derive(Debug)]
struct PendingFrame {
    time_ns: u64,
    hands: PerHand<PartialHand>,
    gripper: Option<GripperObservation>,
}

/// Turns recorded messages into observations, one message at a time: feed
/// every message in file order to [`push`](Self::push); messages of other
/// topics are ignored.
#[derive(Debug)]
pub struct ObservationAssembler {
    names: PerHand<HandTopicNames>,
    cell_poses: PerHand<Option<Vec<Isometry3<f64>>>>,
    pending: Option<PendingFrame>,
    frames: u64,
    dropped_frames: u64,
}

impl Default for ObservationAssembler {
    fn default() -> Self {
        Self::new()
    }
}

impl ObservationAssembler {
    /// An assembler that has seen nothing.
    pub fn new() -> Self {
        let names = PerHand::from_fn(|hand| {
            let name = hand.name();
            HandTopicNames {
                cell_poses: hand_topic(name, topics::SKIN_CELL_POSES),
                ee_pose: hand_topic(name, topics::EE_POSE),
                velocity: hand_topic(name, topics::VELOCITY),
                wrench: hand_topic(name, topics::WRENCH),
                skin: hand_topic(name, topics::SKIN_RAW),
            }
        });
        Self {
            names,
            cell_poses: PerHand::default(),
            pending: None,
            frames: 0,
            dropped_frames: 0,
        }
    }

    /// Observations completed so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Frames dropped because a part was missing (the last one of a
    /// truncated file, or a gap in the recording).
    pub fn dropped_frames(&self) -> u64 {
        self.dropped_frames
    }

    /// Call when the input ends: an incomplete last frame is counted as
    /// dropped.
    pub fn finish(&mut self) {
        if self.pending.take().is_some() {
            self.dropped_frames += 1;
        }
    }

    /// Takes one message; returns the observation it completes, if any.
    /// A message of an observation topic that does not decode, or does not
    /// make a valid value, is an error naming its topic, time and field.
    pub fn push(&mut self, message: &RecordedMessage) -> Result<Option<Observation>, BridgeError> {
        let topic = &*message.topic;
        let t = message.log_time_ns;
        if topic == topics::GRIPPER_STATE {
            let state: JointState = message.decode()?;
            let gripper = gripper_from_state(&state, topic, t)?;
            self.frame_at(t).gripper = Some(gripper);
            return Ok(None);
        }
        let Some(hand) = Hand::BOTH.into_iter().find(|h| {
            let n = &self.names[*h];
            [&n.cell_poses, &n.ee_pose, &n.velocity, &n.wrench, &n.skin]
                .iter()
                .any(|name| name.as_str() == topic)
        }) else {
            return Ok(None);
        };
        let names = &self.names[hand];
        if topic == names.cell_poses {
            let array: PoseArray = message.decode()?;
            let poses = array
                .poses
                .iter()
                .enumerate()
                .map(|(k, p)| isometry_from_msg(p, topic, t, &format!("poses[{k}]")))
                .collect::<Result<Vec<_>, _>>()?;
            self.cell_poses[hand] = Some(poses);
            return Ok(None);
        }
        if topic == names.ee_pose {
            let msg: PoseStamped = message.decode()?;
            let pose = ee_pose_from_msg(&msg.pose, topic, t)?;
            self.frame_at(t).hands[hand].pose = Some(pose);
        } else if topic == names.velocity {
            let msg: TwistStamped = message.decode()?;
            self.frame_at(t).hands[hand].twist = Some(twist_from_msg(&msg.twist));
        } else if topic == names.wrench {
            let msg: WrenchStamped = message.decode()?;
            self.frame_at(t).hands[hand].wrench = Some(wrench_from_msg(&msg.wrench));
        } else {
            let msg: SkinFrameMsg = message.decode()?;
            let Some(poses) = &self.cell_poses[hand] else {
                return Err(BridgeError::BadRecordedValue {
                    topic: topic.to_string(),
                    time_ns: t,
                    field: "cells".into(),
                    reason: format!(
                        "no cell frames recorded on {} before this skin frame",
                        self.names[hand].cell_poses
                    ),
                });
            };
            let cells = skin_cells_from_msg(&msg, poses, topic, t)?;
            self.frame_at(t).hands[hand].skin = Some(SkinFrame { cells });
        }
        Ok(self.take_if_complete())
    }

    /// The pending frame at `time_ns`, starting a new one (and dropping an
    /// incomplete older one) when the time moves on.
    fn frame_at(&mut self, time_ns: u64) -> &mut PendingFrame {
        if self.pending.as_ref().is_some_and(|p| p.time_ns != time_ns) {
            self.pending = None;
            self.dropped_frames += 1;
        }
        self.pending.get_or_insert_with(|| PendingFrame {
            time_ns,
            hands: PerHand::default(),
            gripper: None,
        })
    }

    fn take_if_complete(&mut self) -> Option<Observation> {
        let pending = self.pending.as_ref()?;
        let complete = pending.hands.iter().all(|(_, h)| {
            h.pose.is_some() && h.twist.is_some() && h.wrench.is_some() && h.skin.is_some()
        });
        if !complete {
            return None;
        }
        let pending = self.pending.take()?;
        let hands = pending.hands.map(|_, h| HandObservation {
            pose: h.pose.unwrap_or_default(),
            twist: h.twist.unwrap_or_default(),
            wrist_wrench: h.wrench.unwrap_or_default(),
            skin: h.skin.unwrap_or_default(),
        });
        let mut observation = Observation::new(ns_to_time_s(pending.time_ns), hands);
        observation.gripper = pending.gripper;
        self.frames += 1;
        Some(observation)
    }
}

fn gripper_from_state(
    state: &JointState,
    topic: &str,
    time_ns: u64,
) -> Result<GripperObservation, BridgeError> {
    let bad = |reason: String| BridgeError::BadRecordedValue {
        topic: topic.to_string(),
        time_ns,
        field: "name/position/effort".into(),
        reason,
    };
    let Some(i) = state.name.iter().position(|n| n == GRIPPER_JOINT) else {
        return Err(bad(format!("no joint named {GRIPPER_JOINT:?}")));
    };
    match (state.position.get(i), state.effort.get(i)) {
        (Some(&width_m), Some(&force_n)) => Ok(GripperObservation { width_m, force_n }),
        _ => Err(bad(format!(
            "joint {GRIPPER_JOINT:?} needs a position (width, m) and an effort (force, N)"
        ))),
    }
}

/// Reads the observations of a recording in order. It yields each
/// complete frame; at damage it stops, and [`stop`](Self::stop) says
/// where. A message that decodes to an invalid value is yielded as an
/// `Err` and reading goes on with the next.
pub struct ObservationReader<R: Read> {
    reader: RecordingReader<R>,
    assembler: ObservationAssembler,
}

impl ObservationReader<BufReader<File>> {
    /// Opens the recording at `path`.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, BridgeError> {
        Ok(Self::new(RecordingReader::open(path)?))
    }
}

impl<R: Read> ObservationReader<R> {
    /// Reads the observations of `reader`'s recording.
    pub fn new(reader: RecordingReader<R>) -> Self {
        Self {
            reader,
            assembler: ObservationAssembler::new(),
        }
    }

    /// Where reading stopped early, once iteration ended; `None` for a
    /// whole recording.
    pub fn stop(&self) -> Option<&ReadStop> {
        self.reader.stop()
    }

    /// The metadata records read so far (the mission configuration comes
    /// first, so it is there after the first frame).
    pub fn metadata(&self) -> &[(String, std::collections::BTreeMap<String, String>)] {
        self.reader.metadata()
    }

    /// Frames dropped for a missing part.
    pub fn dropped_frames(&self) -> u64 {
        self.assembler.dropped_frames()
    }
}

impl<R: Read> Iterator for ObservationReader<R> {
    type Item = Result<Observation, BridgeError>;

    fn next(&mut self) -> Option<Self::Item> {
        loop {
            let Some(message) = self.reader.next() else {
                self.assembler.finish();
                return None;
            };
            match self.assembler.push(&message) {
                Ok(Some(observation)) => return Some(Ok(observation)),
                Ok(None) => {}
                Err(error) => return Some(Err(error)),
            }
        }
    }
}
