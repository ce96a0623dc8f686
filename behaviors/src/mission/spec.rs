//! What a mission is given: the validated content of a mission file.

use std::path::PathBuf;

use handsight_control::ControlConfig;
use handsight_perception::{FusionRule, Label, PerceptionConfig};
use handsight_planning::PlanningConfig;
use serde::{Deserialize, Serialize};

use super::RuntimeConfig;

/// Everything the runtime needs, already read and validated by the caller
/// (the command line reads `MISSION.toml` into this).
#[derive(Clone, Debug)]
pub struct MissionSpec {
    /// The mission's name, for reports and the recording.
    pub name: String,
    /// The tree file (BehaviorTree.CPP v4 XML).
    pub tree_path: PathBuf,
    /// The tree to run; `None`: the file's `main_tree_to_execute`.
    pub tree_id: Option<String>,
    /// What to retrieve: object class index and weight class.
    pub target: Label,
    /// The target's mass, kg, as the object catalogue gives it for that
    /// weight variant: a lifted object is weighed against it
    /// ([`crate::skills::LoadWindow::for_target`]). `None`: unknown, and
    /// a lift is weighed against the weight class's bound alone.
    pub target_mass_kg: Option<f64>,
    /// The 34 object class names in classifier order (the catalogue order).
    pub class_names: Vec<String>,
    /// How pushes' evidence about one contact combines.
    pub evidence_policy: FusionRule,
    /// Force, workspace and time limits.
    pub limits: SafetyLimits,
    /// Map, zig-zag, push and grasp planning parameters.
    pub planning: PlanningConfig,
    /// Admittance, push, closing and force allocation parameters.
    pub control: ControlConfig,
    /// Representation, contact, windowing and fusion parameters.
    pub perception: PerceptionConfig,
    /// Task-layer thresholds and rates.
    pub runtime: RuntimeConfig,
    /// The run's seed (recorded in the report).
    pub seed: u64,
}

/// The mission's safety limits; crossing one aborts the run to a safe stop.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SafetyLimits {
    /// Largest total force any one skin cell may feel, N.
    pub max_skin_cell_force_n: f64,
    /// Largest wrist F/T force magnitude, N.
    pub max_wrist_force_n: f64,
    /// Simulated (or wall, on a real robot) time limit of the whole mission, s.
    pub time_limit_s: f64,
    /// Lower corner of the box no hand may leave (world frame), m.
    pub workspace_min_m: [f64; 3],
    /// Upper corner of that box, m.
    pub workspace_max_m: [f64; 3],
}

impl Default for SafetyLimits {
    fn default() -> Self {
        Self {
            max_skin_cell_force_n: 15.0,
            max_wrist_force_n: 40.0,
            time_limit_s: 600.0,
            workspace_min_m: [-0.05, -0.55, -0.01],
            workspace_max_m: [0.80, 0.55, 0.60],
        }
    }
}

impl SafetyLimits {
    /// Checks every limit is finite and positive and the box is not empty;
    /// the error names the field and its allowed range.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("max_skin_cell_force_n", self.max_skin_cell_force_n),
            ("max_wrist_force_n", self.max_wrist_force_n),
            ("time_limit_s", self.time_limit_s),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("limits.{name} = {v}: must be finite and > 0"));
            }
        }
        for axis in 0..3 {
            let (lo, hi) = (self.workspace_min_m[axis], self.workspace_max_m[axis]);
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(format!(
                    "limits.workspace_min_m[{axis}] = {lo}, workspace_max_m[{axis}] = {hi}: \
                     must be finite with min < max"
                ));
            }
        }
        Ok(())
    }
}
