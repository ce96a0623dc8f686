//! Writes a mission's `recording.mcap`, one [`CycleRecord`] at a time.

use std::path::{Path, PathBuf};

use anyhow::Context;
use handsight_behaviors::mission::{CycleRecord, MissionOutcome, MissionReport, MissionSpec};
use handsight_behaviors::tree::{NodeStatus, TransitionRecord};
use handsight_bridge::mcap::msgs::geometry_msgs::WrenchStamped;
use handsight_bridge::mcap::msgs::handsight_msgs::{
    ClassifierBelief, MissionOutcome as OutcomeMsg, TreeTransition,
};
use handsight_bridge::mcap::msgs::sensor_msgs::PointCloud2;
use handsight_bridge::mcap::msgs::std_msgs::Header;
use handsight_bridge::mcap::msgs::visualization_msgs::MarkerArray;
use handsight_bridge::mcap::topics::{self, hand_topic, MISSION_CONFIG_METADATA};
use handsight_bridge::mcap::{
    time_s_to_ns, ObservationWriter, Recorder, RecorderOptions, TopicHandle, WORLD_FRAME,
};
use handsight_planning::MapSnapshot;
use handsight_robot::{Hand, PerHand};

use super::belief_messages::belief_messages;
use super::map_markers::map_markers;
use super::metadata::{config_entries, result_entries, MISSION_RESULT_METADATA};
use super::skin_messages::{hand_cloud, virtual_wrench_messages};

/// Leaf of each hand's force virtual wrench topic, `/{hand}/virtual_wrench/force`.
pub const VIRTUAL_WRENCH_FORCE: &str = "virtual_wrench/force";
/// Leaf of each hand's proximity virtual wrench topic.
pub const VIRTUAL_WRENCH_PROXIMITY: &str = "virtual_wrench/proximity";

/// How a mission is recorded. Every default in one place.
#[derive(Clone, Copy, Debug)]
pub struct RecordingOptions {
    /// The MCAP writer's options (zstd chunks of 1 MiB by default).
    pub recorder: RecorderOptions,
    /// Least robot time between two recorded voxel maps, s (default 1 s:
    /// a snapshot holds every observed voxel, so the runtime's 10 Hz would
    /// make the map most of the file). The last map is always recorded.
    pub map_period_s: f64,
}

impl Default for RecordingOptions {
    fn default() -> Self {
        Self {
            recorder: RecorderOptions::default(),
            map_period_s: 1.0,
        }
    }
}

struct HandTopics {
    cloud: TopicHandle<PointCloud2>,
    virtual_wrenches: [TopicHandle<WrenchStamped>; 2],
}

/// A mission's recording in the making. It streams: the writer holds one
/// chunk (1 MiB by default) however long the mission, and a crash loses
/// at most that chunk ([`handsight replay`](crate::replay_command) reads
/// such a file up to the damage).
pub struct MissionRecording {
    recorder: Recorder,
    path: PathBuf,
    observations: ObservationWriter,
    hands: PerHand<HandTopics>,
    map: TopicHandle<MarkerArray>,
    beliefs: TopicHandle<ClassifierBelief>,
    transitions: TopicHandle<TreeTransition>,
    outcome: TopicHandle<OutcomeMsg>,
    mission: String,
    tree_id: String,
    class_names: Vec<String>,
    map_period_ns: u64,
    last_map_ns: Option<u64>,
    unwritten_map: Option<MapSnapshot>,
    last_time_ns: u64,
    messages: u64,
}

impl MissionRecording {
    /// Creates `path` with the default options (zstd chunks of 1 MiB),
    /// registers every topic and writes the mission configuration
    /// (`mission_toml_text` and `spec`) as metadata.
    pub fn create(
        path: &Path,
        mission_toml_text: &str,
        spec: &MissionSpec,
    ) -> anyhow::Result<Self> {
        Self::create_with(path, mission_toml_text, spec, RecordingOptions::default())
    }

    /// As [`create`](Self::create), with the options; refuses a map period
    /// outside `[0, 3600] s`.
    pub fn create_with(
        path: &Path,
        mission_toml_text: &str,
        spec: &MissionSpec,
        options: RecordingOptions,
    ) -> anyhow::Result<Self> {
        if !(0.0..=3600.0).contains(&options.map_period_s) {
            anyhow::bail!(
                "recording map_period_s = {}: must be in [0, 3600] s",
                options.map_period_s
            );
        }
        let mut recorder = Recorder::create(path, options.recorder)?;
        let observations = ObservationWriter::register(&mut recorder)?;
        let mut hand = |hand: Hand| -> anyhow::Result<HandTopics> {
            let name = hand.name();
            Ok(HandTopics {
                cloud: recorder
                    .add_topic(&hand_topic(name, topics::SKIN_CLOUD), topics::SENSOR_QOS)?,
                virtual_wrenches: [
                    recorder
                        .add_topic(&hand_topic(name, VIRTUAL_WRENCH_FORCE), topics::SENSOR_QOS)?,
                    recorder.add_topic(
                        &hand_topic(name, VIRTUAL_WRENCH_PROXIMITY),
                        topics::SENSOR_QOS,
                    )?,
                ],
            })
        };
        let hands = PerHand::new(hand(Hand::Left)?, hand(Hand::Right)?);
        let map = recorder.add_topic(topics::MAP_VOXELS, topics::COMMAND_QOS)?;
        let beliefs = recorder.add_topic(topics::BELIEFS, topics::EVENT_QOS)?;
        let transitions = recorder.add_topic(topics::TREE_TRANSITIONS, topics::EVENT_QOS)?;
        let outcome = recorder.add_topic(topics::MISSION_OUTCOME, topics::EVENT_QOS)?;
        recorder.write_metadata(
            MISSION_CONFIG_METADATA,
            config_entries(mission_toml_text, spec)?,
        )?;
        Ok(Self {
            recorder,
            path: path.to_path_buf(),
            observations,
            hands,
            map,
            beliefs,
            transitions,
            outcome,
            mission: spec.name.clone(),
            tree_id: spec.tree_id.clone().unwrap_or_default(),
            class_names: spec.class_names.clone(),
            map_period_ns: (options.map_period_s * 1e9).round() as u64,
            last_map_ns: None,
            unwritten_map: None,
            last_time_ns: 0,
            messages: 0,
        })
    }

