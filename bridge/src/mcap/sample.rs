//! A synthetic recording of every topic type at the rates of a 100 Hz
//! mission, deterministic (no randomness): for the Python readers' check,
//! the round-trip tests and the recording benchmark, until real missions
//! record themselves.

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use super::msgs::builtin_interfaces::Duration;
use super::msgs::geometry_msgs::{
    Point, Pose, PoseStamped, Quaternion, Transform, TransformStamped, Twist, TwistStamped,
    Vector3, Wrench, WrenchStamped,
};
use super::msgs::handsight_msgs::{ClassifierBelief, MissionOutcome, SkinFrame, TreeTransition};
use super::msgs::sensor_msgs::{tactile_cloud, ColoredPoint, PointCloud2};
use super::msgs::std_msgs::{ColorRGBA, Header};
use super::msgs::tf2_msgs::TFMessage;
use super::msgs::visualization_msgs::{Marker, MarkerArray};
use super::topics::{self, hand_topic, HANDS};
use super::{Recorder, TopicHandle};
use crate::BridgeError;

/// Control period of the synthetic mission, ns (100 Hz).
pub const CYCLE_NS: u64 = 10_000_000;
/// Skin cells per hand.
pub const CELLS_PER_HAND: usize = 44;
/// Voxels in each map snapshot.
pub const MAP_VOXELS: usize = 400;

/// The per-hand topics.
#[derive(Clone, Copy, Debug)]
pub struct HandTopics {
    /// `/{hand}/wrench`.
    pub wrench: TopicHandle<WrenchStamped>,
    /// `/{hand}/ee_pose`.
    pub ee_pose: TopicHandle<PoseStamped>,
    /// `/{hand}/cmd_twist`.
    pub cmd_twist: TopicHandle<TwistStamped>,
    /// `/{hand}/skin/raw`.
    pub skin_raw: TopicHandle<SkinFrame>,
    /// `/{hand}/skin/cloud`.
    pub skin_cloud: TopicHandle<PointCloud2>,
    /// `/{hand}/virtual_wrench`.
    pub virtual_wrench: TopicHandle<WrenchStamped>,
}

/// Every topic of a handsight recording, registered.
#[derive(Clone, Copy, Debug)]
pub struct MissionTopics {
    /// `/tf`.
    pub tf: TopicHandle<TFMessage>,
    /// Left and right hand topics.
    pub hands: [HandTopics; 2],
    /// `/map/voxels`.
    pub map_voxels: TopicHandle<MarkerArray>,
    /// `/perception/beliefs`.
    pub beliefs: TopicHandle<ClassifierBelief>,
    /// `/tree/transitions`.
    pub tree_transitions: TopicHandle<TreeTransition>,
    /// `/mission/outcome`.
    pub mission_outcome: TopicHandle<MissionOutcome>,
}

impl MissionTopics {
    /// Registers every topic of [`topics`] with its type and QoS.
    pub fn register<W: Write + Seek>(recorder: &mut Recorder<W>) -> Result<Self, BridgeError> {
        let mut hand = |name: &str| -> Result<HandTopics, BridgeError> {
            Ok(HandTopics {
                wrench: recorder
                    .add_topic(&hand_topic(name, topics::WRENCH), topics::SENSOR_QOS)?,
                ee_pose: recorder
                    .add_topic(&hand_topic(name, topics::EE_POSE), topics::SENSOR_QOS)?,
                cmd_twist: recorder
                    .add_topic(&hand_topic(name, topics::CMD_TWIST), topics::COMMAND_QOS)?,
                skin_raw: recorder
                    .add_topic(&hand_topic(name, topics::SKIN_RAW), topics::SENSOR_QOS)?,
                skin_cloud: recorder
                    .add_topic(&hand_topic(name, topics::SKIN_CLOUD), topics::SENSOR_QOS)?,
                virtual_wrench: recorder.add_topic(
                    &hand_topic(name, topics::VIRTUAL_WRENCH),
                    topics::SENSOR_QOS,
                )?,
            })
        };
        let hands = [hand(HANDS[0])?, hand(HANDS[1])?];
        Ok(Self {
            tf: recorder.add_topic(topics::TF, topics::SENSOR_QOS)?,
            hands,
            map_voxels: recorder.add_topic(topics::MAP_VOXELS, topics::COMMAND_QOS)?,
            beliefs: recorder.add_topic(topics::BELIEFS, topics::EVENT_QOS)?,
            tree_transitions: recorder.add_topic(topics::TREE_TRANSITIONS, topics::EVENT_QOS)?,
            mission_outcome: recorder.add_topic(topics::MISSION_OUTCOME, topics::EVENT_QOS)?,
        })
    }
}

