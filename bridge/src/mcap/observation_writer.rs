//! Records the robot boundary: each frame's [`Observation`] and each
//! cycle's [`Command`] on the standard topics, so that
//! [`ObservationReader`](super::ObservationReader) can rebuild the
//! observations from the file.
//!
//! Per hand `h` (`left`, `right`), every frame, all stamped with the
//! observation's time (also the log time):
//!
//! | topic | type | content |
//! | --- | --- | --- |
//! | `/tf` | `tf2_msgs/TFMessage` | `world` -> `h_hand` for both hands |
//! | `/h/skin/cell_poses` | `geometry_msgs/PoseArray` | the cell frames in `h_hand`; written on the first frame and whenever they change (transient local) |
//! | `/h/ee_pose` | `geometry_msgs/PoseStamped` | hand pose, `world` |
//! | `/h/velocity` | `geometry_msgs/TwistStamped` | measured hand twist, `world` |
//! | `/h/wrench` | `geometry_msgs/WrenchStamped` | wrist F/T, `h_hand` |
//! | `/h/skin/raw` | `handsight_msgs/SkinFrame` | per cell proximity, distance (NaN: nothing), 3 forces, valid |
//! | `/gripper/state` | `sensor_msgs/JointState` | joint `gripper`: width (m) as position, force (N) as effort; only once a frame has a gripper |
//!
//! Commands, per hand: a twist (and `Hold`, which stops the set-point, as
//! a zero twist) on `/h/cmd_twist`; a pose target on `/h/cmd_pose`
//! (`geometry_msgs/PoseStamped`); a gripper width on `/gripper/command`
//! (`JointState`, position).

use std::io::{Seek, Write};

use handsight_robot::{Command, Hand, HandCommand, Observation, PerHand, Twist};
use nalgebra::Isometry3;

use super::msgs::geometry_msgs::{
    PoseArray, PoseStamped, Transform, TransformStamped, TwistStamped, Vector3, WrenchStamped,
};
use super::msgs::handsight_msgs::SkinFrame as SkinFrameMsg;
use super::msgs::sensor_msgs::JointState;
use super::msgs::std_msgs::Header;
use super::msgs::tf2_msgs::TFMessage;
use super::robot_messages::{
    ee_pose_msg, hand_frame, pose_msg, skin_frame_msg, time_s_to_ns, twist_msg, wrench_msg,
    WORLD_FRAME,
};
use super::topics::{self, hand_topic};
use super::{Recorder, TopicHandle};
use crate::BridgeError;

/// The name of the gripper's joint in `/gripper/*` `JointState`s.
pub const GRIPPER_JOINT: &str = "gripper";

#[derive(Debug)]
struct HandTopics {
    cell_poses: TopicHandle<PoseArray>,
    ee_pose: TopicHandle<PoseStamped>,
    velocity: TopicHandle<TwistStamped>,
    wrench: TopicHandle<WrenchStamped>,
    skin: TopicHandle<SkinFrameMsg>,
    cmd_twist: TopicHandle<TwistStamped>,
    cmd_pose: Option<TopicHandle<PoseStamped>>,
}

/// Writes observations and commands to a [`Recorder`]. Register once, then
/// call [`write_observation`](Self::write_observation) and
/// [`write_command`](Self::write_command) every cycle.
#[derive(Debug)]
pub struct ObservationWriter {
    tf: TopicHandle<TFMessage>,
    hands: PerHand<HandTopics>,
    gripper_state: Option<TopicHandle<JointState>>,
    gripper_command: Option<TopicHandle<JointState>>,
    last_cell_poses: PerHand<Option<Vec<Isometry3<f64>>>>,
}

impl ObservationWriter {
    /// Registers the topics every frame has (the gripper's and pose
    /// commands' are registered when first needed).
    pub fn register<W: Write + Seek>(recorder: &mut Recorder<W>) -> Result<Self, BridgeError> {
        let tf = recorder.add_topic(topics::TF, topics::SENSOR_QOS)?;
        let mut hand = |hand: Hand| -> Result<HandTopics, BridgeError> {
            let name = hand.name();
            Ok(HandTopics {
                cell_poses: recorder.add_topic(
                    &hand_topic(name, topics::SKIN_CELL_POSES),
                    topics::LATCHED_QOS,
                )?,
                ee_pose: recorder
                    .add_topic(&hand_topic(name, topics::EE_POSE), topics::SENSOR_QOS)?,
                velocity: recorder
                    .add_topic(&hand_topic(name, topics::VELOCITY), topics::SENSOR_QOS)?,
                wrench: recorder
                    .add_topic(&hand_topic(name, topics::WRENCH), topics::SENSOR_QOS)?,
                skin: recorder
                    .add_topic(&hand_topic(name, topics::SKIN_RAW), topics::SENSOR_QOS)?,
                cmd_twist: recorder
                    .add_topic(&hand_topic(name, topics::CMD_TWIST), topics::COMMAND_QOS)?,
                cmd_pose: None,
            })
        };
        let hands = PerHand::new(hand(Hand::Left)?, hand(Hand::Right)?);
        Ok(Self {
            tf,
            hands,
            gripper_state: None,
            gripper_command: None,
            last_cell_poses: PerHand::default(),
        })
    }

