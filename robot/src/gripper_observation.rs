//! The parallel gripper's state.

use serde::{Deserialize, Serialize};

/// What a parallel gripper reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GripperObservation {
    /// Opening between the jaws, m.
    pub width_m: f64,
    /// Grip force the motor reports, N.
    pub force_n: f64,
}