/// The synthetic mission's messages, cycle by cycle; keeps the skin and
/// map buffers between cycles.
#[derive(Debug)]
pub struct SampleMission {
    skin: SkinFrame,
    cloud_points: Vec<ColoredPoint>,
    map: MarkerArray,
}

impl Default for SampleMission {
    fn default() -> Self {
        Self::new()
    }
}

impl SampleMission {
    /// A mission at cycle 0.
    pub fn new() -> Self {
        Self {
            skin: SkinFrame {
                proximity_raw: vec![0.0; CELLS_PER_HAND],
                distance_m: vec![0.0; CELLS_PER_HAND],
                forces_n: vec![0.0; 3 * CELLS_PER_HAND],
                valid: vec![true; CELLS_PER_HAND],
                ..SkinFrame::default()
            },
            cloud_points: vec![ColoredPoint::default(); CELLS_PER_HAND],
            map: MarkerArray {
                markers: vec![Marker {
                    ns: "voxels".into(),
                    r#type: Marker::CUBE_LIST,
                    action: Marker::ADD,
                    scale: Vector3 {
                        x: 0.02,
                        y: 0.02,
                        z: 0.02,
                    },
                    color: ColorRGBA {
                        r: 0.2,
                        g: 0.6,
                        b: 1.0,
                        a: 0.8,
                    },
                    lifetime: Duration::default(),
                    points: vec![Point::default(); MAP_VOXELS],
                    colors: vec![ColorRGBA::default(); MAP_VOXELS],
                    ..Marker::default()
                }],
            },
        }
    }

