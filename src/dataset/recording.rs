//! One data-set recording as MCAP: the observation topics of the hands that
//! a segment uses (`/{hand}/skin/raw`, `/{hand}/ee_pose`, `/{hand}/wrench`,
//! in the bridge's ROS 2 conventions), and the labels as a metadata record
//! named [`LABELS_METADATA`] holding the recording's seed, split and its
//! segments as JSON.
//!
//! A segment is one classified motion (a push, a re-push, a bimanual
//! squeeze, or a negative that meets nothing): its time span, its hands and
//! its truth. Reading a recording rebuilds the hands' observations frame by
//! frame, computes the classifier's frame features and cuts each segment
//! into windows, so training reads MCAP directly.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{bail, Context};
use handsight_bridge::mcap::msgs::builtin_interfaces::Time;
use handsight_bridge::mcap::msgs::geometry_msgs::{
    Point, Pose, PoseStamped, Quaternion, Vector3 as RosVector3, Wrench as RosWrench, WrenchStamped,
};
use handsight_bridge::mcap::msgs::handsight_msgs::SkinFrame as RosSkinFrame;
use handsight_bridge::mcap::msgs::std_msgs::Header;
use handsight_bridge::mcap::topics::{hand_topic, EE_POSE, SENSOR_QOS, SKIN_RAW, WRENCH};
use handsight_bridge::mcap::{Recorder, RecorderOptions, RecordingReader, TopicHandle};
use handsight_perception::{
    contact_onset, frame_features, Availability, ContactConfig, Example, Label,
    RepresentationConfig, WeightClass, Window, WindowingConfig,
};
use handsight_robot::{
    EePose, Hand, HandObservation, PerHand, SkinCellReading, SkinFrame, SkinLayout, Twist, Wrench,
};
use nalgebra::{Quaternion as NaQuaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::config::Split;

/// The metadata record that carries a recording's labels.
pub const LABELS_METADATA: &str = "handsight.dataset_labels";

/// What a segment's motion was.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentKind {
    /// The first push after contact detection fired.
    Push,
    /// A push after moving round the object.
    Repush,
    /// Both hands closing on the object (bimanual verification).
    Squeeze,
    /// A motion that meets no object (empty space or the table).
    Negative,
}

/// What made a recording.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecordingSource {
    /// `handsight dataset generate`: one object, scripted sweeps, pushes
    /// and a squeeze.
    #[default]
    Generated,
    /// A simulated mission's own pushes and verification squeezes
    /// (`handsight campaign --harvest`), labelled from the simulator.
    Mission,
}

impl RecordingSource {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Generated => "generated",
            Self::Mission => "mission",
        }
    }
}

/// One labelled motion in a recording.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// First frame, ns on the recording clock.
    pub start_ns: u64,
    /// Last frame, ns.
    pub end_ns: u64,
    /// The hands whose tokens are active (`left`, `right` or both).
    pub hands: Vec<String>,
    /// The motion.
    pub kind: SegmentKind,
    /// Object class index (catalogue order; 33 is negative).
    pub object_class: usize,
    /// Object name (`negative` for none).
    pub object_name: String,
    /// Weight class.
    pub weight_class: WeightClass,
}

/// A recording's labels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordingLabels {
    /// The recording's seed (scene, noise, motions).
    pub seed: u64,
    /// Its split.
    pub split: Split,
    /// What made it (recordings from before the field: the generator).
    #[serde(default)]
    pub source: RecordingSource,
    /// Its segments, in time order.
    pub segments: Vec<Segment>,
}

/// Writes the observation topics of a recording.
pub struct RecordingWriter {
    recorder: Recorder,
    topics: PerHand<HandTopics>,
}

struct HandTopics {
    skin: TopicHandle<RosSkinFrame>,
    pose: TopicHandle<PoseStamped>,
    wrench: TopicHandle<WrenchStamped>,
}

