//! The mission runtime's own parameters (the `[runtime]` table of a
//! mission file): decision thresholds and rates that belong to the task
//! layer rather than to perception, planning or control.

use serde::{Deserialize, Serialize};

/// Task-layer parameters, from paper 003 where it gives them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RuntimeConfig {
    /// Control and tick rate, Hz (the paper's 100 Hz).
    pub rate_hz: f64,
    /// tau_cls: a push's decision is accepted at or above this confidence.
    pub confidence_threshold: f64,
    /// Re-pushes allowed after the first push of a contact (paper: 3).
    pub max_repushes: u32,
    /// The voxel map is exposed for recording every this many cycles.
    pub map_period_cycles: u32,
}

impl Default for RuntimeConfig {
    fn default() -> Self {
        Self {
            rate_hz: 100.0,
            confidence_threshold: 0.9,
            max_repushes: 3,
            map_period_cycles: 10,
        }
    }
}

impl RuntimeConfig {
    /// Checks every field against its allowed range; the error names it.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.rate_hz.is_finite() && self.rate_hz > 0.0 && self.rate_hz <= 1000.0) {
            return Err(format!(
                "runtime.rate_hz = {}: must be in (0, 1000]",
                self.rate_hz
            ));
        }
        if !(self.confidence_threshold.is_finite()
            && self.confidence_threshold > 0.0
            && self.confidence_threshold <= 1.0)
        {
            return Err(format!(
                "runtime.confidence_threshold = {}: must be in (0, 1]",
                self.confidence_threshold
            ));
        }
        if self.max_repushes > 10 {
            return Err(format!(
                "runtime.max_repushes = {}: must be in 0..=10",
                self.max_repushes
            ));
        }
        if self.map_period_cycles == 0 {
            return Err("runtime.map_period_cycles = 0: must be >= 1".to_string());
        }
        Ok(())
    }
}