    /// Writes cycle `cycle` (time `cycle * CYCLE_NS`): `/tf` and the six
    /// per-hand topics every cycle, beliefs every 10th, a tree transition
    /// every 25th, the map every 100th. Returns the messages written.
    pub fn write_cycle<W: Write + Seek>(
        &mut self,
        recorder: &mut Recorder<W>,
        topics: &MissionTopics,
        cycle: u64,
    ) -> Result<u32, BridgeError> {
        let t_ns = cycle * CYCLE_NS;
        let t = t_ns as f64 * 1e-9;
        let mut written = 0;
        let mut transforms = Vec::with_capacity(2);
        for (h, hand) in HANDS.iter().enumerate() {
            let side = if h == 0 { 1.0 } else { -1.0 };
            let frame = format!("{hand}_hand");
            let header = Header::new(t_ns, frame.clone());
            let pose = Pose {
                position: Point {
                    x: 0.4 + 0.1 * (0.5 * t).sin(),
                    y: side * 0.25,
                    z: 0.3 + 0.05 * (0.3 * t).cos(),
                },
                orientation: Quaternion {
                    x: 0.0,
                    y: (0.05 * t).sin(),
                    z: 0.0,
                    w: (0.05 * t).cos(),
                },
            };
            transforms.push(TransformStamped {
                header: Header::new(t_ns, "world"),
                child_frame_id: frame.clone(),
                transform: Transform {
                    translation: Vector3 {
                        x: pose.position.x,
                        y: pose.position.y,
                        z: pose.position.z,
                    },
                    rotation: pose.orientation,
                },
            });
            let wrench = Wrench {
                force: Vector3 {
                    x: 0.1 * t.sin(),
                    y: 0.0,
                    z: -2.0 - 0.5 * (2.0 * t).sin(),
                },
                torque: Vector3 {
                    x: 0.01 * t.cos(),
                    y: 0.02,
                    z: 0.0,
                },
            };
            let topic = &topics.hands[h];
            let stamped = WrenchStamped {
                header: header.clone(),
                wrench,
            };
            recorder.write(&topic.wrench, t_ns, t_ns, &stamped)?;
            recorder.write(
                &topic.ee_pose,
                t_ns,
                t_ns,
                &PoseStamped {
                    header: Header::new(t_ns, "world"),
                    pose,
                },
            )?;
            recorder.write(
                &topic.cmd_twist,
                t_ns,
                t_ns,
                &TwistStamped {
                    header: header.clone(),
                    twist: Twist {
                        linear: Vector3 {
                            x: 0.05 * (0.5 * t).cos(),
                            y: 0.0,
                            z: -0.015 * (0.3 * t).sin(),
                        },
                        angular: Vector3::default(),
                    },
                },
            )?;
            for k in 0..CELLS_PER_HAND {
                let phase = t + k as f64 * 0.1;
                let proximity = 0.5 + 0.5 * phase.sin();
                self.skin.proximity_raw[k] = proximity;
                self.skin.distance_m[k] = if proximity > 0.1 {
                    0.05 * (1.0 - proximity)
                } else {
                    f64::NAN
                };
                for e in 0..3 {
                    self.skin.forces_n[3 * k + e] = (0.2 * (phase + e as f64).cos()).max(0.0);
                }
                self.skin.valid[k] = !(cycle + k as u64).is_multiple_of(97);
                self.cloud_points[k] = ColoredPoint {
                    xyz: [
                        0.01 * (k % 11) as f32,
                        0.01 * (k / 11) as f32,
                        (0.05 * (1.0 - proximity)) as f32,
                    ],
                    rgb: [
                        (255.0 * proximity) as u8,
                        64,
                        (255.0 * (1.0 - proximity)) as u8,
                    ],
                };
            }
            self.skin.header = header.clone();
            self.skin.hand = (*hand).to_string();
            recorder.write(&topic.skin_raw, t_ns, t_ns, &self.skin)?;
            let cloud = tactile_cloud(header.clone(), &self.cloud_points);
            recorder.write(&topic.skin_cloud, t_ns, t_ns, &cloud)?;
            recorder.write(
                &topic.virtual_wrench,
                t_ns,
                t_ns,
                &WrenchStamped {
                    header,
                    wrench: Wrench {
                        force: Vector3 {
                            x: 0.0,
                            y: 0.0,
                            z: self.skin.forces_n.iter().sum::<f64>(),
                        },
                        torque: Vector3::default(),
                    },
                },
            )?;
            written += 6;
        }
        recorder.write(&topics.tf, t_ns, t_ns, &TFMessage { transforms })?;
        written += 1;
        if cycle.is_multiple_of(10) {
            let p = (0.5 + 0.4 * (0.1 * t).sin()) as f32;
            recorder.write(
                &topics.beliefs,
                t_ns,
                t_ns,
                &ClassifierBelief {
                    header: Header::new(t_ns, "world"),
                    classifier: "object".into(),
                    labels: vec!["target".into(), "distractor".into()],
                    probabilities: vec![p, 1.0 - p],
                    decision: if p > 0.8 {
                        "target".into()
                    } else {
                        String::new()
                    },
                    confidence: if p > 0.8 { p } else { 0.0 },
                    window_count: (cycle / 10) as u32,
                    ..Default::default()
                },
            )?;
            written += 1;
        }
        if cycle.is_multiple_of(25) {
            let status =
                [TreeTransition::RUNNING, TreeTransition::SUCCESS][(cycle / 25 % 2) as usize];
            recorder.write(
                &topics.tree_transitions,
                t_ns,
                t_ns,
                &TreeTransition {
                    header: Header::new(t_ns, ""),
                    tree_id: "Retrieve".into(),
                    node_uid: (cycle / 25 % 7) as u16,
                    node_name: "ZigZagSearch".into(),
                    node_path: "Retrieve/Search/ZigZagSearch".into(),
                    previous_status: if status == TreeTransition::RUNNING {
                        TreeTransition::IDLE
                    } else {
                        TreeTransition::RUNNING
                    },
                    status,
                },
            )?;
            written += 1;
        }
        if cycle.is_multiple_of(100) {
            let marker = &mut self.map.markers[0];
            marker.header = Header::new(t_ns, "world");
            for (i, (point, color)) in marker.points.iter_mut().zip(&mut marker.colors).enumerate()
            {
                *point = Point {
                    x: 0.02 * (i % 20) as f64,
                    y: 0.02 * (i / 20) as f64,
                    z: 0.01 * ((i as f64 + t).sin() + 1.0),
                };
                *color = ColorRGBA {
                    r: (i % 3) as f32 * 0.5,
                    g: 0.5,
                    b: 1.0,
                    a: 1.0,
                };
            }
            recorder.write(&topics.map_voxels, t_ns, t_ns, &self.map)?;
            written += 1;
        }
        Ok(written)
    }
}

