//! Every perception parameter, as `configs/perception.toml` holds them.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::{
    AugmentationConfig, CalibratedConfig, ContactConfig, FusionConfig, LearnedConfig,
    PerceptionError, RepresentationConfig, TrainingConfig, WindowingConfig,
};

/// Which classifier a mission uses. The calibrated one must be named
/// explicitly; it exists for controlled-error tests in simulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClassifierKind {
    /// The trained network (the default).
    Learned,
    /// The ground-truth sampler (simulation only).
    Calibrated,
}

/// The perception configuration. Every section has the paper's defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerceptionConfig {
    /// Which classifier.
    #[serde(default = "learned")]
    pub classifier: ClassifierKind,
    /// Point clouds and virtual wrenches.
    #[serde(default)]
    pub representation: RepresentationConfig,
    /// Contact detection.
    #[serde(default)]
    pub contact: ContactConfig,
    /// Windows over a push.
    #[serde(default)]
    pub windowing: WindowingConfig,
    /// Combining pushes.
    #[serde(default)]
    pub fusion: FusionConfig,
    /// The network's sizes.
    #[serde(default)]
    pub learned: LearnedConfig,
    /// Training augmentations.
    #[serde(default)]
    pub augmentation: AugmentationConfig,
    /// Optimiser and schedule.
    #[serde(default)]
    pub training: TrainingConfig,
    /// The calibrated classifier's error model.
    #[serde(default)]
    pub calibrated: CalibratedConfig,
}

fn learned() -> ClassifierKind {
    ClassifierKind::Learned
}

impl Default for PerceptionConfig {
    fn default() -> Self {
        Self {
            classifier: ClassifierKind::Learned,
            representation: RepresentationConfig::default(),
            contact: ContactConfig::default(),
            windowing: WindowingConfig::default(),
            fusion: FusionConfig::default(),
            learned: LearnedConfig::default(),
            augmentation: AugmentationConfig::default(),
            training: TrainingConfig::default(),
            calibrated: CalibratedConfig::default(),
        }
    }
}

impl PerceptionConfig {
    /// Checks every section, and that the network is built for the
    /// windowing's window length.
    pub fn validate(&self) -> Result<(), PerceptionError> {
        self.representation.validate()?;
        self.contact.validate()?;
        self.windowing.validate()?;
        self.fusion.validate()?;
        self.learned.validate()?;
        self.augmentation.validate()?;
        self.training.validate()?;
        self.calibrated.validate()?;
        if self.learned.window_frames != self.windowing.length_frames {
            return Err(crate::error::bad_config(
                "learned.window_frames",
                self.learned.window_frames,
                "equal to windowing.length_frames",
            ));
        }
        Ok(())
    }

    /// Parses and validates TOML text; `origin` names it in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, PerceptionError> {
        let config: Self = toml::from_str(text).map_err(|e| PerceptionError::BadFile {
            path: origin.to_string(),
            reason: e.to_string(),
        })?;
        config.validate()?;
        Ok(config)
    }

    /// Reads, parses and validates a TOML file.
    pub fn load(path: &Path) -> Result<Self, PerceptionError> {
        let text = std::fs::read_to_string(path).map_err(|source| PerceptionError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }
}