    /// Writes one cycle, everything logged at its observation's time.
    pub fn write_cycle(&mut self, cycle: &CycleRecord) -> anyhow::Result<()> {
        self.write_cycle_inner(cycle)
            .with_context(|| format!("{}: recording cycle {}", self.path.display(), cycle.cycle))
    }

    fn write_cycle_inner(&mut self, cycle: &CycleRecord) -> anyhow::Result<()> {
        let obs = &cycle.observation;
        let t = time_s_to_ns("observation.time_s", obs.time_s)?;
        let r = &mut self.recorder;
        self.messages += self.observations.write_observation(r, obs)?;
        self.messages += self
            .observations
            .write_command(r, obs.time_s, &cycle.command)?;
        for hand in Hand::BOTH {
            let topics = &self.hands[hand];
            r.write(
                &topics.cloud,
                t,
                t,
                &hand_cloud(&cycle.point_cloud, hand, t),
            )?;
            let wrenches = virtual_wrench_messages(&cycle.skin_wrenches[hand], hand, t);
            for (topic, msg) in topics.virtual_wrenches.iter().zip(&wrenches) {
                r.write(topic, t, t, msg)?;
            }
            self.messages += 3;
        }
        for transition in &cycle.transitions {
            r.write(
                &self.transitions,
                t,
                t,
                &transition_msg(&self.tree_id, transition),
            )?;
            self.messages += 1;
        }
        for event in &cycle.beliefs {
            for msg in belief_messages(event, &self.class_names, t)? {
                r.write(&self.beliefs, t, t, &msg)?;
                self.messages += 1;
            }
        }
        if let Some(map) = &cycle.map {
            let due = self
                .last_map_ns
                .is_none_or(|last| t >= last.saturating_add(self.map_period_ns));
            if due {
                r.write(&self.map, t, t, &map_markers(map, t))?;
                self.messages += 1;
                self.last_map_ns = Some(t);
                self.unwritten_map = None;
            } else {
                self.unwritten_map = Some(map.clone());
            }
        }
        self.last_time_ns = self.last_time_ns.max(t);
        Ok(())
    }

    /// Writes the outcome and the report's metadata, then the summary; the
    /// file is complete after this. Returns the messages written.
    pub fn finish(mut self, report: &MissionReport) -> anyhow::Result<u64> {
        let path = self.path.clone();
        let t = self.last_time_ns;
        if let Some(map) = self.unwritten_map.take() {
            self.recorder
                .write(&self.map, t, t, &map_markers(&map, t))?;
            self.messages += 1;
        }
        let msg = OutcomeMsg {
            header: Header::new(t, WORLD_FRAME),
            mission: self.mission.clone(),
            result: outcome_result(report.outcome),
            reason: report.reason.clone(),
            duration_s: report.sim_time_s,
        };
        self.recorder.write(&self.outcome, t, t, &msg)?;
        self.messages += 1;
        self.recorder
            .write_metadata(MISSION_RESULT_METADATA, result_entries(report)?)?;
        self.recorder
            .finish()
            .with_context(|| format!("finishing {}", path.display()))?;
        Ok(self.messages)
    }
}

/// The outcome as `handsight_msgs/MissionOutcome.result`: retrieved is
/// succeeded; not found and wrong object are failed; aborted is aborted.
pub fn outcome_result(outcome: MissionOutcome) -> u8 {
    match outcome {
        MissionOutcome::Retrieved => OutcomeMsg::SUCCEEDED,
        MissionOutcome::NotFound | MissionOutcome::WrongObject => OutcomeMsg::FAILED,
        MissionOutcome::Aborted => OutcomeMsg::ABORTED,
    }
}

fn status_code(status: NodeStatus) -> u8 {
    match status {
        NodeStatus::Idle => TreeTransition::IDLE,
        NodeStatus::Running => TreeTransition::RUNNING,
        NodeStatus::Success => TreeTransition::SUCCESS,
        NodeStatus::Failure => TreeTransition::FAILURE,
        NodeStatus::Skipped => TreeTransition::SKIPPED,
    }
}

fn transition_msg(tree_id: &str, t: &TransitionRecord) -> TreeTransition {
    TreeTransition {
        header: Header::new(t.time_ns, WORLD_FRAME),
        tree_id: tree_id.to_string(),
        node_uid: t.uid,
        node_name: t.id.clone(),
        node_path: t.path.clone(),
        previous_status: status_code(t.previous),
        status: status_code(t.new),
    }
}