/// Writes a whole synthetic mission of `cycles` control cycles into
/// `recorder`: the mission configuration as metadata, every cycle, and a
/// mission outcome at the end. Returns the messages written.
pub fn write_sample_mission<W: Write + Seek>(
    recorder: &mut Recorder<W>,
    cycles: u64,
) -> Result<u64, BridgeError> {
    recorder.write_metadata(
        topics::MISSION_CONFIG_METADATA,
        BTreeMap::from([
            ("mission".to_string(), "synthetic_sample".to_string()),
            ("control_rate_hz".to_string(), "100".to_string()),
            ("cycles".to_string(), cycles.to_string()),
        ]),
    )?;
    let topics = MissionTopics::register(recorder)?;
    let mut mission = SampleMission::new();
    let mut written = 0u64;
    for cycle in 0..cycles {
        written += u64::from(mission.write_cycle(recorder, &topics, cycle)?);
    }
    let end_ns = cycles * CYCLE_NS;
    recorder.write(
        &topics.mission_outcome,
        end_ns,
        end_ns,
        &MissionOutcome {
            header: Header::new(end_ns, ""),
            mission: "synthetic_sample".into(),
            result: MissionOutcome::SUCCEEDED,
            reason: "synthetic recording: every topic type written".into(),
            duration_s: end_ns as f64 * 1e-9,
        },
    )?;
    Ok(written + 1)
}

/// Writes `frames` synthetic frames of the robot boundary through
/// [`ObservationWriter`](super::ObservationWriter), with the devices and
/// commands a short simulated mission does not use (a gripper's state and
/// width command, pose targets), so the Python readers check those types
/// too. Deterministic; returns the messages written.
pub fn write_sample_robot_boundary<W: Write + Seek>(
    recorder: &mut Recorder<W>,
    frames: u64,
) -> Result<u64, BridgeError> {
    use handsight_robot::{
        Command, EePose, GripperObservation, HandCommand, HandObservation, Observation, PerHand,
        SkinLayout, Twist as RobotTwist,
    };
    use nalgebra::{UnitQuaternion, Vector3 as NaVector3};

    let layout = SkinLayout::tomm_hand();
    let mut writer = super::ObservationWriter::register(recorder)?;
    let mut written = 0;
    for i in 0..frames {
        let t = i as f64 * CYCLE_NS as f64 * 1e-9;
        let pose = |y: f64| {
            EePose::new(
                NaVector3::new(0.3 + 0.05 * t.sin(), y, 0.1),
                UnitQuaternion::from_euler_angles(0.0, 0.0, 0.2 * t),
            )
        };
        let mut hands = PerHand::new(
            HandObservation::idle(pose(0.2), &layout),
            HandObservation::idle(pose(-0.2), &layout),
        );
        for (k, cell) in hands.left.skin.cells.iter_mut().enumerate() {
            let s = (3.0 * t + 0.3 * k as f64).sin();
            cell.proximity_raw = 0.5 + 0.5 * s;
            cell.distance_m = (s > 0.0).then_some(0.02 * s);
            cell.forces_n = [0.1 * (1.0 + s), 0.0, 0.05];
            cell.valid = k != 3;
        }
        let mut observation = Observation::new(t, hands);
        observation.gripper = Some(GripperObservation {
            width_m: 0.04 + 0.01 * t.cos(),
            force_n: 2.0 + t.sin(),
        });
        written += writer.write_observation(recorder, &observation)?;
        let mut command = Command::hold();
        command.hands.left = HandCommand::Twist(RobotTwist::new(
            NaVector3::new(0.02, 0.0, 0.0),
            NaVector3::zeros(),
        ));
        command.hands.right = HandCommand::Pose(pose(-0.25));
        command.gripper_width_m = Some(0.03);
        written += writer.write_command(recorder, t, &command)?;
    }
    Ok(written)
}