fn time_ns(t_s: f64) -> u64 {
    (t_s * 1e9).round().max(0.0) as u64
}

impl RecordingWriter {
    /// A new recording at `path`.
    pub fn create(path: &Path) -> anyhow::Result<Self> {
        let mut recorder = Recorder::create(path, RecorderOptions::default())
            .with_context(|| format!("creating {}", path.display()))?;
        let mut make = |hand: Hand| -> anyhow::Result<HandTopics> {
            let name = hand.name();
            Ok(HandTopics {
                skin: recorder.add_topic(&hand_topic(name, SKIN_RAW), SENSOR_QOS)?,
                pose: recorder.add_topic(&hand_topic(name, EE_POSE), SENSOR_QOS)?,
                wrench: recorder.add_topic(&hand_topic(name, WRENCH), SENSOR_QOS)?,
            })
        };
        let topics = PerHand::new(make(Hand::Left)?, make(Hand::Right)?);
        Ok(Self { recorder, topics })
    }

    /// Writes one hand's observation at time `t_s`.
    pub fn write_hand(
        &mut self,
        t_s: f64,
        hand: Hand,
        obs: &HandObservation,
    ) -> anyhow::Result<()> {
        let ns = time_ns(t_s);
        let name = hand.name();
        let header = Header {
            stamp: Time::from_nanos(ns),
            frame_id: format!("{name}_hand"),
        };
        let cells = &obs.skin.cells;
        let skin = RosSkinFrame {
            header: header.clone(),
            hand: name.to_string(),
            proximity_raw: cells.iter().map(|c| c.proximity_raw).collect(),
            distance_m: cells
                .iter()
                .map(|c| c.distance_m.unwrap_or(f64::NAN))
                .collect(),
            forces_n: cells.iter().flat_map(|c| c.forces_n).collect(),
            valid: cells.iter().map(|c| c.valid).collect(),
        };
        let p = obs.pose.position_m;
        let q = obs.pose.orientation.quaternion();
        let pose = PoseStamped {
            header: Header {
                stamp: Time::from_nanos(ns),
                frame_id: "world".into(),
            },
            pose: Pose {
                position: Point {
                    x: p.x,
                    y: p.y,
                    z: p.z,
                },
                orientation: Quaternion {
                    x: q.i,
                    y: q.j,
                    z: q.k,
                    w: q.w,
                },
            },
        };
        let v = |v: &Vector3<f64>| RosVector3 {
            x: v.x,
            y: v.y,
            z: v.z,
        };
        let wrench = WrenchStamped {
            header,
            wrench: RosWrench {
                force: v(&obs.wrist_wrench.force),
                torque: v(&obs.wrist_wrench.torque),
            },
        };
        let t = &self.topics[hand];
        let (ts, tp, tw) = (t.skin, t.pose, t.wrench);
        self.recorder.write(&ts, ns, ns, &skin)?;
        self.recorder.write(&tp, ns, ns, &pose)?;
        self.recorder.write(&tw, ns, ns, &wrench)?;
        Ok(())
    }

    /// Writes the labels of `segments` and closes the file; `dropped`
    /// motions were left out.
    pub fn finish_segments(
        self,
        seed: u64,
        split: Split,
        source: RecordingSource,
        segments: Vec<Segment>,
        dropped: usize,
    ) -> anyhow::Result<RecordingSummary> {
        let summary = RecordingSummary {
            segments: segments.len(),
            dropped,
        };
        self.finish(&RecordingLabels {
            seed,
            split,
            source,
            segments,
        })?;
        Ok(summary)
    }

    /// Writes the labels and closes the file.
    pub fn finish(mut self, labels: &RecordingLabels) -> anyhow::Result<()> {
        let mut entries = BTreeMap::new();
        entries.insert("seed".to_string(), labels.seed.to_string());
        entries.insert("split".to_string(), labels.split.name().to_string());
        entries.insert("labels".to_string(), serde_json::to_string(labels)?);
        self.recorder.write_metadata(LABELS_METADATA, entries)?;
        self.recorder.finish()?;
        Ok(())
    }
}

