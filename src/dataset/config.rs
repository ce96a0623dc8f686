//! `configs/dataset.toml`: what `handsight dataset generate` simulates and
//! where it writes, with the seed ranges of the three splits.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use serde::{Deserialize, Serialize};

/// A half-open range of recording seeds, `[first, end)`.
pub type SeedRange = [u64; 2];

/// A split's seeds: one range, `[0, 1281]`, or several,
/// `[[0, 1281], [1525, 2806]]` (a split grown after the others were made).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SeedRanges {
    /// One range.
    One(SeedRange),
    /// Several ranges.
    Many(Vec<SeedRange>),
}

impl SeedRanges {
    /// The ranges, in the order given.
    pub fn ranges(&self) -> &[SeedRange] {
        match self {
            Self::One(r) => std::slice::from_ref(r),
            Self::Many(v) => v,
        }
    }
}

/// The data set to generate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DatasetConfig {
    /// Where the recordings go (`seed_000042.mcap`), relative to the
    /// working directory.
    pub output_dir: PathBuf,
    /// The object catalogue.
    pub catalogue: PathBuf,
    /// The simulator's parameters (its seed is replaced by the recording's).
    pub sim: PathBuf,
    /// Perception parameters (contact detection, representations).
    pub perception: PathBuf,
    /// Planning parameters (push, re-push, grasp synthesis, sweep height).
    pub planning: PathBuf,
    /// Control parameters (force-limited push, grasp closing).
    pub control: PathBuf,
    /// Objects to use, by catalogue name; empty means every object. Each
    /// weight variant of each object is one category, and so is "negative".
    pub objects: Vec<String>,
    /// Training recordings' seeds.
    pub train_seeds: SeedRanges,
    /// Validation recordings' seeds.
    pub validation_seeds: SeedRanges,
    /// Test recordings' seeds (never used in training).
    pub test_seeds: SeedRanges,
    /// Re-pushes after the first push of each object recording.
    pub repushes: usize,
    /// Whether each object recording ends with a bimanual squeeze.
    pub squeeze: bool,
    /// Speed of the sweep that meets the object, m/s.
    pub sweep_speed_m_per_s: f64,
    /// Largest angle between the sweep direction and the palm normal (or
    /// the back-of-hand normal on a back sweep), rad.
    pub max_approach_angle_rad: f64,
    /// Share of recordings whose sweep leads with the back of the hand
    /// (towards the robot, -x), as the mission's return lanes do; the
    /// others lead with the palm (+x). The hand keeps the mission's lane
    /// orientation (palm forward) either way.
    pub back_sweep_share: f64,
    /// Time constant of the sensor baselines, s: the recordings hold
    /// baseline-corrected skin forces and a tared wrist, as the mission's
    /// classifier sees them (`behaviors::mission::SensorBaseline`, the
    /// mission runtime's default).
    pub skin_baseline_tau_s: f64,
    /// Object centres are drawn in this table-plane box `[[x0, y0], [x1, y1]]`, m.
    pub object_area_m: [[f64; 2]; 2],
    /// Longest sweep before giving up on meeting the object, s.
    pub sweep_timeout_s: f64,
    /// Gap left between palm and object before the squeeze closes, m.
    pub squeeze_gap_m: f64,
}

impl Default for DatasetConfig {
    fn default() -> Self {
        Self {
            output_dir: PathBuf::from("target/dataset"),
            catalogue: PathBuf::from("configs/objects.toml"),
            sim: PathBuf::from("configs/sim.toml"),
            perception: PathBuf::from("configs/perception.toml"),
            planning: PathBuf::from("configs/planning.toml"),
            control: PathBuf::from("configs/control.toml"),
            objects: Vec::new(),
            train_seeds: SeedRanges::One([0, 549]),
            validation_seeds: SeedRanges::One([549, 610]),
            test_seeds: SeedRanges::One([610, 732]),
            repushes: 2,
            squeeze: true,
            sweep_speed_m_per_s: 0.05,
            max_approach_angle_rad: 0.9,
            back_sweep_share: 0.5,
            skin_baseline_tau_s: handsight_behaviors::mission::RuntimeConfig::default()
                .skin_baseline_tau_s,
            object_area_m: [[0.25, -0.12], [0.40, 0.12]],
            sweep_timeout_s: 6.0,
            squeeze_gap_m: 0.01,
        }
    }
}

/// Which split a recording belongs to (also a command-line value:
/// `train`, `validation`, `test`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Split {
    /// Fits the weights and the normalisation.
    Train,
    /// Early stopping.
    Validation,
    /// Held out: the reported figures.
    Test,
}

impl Split {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Split::Train => "train",
            Split::Validation => "validation",
            Split::Test => "test",
        }
    }
}