    /// Writes one frame, stamped and logged at `observation.time_s`;
    /// returns how many messages it wrote. Refuses a negative or
    /// non-finite time.
    pub fn write_observation<W: Write + Seek>(
        &mut self,
        recorder: &mut Recorder<W>,
        observation: &Observation,
    ) -> Result<u64, BridgeError> {
        let t_ns = time_s_to_ns("observation.time_s", observation.time_s)?;
        let mut written = 0;
        let transforms = observation
            .hands
            .iter()
            .map(|(hand, obs)| {
                let p = obs.pose.position_m;
                TransformStamped {
                    header: Header::new(t_ns, WORLD_FRAME),
                    child_frame_id: hand_frame(hand.name()),
                    transform: Transform {
                        translation: Vector3 {
                            x: p.x,
                            y: p.y,
                            z: p.z,
                        },
                        rotation: ee_pose_msg(&obs.pose).orientation,
                    },
                }
            })
            .collect();
        recorder.write(&self.tf, t_ns, t_ns, &TFMessage { transforms })?;
        written += 1;
        if let Some(gripper) = &observation.gripper {
            let topic = match self.gripper_state {
                Some(topic) => topic,
                None => *self
                    .gripper_state
                    .insert(recorder.add_topic(topics::GRIPPER_STATE, topics::SENSOR_QOS)?),
            };
            let state = JointState {
                header: Header::new(t_ns, WORLD_FRAME),
                name: vec![GRIPPER_JOINT.into()],
                position: vec![gripper.width_m],
                velocity: Vec::new(),
                effort: vec![gripper.force_n],
            };
            recorder.write(&topic, t_ns, t_ns, &state)?;
            written += 1;
        }
        for (hand, obs) in observation.hands.iter() {
            let topics = &self.hands[hand];
            let frame = hand_frame(hand.name());
            let cell_poses: Vec<Isometry3<f64>> =
                obs.skin.cells.iter().map(|c| c.pose_in_hand).collect();
            if self.last_cell_poses[hand].as_ref() != Some(&cell_poses) {
                let poses = cell_poses
                    .iter()
                    .map(|p| pose_msg(&p.translation.vector, &p.rotation))
                    .collect();
                let header = Header::new(t_ns, frame.clone());
                recorder.write(&topics.cell_poses, t_ns, t_ns, &PoseArray { header, poses })?;
                self.last_cell_poses[hand] = Some(cell_poses);
                written += 1;
            }
            let world = Header::new(t_ns, WORLD_FRAME);
            let pose = PoseStamped {
                header: world.clone(),
                pose: ee_pose_msg(&obs.pose),
            };
            recorder.write(&topics.ee_pose, t_ns, t_ns, &pose)?;
            let velocity = TwistStamped {
                header: world,
                twist: twist_msg(&obs.twist),
            };
            recorder.write(&topics.velocity, t_ns, t_ns, &velocity)?;
            let wrench = WrenchStamped {
                header: Header::new(t_ns, frame.clone()),
                wrench: wrench_msg(&obs.wrist_wrench),
            };
            recorder.write(&topics.wrench, t_ns, t_ns, &wrench)?;
            let skin = skin_frame_msg(Header::new(t_ns, frame), hand.name(), &obs.skin.cells);
            recorder.write(&topics.skin, t_ns, t_ns, &skin)?;
            written += 4;
        }
        Ok(written)
    }

    /// Writes one cycle's command, stamped and logged at `time_s` (the
    /// observation it answered); returns how many messages it wrote.
    pub fn write_command<W: Write + Seek>(
        &mut self,
        recorder: &mut Recorder<W>,
        time_s: f64,
        command: &Command,
    ) -> Result<u64, BridgeError> {
        let t_ns = time_s_to_ns("command time_s", time_s)?;
        let mut written = 0;
        for (hand, hand_command) in command.hands.iter() {
            let header = Header::new(t_ns, WORLD_FRAME);
            let topics = &mut self.hands[hand];
            match hand_command {
                HandCommand::Hold | HandCommand::Twist(_) => {
                    let twist = match hand_command {
                        HandCommand::Twist(t) => *t,
                        _ => Twist::zero(),
                    };
                    let msg = TwistStamped {
                        header,
                        twist: twist_msg(&twist),
                    };
                    recorder.write(&topics.cmd_twist, t_ns, t_ns, &msg)?;
                }
                HandCommand::Pose(target) => {
                    let topic = match topics.cmd_pose {
                        Some(topic) => topic,
                        None => *topics.cmd_pose.insert(recorder.add_topic(
                            &hand_topic(hand.name(), topics::CMD_POSE),
                            topics::COMMAND_QOS,
                        )?),
                    };
                    let msg = PoseStamped {
                        header,
                        pose: ee_pose_msg(target),
                    };
                    recorder.write(&topic, t_ns, t_ns, &msg)?;
                }
            }
            written += 1;
        }
        if let Some(width_m) = command.gripper_width_m {
            let topic = match self.gripper_command {
                Some(topic) => topic,
                None => *self
                    .gripper_command
                    .insert(recorder.add_topic(topics::GRIPPER_COMMAND, topics::COMMAND_QOS)?),
            };
            let msg = JointState {
                header: Header::new(t_ns, WORLD_FRAME),
                name: vec![GRIPPER_JOINT.into()],
                position: vec![width_m],
                velocity: Vec::new(),
                effort: Vec::new(),
            };
            recorder.write(&topic, t_ns, t_ns, &msg)?;
            written += 1;
        }
        Ok(written)
    }
}