/// What one recording holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RecordingSummary {
    /// Segments written.
    pub segments: usize,
    /// Motions (or classifications) left out: they did not touch the
    /// object long enough to be labelled as it.
    pub dropped: usize,
}

/// Start time of a recorded segment frame.
pub fn segment_time_ns(t_s: f64) -> u64 {
    time_ns(t_s)
}

#[derive(Default)]
struct PartialHand {
    pose: Option<EePose>,
    wrench: Option<Wrench>,
    skin: Option<RosSkinFrame>,
}

/// A recording read back: its labels and every frame of each hand, by time.
pub struct LoadedRecording {
    /// The labels.
    pub labels: RecordingLabels,
    frames: PerHand<BTreeMap<u64, HandObservation>>,
}

fn skin_from_ros(
    msg: &RosSkinFrame,
    layout: &SkinLayout,
    path: &Path,
) -> anyhow::Result<SkinFrame> {
    let n = layout.cells.len();
    if msg.proximity_raw.len() != n
        || msg.distance_m.len() != n
        || msg.forces_n.len() != 3 * n
        || msg.valid.len() != n
    {
        bail!(
            "{}: skin frame of hand {} at {} ns has {} / {} / {} / {} entries, expected {n} / {n} / {} / {n}",
            path.display(),
            msg.hand,
            msg.header.stamp.as_nanos(),
            msg.proximity_raw.len(),
            msg.distance_m.len(),
            msg.forces_n.len(),
            msg.valid.len(),
            3 * n
        );
    }
    let cells = layout
        .cells
        .iter()
        .enumerate()
        .map(|(k, c)| SkinCellReading {
            pose_in_hand: c.pose_in_hand,
            proximity_raw: msg.proximity_raw[k],
            distance_m: Some(msg.distance_m[k]).filter(|d| d.is_finite()),
            forces_n: [
                msg.forces_n[3 * k],
                msg.forces_n[3 * k + 1],
                msg.forces_n[3 * k + 2],
            ],
            valid: msg.valid[k],
        })
        .collect();
    Ok(SkinFrame { cells })
}

