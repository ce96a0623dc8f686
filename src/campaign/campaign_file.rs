//! `campaign.json`: every mission's plan and report (or error) and the
//! summary; shards of one campaign merge into one file.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use handsight_behaviors::mission::MissionReport;
use serde::{Deserialize, Serialize};

use super::CampaignSummary;

/// One mission of a campaign.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignRun {
    /// Index in the campaign, from 0.
    pub index: usize,
    /// The mission's seed.
    pub seed: u64,
    /// Objects in its scene.
    pub objects: usize,
    /// Whether the plan put the target in the scene.
    pub target_present: bool,
    /// The report, if the mission ran to an outcome.
    pub report: Option<MissionReport>,
    /// The error, if it did not.
    pub error: Option<String>,
}

/// The whole `campaign.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignFile {
    /// The mission's name.
    pub mission: String,
    /// The campaign seed.
    pub seed: u64,
    /// Missions in the whole campaign (all shards).
    pub runs: usize,
    /// The shards this file holds, `[k, n]` each.
    pub shards: Vec<[usize; 2]>,
    /// The command line that produced it (the first shard's, after a merge).
    pub command: String,
    /// Every mission held, by index.
    pub missions: Vec<CampaignRun>,
    /// The figures over `missions`.
    pub summary: CampaignSummary,
}

impl CampaignFile {
    /// Recomputes the summary from the missions.
    pub fn summarise(&mut self) {
        self.missions.sort_by_key(|m| m.index);
        let reports: Vec<MissionReport> = self
            .missions
            .iter()
            .filter_map(|m| m.report.clone())
            .collect();
        let errors = self.missions.iter().filter(|m| m.report.is_none()).count();
        self.summary = CampaignSummary::of(&reports, errors);
    }

    /// Reads `dir/campaign.json`.
    pub fn load(dir: &Path) -> anyhow::Result<Self> {
        let path = if dir.is_dir() {
            dir.join("campaign.json")
        } else {
            dir.to_path_buf()
        };
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
    }

    /// Writes `dir/campaign.json`.
    pub fn save(&self, dir: &Path) -> anyhow::Result<PathBuf> {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let path = dir.join("campaign.json");
        let text = serde_json::to_string_pretty(self)?;
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
        Ok(path)
    }
}

/// Merges shards of one campaign: same mission, seed and size; a mission
/// index held twice must hold the same run.
pub fn merge(parts: Vec<(String, CampaignFile)>) -> anyhow::Result<CampaignFile> {
    let mut iter = parts.into_iter();
    let Some((first_name, mut merged)) = iter.next() else {
        bail!("campaign merge: give at least one campaign directory");
    };
    for (name, part) in iter {
        if part.mission != merged.mission || part.seed != merged.seed || part.runs != merged.runs {
            bail!(
                "campaign merge: {name} is mission `{}` seed {} with {} runs, {first_name} is \
                 mission `{}` seed {} with {} runs: shards of different campaigns",
                part.mission,
                part.seed,
                part.runs,
                merged.mission,
                merged.seed,
                merged.runs
            );
        }
        for shard in part.shards {
            if !merged.shards.contains(&shard) {
                merged.shards.push(shard);
            }
        }
        for run in part.missions {
            match merged.missions.iter().find(|m| m.index == run.index) {
                Some(existing) if *existing != run => bail!(
                    "campaign merge: mission {} differs between {name} and an earlier file",
                    run.index
                ),
                Some(_) => {}
                None => merged.missions.push(run),
            }
        }
    }
    merged.shards.sort();
    merged.summarise();
    Ok(merged)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::fixtures::report;
    use handsight_behaviors::mission::MissionOutcome;

    fn shard(k: usize, n: usize, runs: usize) -> CampaignFile {
        let missions = (0..runs)
            .filter(|i| i % n == k - 1)
            .map(|i| CampaignRun {
                index: i,
                seed: 100 + i as u64,
                objects: 3,
                target_present: i % 2 == 0,
                report: (i != 3).then(|| {
                    report(
                        if i % 2 == 0 {
                            MissionOutcome::Retrieved
                        } else {
                            MissionOutcome::NotFound
                        },
                        i % 2 == 0,
                        vec![],
                        vec![],
                        10.0 * i as f64,
                        0.995,
                    )
                }),
                error: (i == 3).then(|| "scatter failed".to_string()),
            })
            .collect();
        let mut f = CampaignFile {
            mission: "m".into(),
            seed: 5,
            runs,
            shards: vec![[k, n]],
            command: format!("handsight campaign m.toml --shard {k}/{n}"),
            missions,
            summary: CampaignSummary::default(),
        };
        f.summarise();
        f
    }

    #[test]
    fn shards_merge_into_the_whole_campaign() {
        let whole = shard(1, 1, 7);
        let parts = [
            ("b".to_string(), shard(2, 2, 7)),
            ("a".to_string(), shard(1, 2, 7)),
        ];
        let dir = std::env::temp_dir().join(format!("handsight-merge-{}", std::process::id()));
        let (a, b) = (dir.join("a"), dir.join("b"));
        parts[1].1.save(&a).unwrap();
        parts[0].1.save(&b).unwrap();
        let loaded = vec![
            ("a".to_string(), CampaignFile::load(&a).unwrap()),
            ("b".to_string(), CampaignFile::load(&b).unwrap()),
        ];
        assert_eq!(loaded[0].1, parts[1].1, "campaign.json round trip");
        let merged = merge(loaded).unwrap();
        assert_eq!(merged.shards, vec![[1, 2], [2, 2]]);
        assert_eq!(merged.missions, whole.missions);
        assert_eq!(merged.summary, whole.summary);
        assert_eq!(merged.summary.runs, 6);
        assert_eq!(merged.summary.errors, 1);
        // Shards of another campaign, or a mission that differs, are refused.
        let mut other = shard(2, 2, 7);
        other.seed = 6;
        let e = merge(vec![("a".into(), shard(1, 2, 7)), ("o".into(), other)]).unwrap_err();
        assert!(
            e.to_string().contains("shards of different campaigns"),
            "{e}"
        );
        let mut changed = shard(1, 2, 7);
        changed.missions[0].seed = 1;
        let e = merge(vec![("a".into(), shard(1, 2, 7)), ("c".into(), changed)]).unwrap_err();
        assert!(e.to_string().contains("mission 0 differs"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
