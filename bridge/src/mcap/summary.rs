//! What `handsight replay` prints: topics, counts, duration, the mission
//! outcome, and where a damaged file stopped.

use std::collections::BTreeMap;
use std::fmt;
use std::io::Read;
use std::path::Path;

use super::msgs::handsight_msgs::MissionOutcome;
use super::{topics, ReadStop, RecordingReader, RosMessage};
use crate::BridgeError;

/// One topic's share of a recording.
#[derive(Clone, Debug, PartialEq)]
pub struct TopicSummary {
    /// The topic.
    pub topic: String,
    /// Its message type.
    pub type_name: String,
    /// Whole messages read.
    pub count: u64,
    /// Log time of its first message, ns.
    pub first_log_time_ns: u64,
    /// Log time of its last message, ns.
    pub last_log_time_ns: u64,
}

/// The recorded mission outcome (the last `/mission/outcome` message).
#[derive(Clone, Debug, PartialEq)]
pub struct MissionOutcomeSummary {
    /// The mission's name.
    pub mission: String,
    /// `succeeded`, `failed` or `aborted`.
    pub result: String,
    /// Why.
    pub reason: String,
    /// Mission duration, s.
    pub duration_s: f64,
}

/// A recording's contents, counted by reading every message (so a damaged
/// file is summarised up to the damage, without trusting its summary).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordingSummary {
    /// The header's profile.
    pub profile: Option<String>,
    /// Topics in the order first seen.
    pub topics: Vec<TopicSummary>,
    /// Whole messages read.
    pub message_count: u64,
    /// Earliest log time, ns.
    pub start_ns: Option<u64>,
    /// Latest log time, ns.
    pub end_ns: Option<u64>,
    /// Metadata record names and their entries.
    pub metadata: Vec<(String, BTreeMap<String, String>)>,
    /// The mission outcome, when recorded.
    pub mission_outcome: Option<MissionOutcomeSummary>,
    /// Outcome messages that could not be decoded, with why.
    pub undecodable_outcome: Option<String>,
    /// The message count the file's statistics record claims, when it has
    /// one; differing from `message_count` means messages were lost.
    pub statistics_message_count: Option<u64>,
    /// Where reading stopped early, for a damaged file.
    pub stop: Option<ReadStop>,
}

impl RecordingSummary {
    /// Span from the first to the last message, s.
    pub fn duration_s(&self) -> f64 {
        match (self.start_ns, self.end_ns) {
            (Some(a), Some(b)) => (b - a) as f64 * 1e-9,
            _ => 0.0,
        }
    }
}

/// Reads the recording at `path` whole (or up to its damage) and counts it.
/// Errs only when the file cannot be opened.
pub fn summarize(path: impl AsRef<Path>) -> Result<RecordingSummary, BridgeError> {
    Ok(summarize_reader(RecordingReader::open(path)?))
}

/// Counts everything `reader` yields.
pub fn summarize_reader<R: Read>(mut reader: RecordingReader<R>) -> RecordingSummary {
    let mut topics: Vec<TopicSummary> = Vec::new();
    let mut index: BTreeMap<String, usize> = BTreeMap::new();
    let mut start_ns: Option<u64> = None;
    let mut end_ns: Option<u64> = None;
    let mut mission_outcome = None;
    let mut undecodable_outcome = None;
    for message in reader.by_ref() {
        let t = message.log_time_ns;
        start_ns = Some(start_ns.map_or(t, |s| s.min(t)));
        end_ns = Some(end_ns.map_or(t, |e| e.max(t)));
        let slot = match index.get(&*message.topic) {
            Some(&i) => i,
            None => {
                index.insert(message.topic.to_string(), topics.len());
                topics.push(TopicSummary {
                    topic: message.topic.to_string(),
                    type_name: message.type_name.to_string(),
                    count: 0,
                    first_log_time_ns: t,
                    last_log_time_ns: t,
                });
                topics.len() - 1
            }
        };
        let entry = &mut topics[slot];
        entry.count += 1;
        entry.first_log_time_ns = entry.first_log_time_ns.min(t);
        entry.last_log_time_ns = entry.last_log_time_ns.max(t);
        if &*message.topic == topics::MISSION_OUTCOME
            && &*message.type_name == MissionOutcome::DEFINITION.name
        {
            match message.decode::<MissionOutcome>() {
                Ok(outcome) => {
                    mission_outcome = Some(MissionOutcomeSummary {
                        result: outcome.result_name(),
                        mission: outcome.mission,
                        reason: outcome.reason,
                        duration_s: outcome.duration_s,
                    })
                }
                Err(e) => undecodable_outcome = Some(e.to_string()),
            }
        }
    }
    RecordingSummary {
        profile: reader.profile().map(str::to_string),
        topics,
        message_count: reader.messages_read(),
        start_ns,
        end_ns,
        metadata: reader.metadata().to_vec(),
        mission_outcome,
        undecodable_outcome,
        statistics_message_count: reader.statistics_message_count(),
        stop: reader.stop().cloned(),
    }
}

impl fmt::Display for RecordingSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "profile: {}",
            self.profile.as_deref().unwrap_or("(no header read)")
        )?;
        writeln!(
            f,
            "messages: {} on {} topics over {:.3} s",
            self.message_count,
            self.topics.len(),
            self.duration_s()
        )?;
        let width = self
            .topics
            .iter()
            .map(|t| t.topic.len())
            .max()
            .unwrap_or(5)
            .max(5);
        let type_width = self
            .topics
            .iter()
            .map(|t| t.type_name.len())
            .max()
            .unwrap_or(4)
            .max(4);
        writeln!(
            f,
            "{:<width$}  {:<type_width$}  {:>9}  {:>8}",
            "topic", "type", "count", "rate_hz"
        )?;
        for t in &self.topics {
            let span_s = (t.last_log_time_ns - t.first_log_time_ns) as f64 * 1e-9;
            let rate = if t.count > 1 && span_s > 0.0 {
                format!("{:.1}", (t.count - 1) as f64 / span_s)
            } else {
                "-".to_string()
            };
            writeln!(
                f,
                "{:<width$}  {:<type_width$}  {:>9}  {:>8}",
                t.topic, t.type_name, t.count, rate
            )?;
        }
        for (name, entries) in &self.metadata {
            writeln!(f, "metadata {name}: {} entries", entries.len())?;
        }
        match (&self.mission_outcome, &self.undecodable_outcome) {
            (Some(o), _) => writeln!(
                f,
                "mission outcome: {} {} after {:.3} s: {}",
                o.mission, o.result, o.duration_s, o.reason
            )?,
            (None, Some(why)) => writeln!(f, "mission outcome: unreadable: {why}")?,
            (None, None) => writeln!(f, "mission outcome: none recorded")?,
        }
        match self.statistics_message_count {
            Some(n) if n == self.message_count => {
                writeln!(f, "statistics record: {n} messages, as read")?
            }
            Some(n) => writeln!(
                f,
                "statistics record: {n} messages, but {} were read: messages are missing or unreadable",
                self.message_count
            )?,
            None => {}
        }
        match &self.stop {
            Some(stop) => writeln!(f, "damaged recording: {stop}"),
            None => writeln!(f, "recording read whole to its end"),
        }
    }
}