impl LoadedRecording {
    /// Reads a recording written by [`RecordingWriter`]. Damage, a missing
    /// label record or a malformed message is an error naming the file.
    pub fn read(path: &Path) -> anyhow::Result<Self> {
        let layout = SkinLayout::tomm_hand();
        let mut reader =
            RecordingReader::open(path).with_context(|| format!("opening {}", path.display()))?;
        let mut partial: PerHand<BTreeMap<u64, PartialHand>> = PerHand::default();
        for msg in reader.by_ref() {
            let topic: &str = &msg.topic;
            let Some((hand, leaf)) = Hand::BOTH.iter().find_map(|h| {
                topic
                    .strip_prefix(&format!("/{}/", h.name()))
                    .map(|leaf| (*h, leaf))
            }) else {
                continue;
            };
            let entry = partial[hand].entry(msg.log_time_ns).or_default();
            let ctx = || {
                format!(
                    "{}: decoding {} at {} ns",
                    path.display(),
                    topic,
                    msg.log_time_ns
                )
            };
            match leaf {
                SKIN_RAW => entry.skin = Some(msg.decode::<RosSkinFrame>().with_context(ctx)?),
                EE_POSE => {
                    let p: PoseStamped = msg.decode().with_context(ctx)?;
                    let (pp, q) = (p.pose.position, p.pose.orientation);
                    entry.pose = Some(EePose::new(
                        Vector3::new(pp.x, pp.y, pp.z),
                        UnitQuaternion::from_quaternion(NaQuaternion::new(q.w, q.x, q.y, q.z)),
                    ));
                }
                WRENCH => {
                    let w: WrenchStamped = msg.decode().with_context(ctx)?;
                    let (f, t) = (w.wrench.force, w.wrench.torque);
                    entry.wrench = Some(Wrench::new(
                        Vector3::new(f.x, f.y, f.z),
                        Vector3::new(t.x, t.y, t.z),
                    ));
                }
                _ => {}
            }
        }
        if let Some(stop) = reader.stop() {
            bail!("{}: recording damaged: {stop:?}", path.display());
        }
        let labels_text = reader
            .metadata()
            .iter()
            .find(|(name, _)| name == LABELS_METADATA)
            .and_then(|(_, m)| m.get("labels").cloned())
            .with_context(|| {
                format!(
                    "{}: no metadata record {LABELS_METADATA} with a `labels` entry (not a handsight data-set recording?)",
                    path.display()
                )
            })?;
        let labels: RecordingLabels = serde_json::from_str(&labels_text)
            .with_context(|| format!("{}: metadata {LABELS_METADATA}.labels", path.display()))?;
        let mut frames: PerHand<BTreeMap<u64, HandObservation>> = PerHand::default();
        for hand in Hand::BOTH {
            for (t, p) in std::mem::take(&mut partial[hand]) {
                let (Some(pose), Some(wrist_wrench), Some(skin)) = (p.pose, p.wrench, p.skin)
                else {
                    bail!(
                        "{}: hand {} at {t} ns lacks its pose, wrench or skin message",
                        path.display(),
                        hand.name()
                    );
                };
                let skin = skin_from_ros(&skin, &layout, path)?;
                frames[hand].insert(
                    t,
                    HandObservation {
                        pose,
                        twist: Twist::zero(),
                        wrist_wrench,
                        skin,
                    },
                );
            }
        }
        Ok(Self { labels, frames })
    }

    /// Each segment's windows, from its contact onset by `contact`, with
    /// their labels and the segment's index.
    pub fn examples(
        &self,
        representation: &RepresentationConfig,
        windowing: &WindowingConfig,
        contact: &ContactConfig,
        path: &Path,
    ) -> anyhow::Result<Vec<(usize, Example)>> {
        let mut out = Vec::new();
        for (si, seg) in self.labels.segments.iter().enumerate() {
            let mut active = PerHand::new(false, false);
            for name in &seg.hands {
                match name.as_str() {
                    "left" => active.left = true,
                    "right" => active.right = true,
                    other => bail!(
                        "{}: segment {si} names hand `{other}`, allowed left, right",
                        path.display()
                    ),
                }
            }
            let primary = if active.left { Hand::Left } else { Hand::Right };
            let times: Vec<u64> = self.frames[primary]
                .range(seg.start_ns..=seg.end_ns)
                .map(|(t, _)| *t)
                .collect();
            let mut feats = Vec::with_capacity(times.len());
            let mut mask = None;
            for t in times {
                let get = |h: Hand| {
                    if active[h] {
                        self.frames[h].get(&t)
                    } else {
                        None
                    }
                };
                let hands = PerHand::new(get(Hand::Left), get(Hand::Right));
                if (active.left && hands.left.is_none()) || (active.right && hands.right.is_none())
                {
                    continue;
                }
                let (f, m) = frame_features(hands, representation)
                    .with_context(|| format!("{}: segment {si} frame at {t} ns", path.display()))?;
                mask.get_or_insert(m);
                feats.push(f);
            }
            let Some(mask) = mask else { continue };
            let label = Label::new(seg.object_class, seg.weight_class)
                .with_context(|| format!("{}: segment {si} label", path.display()))?;
            // From the contact onset, as the mission classifies (classify_push).
            let feats = &feats[contact_onset(&feats, contact)..];
            for w in windowing.windows(feats) {
                let window = Window::from_frames(w, mask, Availability::all())
                    .with_context(|| format!("{}: segment {si} window", path.display()))?;
                out.push((si, Example { window, label }));
            }
        }
        Ok(out)
    }
}
