//! What a recording says about its mission, as MCAP metadata records:
//! [`MISSION_CONFIG_METADATA`] at the start (the mission file's text, its
//! name, seed, tree, class names and the perception configuration the
//! beliefs were computed with) and [`MISSION_RESULT_METADATA`] at the end
//! (the classifier used, the outcome and the whole report).

use std::collections::BTreeMap;

use anyhow::{bail, Context};
use handsight_behaviors::mission::{MissionReport, MissionSpec};
use handsight_bridge::mcap::topics::MISSION_CONFIG_METADATA;
use handsight_perception::PerceptionConfig;

/// Name of the metadata record written when the mission ends.
pub const MISSION_RESULT_METADATA: &str = "handsight.mission_result";

/// The recording format written in the config record's `format` entry.
pub const RECORDING_FORMAT: &str = "handsight-recording/1";

/// The config record's entries for `spec`, with the mission file's text.
pub fn config_entries(
    mission_toml_text: &str,
    spec: &MissionSpec,
) -> anyhow::Result<BTreeMap<String, String>> {
    let perception = toml::to_string(&spec.perception)
        .context("writing the perception configuration as TOML")?;
    let runtime =
        toml::to_string(&spec.runtime).context("writing the runtime configuration as TOML")?;
    Ok(BTreeMap::from([
        ("format".into(), RECORDING_FORMAT.into()),
        ("mission".into(), spec.name.clone()),
        ("seed".into(), spec.seed.to_string()),
        ("tree_path".into(), spec.tree_path.display().to_string()),
        ("tree_id".into(), spec.tree_id.clone().unwrap_or_default()),
        (
            "class_names".into(),
            serde_json::to_string(&spec.class_names)?,
        ),
        ("perception_toml".into(), perception),
        ("runtime_toml".into(), runtime),
        ("mission_toml".into(), mission_toml_text.into()),
    ]))
}

/// The result record's entries for `report`.
pub fn result_entries(report: &MissionReport) -> anyhow::Result<BTreeMap<String, String>> {
    Ok(BTreeMap::from([
        ("classifier".into(), report.classifier.clone()),
        ("outcome".into(), serde_json::to_string(&report.outcome)?),
        ("reason".into(), report.reason.clone()),
        ("report_json".into(), serde_json::to_string(&report)?),
    ]))
}

/// A recording's metadata, read back.
#[derive(Clone, Debug)]
pub struct RecordingMetadata {
    /// The mission's name.
    pub mission: String,
    /// The 34 object class names, classifier order.
    pub class_names: Vec<String>,
    /// The perception configuration the mission ran with.
    pub perception: PerceptionConfig,
    /// The runtime configuration as recorded (a TOML table, read field by
    /// field so that fields added later do not break reading).
    pub runtime: toml::Table,
    /// The classifier the report names (`learned:<dir>`, `calibrated`),
    /// when the recording has its result record (a crashed run has not).
    pub classifier: Option<String>,
    /// `[classifier] kind` of the recorded mission file (`learned`,
    /// `calibrated`), when it says; known even for a crashed run.
    pub mission_classifier_kind: Option<String>,
}

impl RecordingMetadata {
    /// A number of the recorded runtime configuration, e.g. `rate_hz`.
    pub fn runtime_number(&self, key: &str) -> Option<f64> {
        match self.runtime.get(key)? {
            toml::Value::Float(x) => Some(*x),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        }
    }

    /// Reads the records; `file` names the recording in errors.
    pub fn from_records(
        records: &[(String, BTreeMap<String, String>)],
        file: &str,
    ) -> anyhow::Result<Self> {
        let Some((_, config)) = records.iter().find(|(n, _)| n == MISSION_CONFIG_METADATA) else {
            bail!("{file}: no {MISSION_CONFIG_METADATA} metadata record: not a mission recording");
        };
        let entry = |key: &str| {
            config
                .get(key)
                .with_context(|| format!("{file}: {MISSION_CONFIG_METADATA} has no {key:?} entry"))
        };
        let format = entry("format")?;
        if format != RECORDING_FORMAT {
            bail!("{file}: recording format {format:?}, this handsight reads {RECORDING_FORMAT:?}");
        }
        let class_names: Vec<String> = serde_json::from_str(entry("class_names")?)
            .with_context(|| format!("{file}: {MISSION_CONFIG_METADATA}.class_names"))?;
        let perception: PerceptionConfig = toml::from_str(entry("perception_toml")?)
            .with_context(|| format!("{file}: {MISSION_CONFIG_METADATA}.perception_toml"))?;
        let runtime: toml::Table = toml::from_str(entry("runtime_toml")?)
            .with_context(|| format!("{file}: {MISSION_CONFIG_METADATA}.runtime_toml"))?;
        let mission_classifier_kind = toml::from_str::<toml::Table>(entry("mission_toml")?)
            .ok()
            .and_then(|t| t.get("classifier")?.get("kind")?.as_str().map(String::from));
        let classifier = records
            .iter()
            .find(|(n, _)| n == MISSION_RESULT_METADATA)
            .and_then(|(_, r)| r.get("classifier").cloned());
        Ok(Self {
            mission: entry("mission")?.clone(),
            class_names,
            perception,
            runtime,
            classifier,
            mission_classifier_kind,
        })
    }
}
