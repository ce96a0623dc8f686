//! `missions.jsonl`: a campaign's finished missions, one JSON line each,
//! written as each mission ends. A campaign stopped before its end (killed,
//! out of time, a machine gone) keeps what it finished, and
//! `handsight campaign ... --resume` runs only the rest.
//!
//! The first line is the [`JournalHeader`]: the campaign it belongs to. A
//! resumed campaign must have the same header; a line cut short by a kill
//! is reported with its line number and run again.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{bail, Context};
use serde::{Deserialize, Serialize};

use super::{CampaignRun, MissionPlan};
use crate::mission_file::TargetPresence;

/// The journal's file name in the campaign's output directory.
pub const JOURNAL_FILE: &str = "missions.jsonl";

/// Which campaign a journal holds.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JournalHeader {
    /// The mission's name.
    pub mission: String,
    /// The campaign seed.
    pub seed: u64,
    /// Missions in the whole campaign.
    pub runs: usize,
    /// The shard, `[k, n]`.
    pub shard: [usize; 2],
    /// The evidence policy the missions ran with.
    pub evidence_policy: String,
}

/// An open journal: appends one line per finished mission.
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
}

impl Journal {
    /// Starts `dir/missions.jsonl` afresh with `header`.
    pub fn create(dir: &Path, header: &JournalHeader) -> anyhow::Result<Self> {
        let path = dir.join(JOURNAL_FILE);
        let mut file =
            File::create(&path).with_context(|| format!("creating {}", path.display()))?;
        writeln!(file, "{}", serde_json::to_string(header)?)
            .with_context(|| format!("writing {}", path.display()))?;
        Ok(Self {
            path,
            file: Mutex::new(file),
        })
    }

    /// Reopens `dir/missions.jsonl` to resume the campaign `header`: the
    /// finished runs (by index) that match their plans, and the journal,
    /// rewritten to hold exactly those, open for the rest. Lines that do
    /// not parse (a mission cut short by a kill) are reported on stderr and
    /// their missions run again.
    pub fn resume(
        dir: &Path,
        header: &JournalHeader,
        plans: &[MissionPlan],
    ) -> anyhow::Result<(Self, BTreeMap<usize, CampaignRun>)> {
        let path = dir.join(JOURNAL_FILE);
        let file = File::open(&path).with_context(|| {
            format!(
                "--resume: reading {} (a campaign writes it as its missions finish)",
                path.display()
            )
        })?;
        let mut lines = BufReader::new(file).lines();
        let first = lines
            .next()
            .transpose()
            .with_context(|| format!("reading {}", path.display()))?
            .unwrap_or_default();
        let found: JournalHeader = serde_json::from_str(&first)
            .with_context(|| format!("{} line 1: not a campaign journal header", path.display()))?;
        if &found != header {
            bail!(
                "--resume: {} holds campaign {found:?}, this is {header:?}: a different campaign \
                 (same mission, seed, runs, shard and evidence policy needed)",
                path.display()
            );
        }
        let planned: BTreeMap<usize, &MissionPlan> = plans.iter().map(|p| (p.index, p)).collect();
        let mut done = BTreeMap::new();
        for (k, line) in lines.enumerate() {
            let number = k + 2;
            let line = line.with_context(|| format!("reading {}", path.display()))?;
            match serde_json::from_str::<CampaignRun>(&line) {
                Ok(run) if planned.get(&run.index).is_some_and(|p| matches_plan(&run, p)) => {
                    done.insert(run.index, run);
                }
                Ok(run) => bail!(
                    "--resume: {} line {number}: mission {} (seed {}) is not in this campaign's plan",
                    path.display(),
                    run.index,
                    run.seed
                ),
                Err(e) => eprintln!(
                    "campaign: {} line {number}: {e} (cut short?): that mission runs again",
                    path.display()
                ),
            }
        }
        let journal = Self::create(dir, header)?;
        for run in done.values() {
            journal.append(run)?;
        }
        Ok((journal, done))
    }

    /// Appends one finished mission and flushes it to the file.
    pub fn append(&self, run: &CampaignRun) -> anyhow::Result<()> {
        let line = serde_json::to_string(run)?;
        let mut file = self
            .file
            .lock()
            .map_err(|_| anyhow::anyhow!("{}: a writer panicked", self.path.display()))?;
        writeln!(file, "{line}")
            .and_then(|()| file.flush())
            .with_context(|| format!("writing {}", self.path.display()))
    }
}

fn matches_plan(run: &CampaignRun, plan: &MissionPlan) -> bool {
    run.seed == plan.seed
        && run.objects == plan.objects
        && run.target_present == (plan.presence == TargetPresence::Present)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("handsight-journal-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn header() -> JournalHeader {
        JournalHeader {
            mission: "m".into(),
            seed: 1,
            runs: 3,
            shard: [1, 1],
            evidence_policy: "fused".into(),
        }
    }

    fn plans() -> Vec<MissionPlan> {
        (0..3)
            .map(|index| MissionPlan {
                index,
                seed: 100 + index as u64,
                objects: 2,
                presence: TargetPresence::Present,
            })
            .collect()
    }

    fn run(plan: &MissionPlan) -> CampaignRun {
        CampaignRun {
            index: plan.index,
            seed: plan.seed,
            objects: plan.objects,
            target_present: true,
            report: None,
            error: Some("a test run".into()),
        }
    }

    #[test]
    fn a_resumed_journal_keeps_the_finished_runs_and_drops_a_cut_line() {
        let dir = temp_dir("resume");
        let plans = plans();
        let j = Journal::create(dir.as_path(), &header()).unwrap();
        j.append(&run(&plans[0])).unwrap();
        j.append(&run(&plans[2])).unwrap();
        drop(j);
        // A kill in the middle of a line.
        let path = dir.as_path().join(JOURNAL_FILE);
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .unwrap();
        write!(f, "{{\"index\": 1, \"se").unwrap();
        drop(f);
        let (j, done) = Journal::resume(dir.as_path(), &header(), &plans).unwrap();
        assert_eq!(done.keys().copied().collect::<Vec<_>>(), vec![0, 2]);
        j.append(&run(&plans[1])).unwrap();
        drop(j);
        let (_, done) = Journal::resume(dir.as_path(), &header(), &plans).unwrap();
        assert_eq!(done.len(), 3);
        assert_eq!(done[&1], run(&plans[1]));
    }

    #[test]
    fn another_campaigns_journal_is_refused_with_both_named() {
        let dir = temp_dir("other");
        Journal::create(dir.as_path(), &header()).unwrap();
        let other = JournalHeader {
            evidence_policy: "max_confidence".into(),
            ..header()
        };
        let e = Journal::resume(dir.as_path(), &other, &plans())
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("a different campaign"), "{e}");
        assert!(e.contains("max_confidence") && e.contains("fused"), "{e}");
        let e = Journal::resume(&temp_dir("empty"), &header(), &plans())
            .err()
            .unwrap();
        assert!(format!("{e:#}").contains("missions.jsonl"), "{e:#}");
    }
}
