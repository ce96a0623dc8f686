//! Every control parameter in one file: `configs/control.toml`.

use serde::{Deserialize, Serialize};

use crate::{
    AdmittanceConfig, AllocationConfig, ControlError, GraspClosingConfig, GraspLoadConfig,
    PushConfig, WidthRegulatorConfig,
};

/// The control section of handsight's configuration. Every field defaults
/// to the papers' value where they give one (see each type).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlConfig {
    /// Admittance for free motion along a path (the search).
    pub free_motion: AdmittanceConfig,
    /// The force-limited push.
    pub push: PushConfig,
    /// Grasp closing with the 0.3 N contact threshold.
    pub grasp_closing: GraspClosingConfig,
    /// What a grasp must hold, from the weight class.
    pub grasp_load: GraspLoadConfig,
    /// Solver settings of the force allocation.
    pub force_allocation: AllocationConfig,
    /// Gripper width regulation (paper 004, eq. 17).
    pub width_regulation: WidthRegulatorConfig,
}

impl ControlConfig {
    /// Parses TOML text, then validates it; errors name the field.
    pub fn from_toml(text: &str) -> Result<Self, ControlError> {
        let config: Self = toml::from_str(text).map_err(|e| ControlError::Config(e.to_string()))?;
        config.validate()?;
        Ok(config)
    }

    /// Checks every section, naming the first bad field.
    pub fn validate(&self) -> Result<(), ControlError> {
        self.free_motion.validate("free_motion")?;
        self.push.validate("push")?;
        self.grasp_closing.validate("grasp_closing")?;
        self.grasp_load.validate("grasp_load")?;
        self.force_allocation.validate("force_allocation")?;
        self.width_regulation.validate("width_regulation")
    }
}