impl DatasetConfig {
    /// Reads and checks a config file.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("reading dataset config {}", path.display()))?;
        let config: Self = toml::from_str(&text)
            .with_context(|| format!("parsing dataset config {}", path.display()))?;
        config
            .validate()
            .with_context(|| format!("checking dataset config {}", path.display()))?;
        Ok(config)
    }

    /// Checks every field, naming the bad one and its range.
    pub fn validate(&self) -> anyhow::Result<()> {
        let splits = [
            ("train_seeds", &self.train_seeds),
            ("validation_seeds", &self.validation_seeds),
            ("test_seeds", &self.test_seeds),
        ];
        let mut ranges = Vec::new();
        for (name, seeds) in splits {
            if seeds.ranges().is_empty() {
                bail!("{name} is []: must name at least one range [first, end)");
            }
            ranges.extend(seeds.ranges().iter().map(|r| (name, *r)));
        }
        for (name, [a, b]) in &ranges {
            if a >= b {
                bail!("{name} has [{a}, {b}): must be a non-empty half-open range [first, end)");
            }
        }
        for (i, (na, [a0, a1])) in ranges.iter().enumerate() {
            for (nb, [b0, b1]) in &ranges[i + 1..] {
                if a0 < b1 && b0 < a1 {
                    bail!("{na} [{a0}, {a1}) and {nb} [{b0}, {b1}) overlap: splits are by seed and must be disjoint");
                }
            }
        }
        if self.repushes > 3 {
            bail!(
                "repushes is {}, allowed [0, 3] (paper 003: up to three)",
                self.repushes
            );
        }
        let positive = [
            ("sweep_speed_m_per_s", self.sweep_speed_m_per_s, 0.25),
            ("sweep_timeout_s", self.sweep_timeout_s, 60.0),
            ("squeeze_gap_m", self.squeeze_gap_m, 0.05),
            ("skin_baseline_tau_s", self.skin_baseline_tau_s, 3600.0),
        ];
        for (name, v, max) in positive {
            if !(v.is_finite() && v > 0.0 && v <= max) {
                bail!("{name} is {v}, allowed (0, {max}]");
            }
        }
        if !(0.0..=1.4).contains(&self.max_approach_angle_rad) {
            bail!(
                "max_approach_angle_rad is {}, allowed [0, 1.4]",
                self.max_approach_angle_rad
            );
        }
        if !(0.0..=1.0).contains(&self.back_sweep_share) {
            bail!(
                "back_sweep_share is {}, allowed [0, 1]",
                self.back_sweep_share
            );
        }
        let [[x0, y0], [x1, y1]] = self.object_area_m;
        let finite = [x0, y0, x1, y1].iter().all(|v| v.is_finite());
        if !(finite && x0 <= x1 && y0 <= y1 && x0 >= 0.1 && x1 <= 0.5 && y0 >= -0.32 && y1 <= 0.32)
        {
            bail!(
                "object_area_m is {:?}: needs [[x0, y0], [x1, y1]] with x0 <= x1 in [0.1, 0.5] m and y0 <= y1 in [-0.32, 0.32] m (the simulated workspace less a hand's reach round the object)",
                self.object_area_m
            );
        }
        Ok(())
    }

    /// Every seed with its split, train first.
    pub fn seeds(&self) -> Vec<(u64, Split)> {
        let mut all = Vec::new();
        for (split, seeds) in [
            (Split::Train, &self.train_seeds),
            (Split::Validation, &self.validation_seeds),
            (Split::Test, &self.test_seeds),
        ] {
            for &[a, b] in seeds.ranges() {
                all.extend((a..b).map(|s| (s, split)));
            }
        }
        all
    }
}

#[cfg(test)]
mod tests {
    use super::{DatasetConfig, SeedRanges, Split};

    fn parse(text: &str) -> anyhow::Result<DatasetConfig> {
        let config: DatasetConfig = toml::from_str(text)?;
        config.validate()?;
        Ok(config)
    }

    #[test]
    fn a_split_takes_one_range_or_several() {
        let c = parse(
            "train_seeds = [[0, 3], [7, 9]]\nvalidation_seeds = [3, 5]\ntest_seeds = [5, 7]\n",
        )
        .unwrap();
        assert_eq!(c.train_seeds, SeedRanges::Many(vec![[0, 3], [7, 9]]));
        let train: Vec<u64> = c
            .seeds()
            .into_iter()
            .filter(|(_, split)| *split == Split::Train)
            .map(|(seed, _)| seed)
            .collect();
        assert_eq!(train, [0, 1, 2, 7, 8]);
        assert_eq!(c.seeds().len(), 9);
    }

    #[test]
    fn overlapping_or_empty_ranges_are_named() {
        let err = parse(
            "train_seeds = [[0, 3], [2, 9]]\nvalidation_seeds = [10, 12]\ntest_seeds = [12, 14]\n",
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("train_seeds [0, 3) and train_seeds [2, 9) overlap"),
            "{err}"
        );
        let err = parse("train_seeds = []\nvalidation_seeds = [10, 12]\ntest_seeds = [12, 14]\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("train_seeds is []"), "{err}");
        let err =
            parse("train_seeds = [[4, 4]]\nvalidation_seeds = [10, 12]\ntest_seeds = [12, 14]\n")
                .unwrap_err()
                .to_string();
        assert!(err.contains("train_seeds has [4, 4)"), "{err}");
    }
}
