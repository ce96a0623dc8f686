//! Which missions a campaign runs: per mission index, its seed, its object
//! count and whether the target is present, all drawn from the campaign
//! seed so that any shard on any machine plans the same missions.

use std::str::FromStr;

use anyhow::{anyhow, bail};
use handsight_sim::Noise;

use crate::mission_file::{CampaignSettings, TargetPresence};

/// Seed stream of the campaign plan (apart from scenes and sensors).
const PLAN_STREAM: u64 = 0x00CA_3A16;

/// One planned mission.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MissionPlan {
    /// Its index in the campaign, from 0.
    pub index: usize,
    /// The mission's seed (scene scatter, sensors, calibrated draws).
    pub seed: u64,
    /// Objects in its scene.
    pub objects: usize,
    /// Whether its scene holds the target.
    pub presence: TargetPresence,
}

/// Shard `k` of `n` (1-based, as `--shard k/n`): the missions whose index
/// is `k - 1` modulo `n`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 1..=count.
    pub index: usize,
    /// Shards in all.
    pub count: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Self { index: 1, count: 1 }
    }
}

impl FromStr for Shard {
    type Err = anyhow::Error;

    fn from_str(s: &str) -> anyhow::Result<Self> {
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| anyhow!("--shard {s}: expected k/n, e.g. 2/4"))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| anyhow!("--shard {s}: k is not a whole number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| anyhow!("--shard {s}: n is not a whole number"))?;
        if n == 0 || k == 0 || k > n {
            bail!("--shard {s}: allowed 1 <= k <= n");
        }
        Ok(Self { index: k, count: n })
    }
}

impl Shard {
    /// Whether mission `index` belongs to this shard.
    pub fn holds(&self, index: usize) -> bool {
        index % self.count == self.index - 1
    }
}

/// splitmix64: spreads nearby seeds far apart.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The `runs` missions of a campaign seeded by `seed`, this shard's only.
pub fn plan_missions(
    seed: u64,
    runs: usize,
    settings: &CampaignSettings,
    shard: Shard,
) -> Vec<MissionPlan> {
    let mut noise = Noise::new(seed, PLAN_STREAM);
    let [lo, hi] = settings.objects;
    let mut out = Vec::new();
    for index in 0..runs {
        // Every mission draws the same amount, so a mission's plan does not
        // depend on which shard asks.
        let objects = lo + ((noise.uniform() * (hi - lo + 1) as f64) as usize).min(hi - lo);
        let absent = noise.uniform() < settings.target_absent_share;
        let plan = MissionPlan {
            index,
            seed: mix(seed ^ mix(index as u64)),
            objects,
            presence: if absent {
                TargetPresence::Absent
            } else {
                TargetPresence::Present
            },
        };
        if shard.holds(index) {
            out.push(plan);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_plan() {
        let settings = CampaignSettings::default();
        let all = plan_missions(5, 23, &settings, Shard::default());
        assert_eq!(all.len(), 23);
        let mut joined = Vec::new();
        for k in 1..=3 {
            joined.extend(plan_missions(
                5,
                23,
                &settings,
                Shard { index: k, count: 3 },
            ));
        }
        joined.sort_by_key(|p| p.index);
        assert_eq!(joined, all);
        assert!(all.iter().all(|p| (2..=6).contains(&p.objects)));
        assert!("0/3".parse::<Shard>().is_err());
        assert!("4/3".parse::<Shard>().is_err());
        assert_eq!(
            "2/3".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 3 }
        );
    }

    #[test]
    fn absent_share_is_respected_roughly() {
        let settings = CampaignSettings {
            objects: [2, 6],
            target_absent_share: 0.25,
        };
        let plan = plan_missions(1, 400, &settings, Shard::default());
        let absent = plan
            .iter()
            .filter(|p| p.presence == TargetPresence::Absent)
            .count();
        assert!((60..=140).contains(&absent), "{absent} of 400 absent");
        let none = CampaignSettings {
            target_absent_share: 0.0,
            ..settings
        };
        assert!(plan_missions(1, 50, &none, Shard::default())
            .iter()
            .all(|p| p.presence == TargetPresence::Present));
    }
}
