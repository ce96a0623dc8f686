//! Parameters of the per-frame representations (eq. 4-10) and of contact
//! detection.

use serde::{Deserialize, Serialize};

use crate::error::bad_config;
use crate::PerceptionError;

/// Point cloud and virtual wrench parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RepresentationConfig {
    /// `d_max` of eq. 5, m (paper: 0.03): the largest displacement of a
    /// point along its normal, and the displacement when nothing is detected.
    pub max_distance_m: f64,
    /// Total cell force that maps to the blue channel's 1 (eq. 6's
    /// normalised force `f~ = min(f / full_scale, 1)`), N.
    pub force_full_scale_n: f64,
    /// `w_p` of eq. 7: virtual force per unit of raw proximity, N.
    pub proximity_gain_n: f64,
    /// `w_f` of eq. 7: gain on the summed sub-electrode forces, dimensionless.
    pub force_gain: f64,
    /// Whether the classifier's point cloud ([`crate::frame_features`])
    /// gives each point relative to the primary hand's position (world
    /// axes) instead of in the world: the cloud anchored to the EE pose,
    /// so that an object's shape does not depend on where it stands (the
    /// pose modality still carries the position). The map's cloud
    /// ([`crate::tactile_point_cloud`]) is always in the world. A model is
    /// trained and used with one setting (its `classifier.json` records
    /// it). Default: true.
    #[serde(default = "default_points_relative_to_hand")]
    pub points_relative_to_hand: bool,
}

fn default_points_relative_to_hand() -> bool {
    true
}

impl Default for RepresentationConfig {
    fn default() -> Self {
        Self {
            max_distance_m: 0.03,
            force_full_scale_n: 5.0,
            proximity_gain_n: 1.0,
            force_gain: 1.0,
            points_relative_to_hand: true,
        }
    }
}

impl RepresentationConfig {
    /// Checks each field is positive, finite and within its range.
    pub fn validate(&self) -> Result<(), PerceptionError> {
        for (field, v, hi) in [
            ("representation.max_distance_m", self.max_distance_m, 1.0),
            (
                "representation.force_full_scale_n",
                self.force_full_scale_n,
                1000.0,
            ),
            (
                "representation.proximity_gain_n",
                self.proximity_gain_n,
                1000.0,
            ),
            ("representation.force_gain", self.force_gain, 1000.0),
        ] {
            if !(v > 0.0 && v <= hi) {
                return Err(bad_config(field, v, &format!("(0, {hi}]")));
            }
        }
        Ok(())
    }
}

/// Contact detection parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactConfig {
    /// A cell whose total force exceeds this is in contact, N.
    pub force_threshold_n: f64,
    /// A cell whose raw proximity exceeds this is in contact, dimensionless
    /// in `(0, 1]`.
    pub proximity_threshold: f64,
    /// An object is encountered when more cells than this are in contact
    /// (paper: "exceed a threshold").
    pub encounter_cells: usize,
    /// Contact points lower than this, m, world frame, are the table top
    /// (`z = 0`), not an object: a hand sweeping 5 mm above the table sees
    /// the table with its downward cells (not in the paper, whose
    /// threshold is tuned on the real skin).
    #[serde(default = "default_min_contact_height_m")]
    pub min_contact_height_m: f64,
}

fn default_min_contact_height_m() -> f64 {
    0.01
}

impl Default for ContactConfig {
    fn default() -> Self {
        Self {
            force_threshold_n: 0.1,
            proximity_threshold: 0.6,
            encounter_cells: 1,
            min_contact_height_m: default_min_contact_height_m(),
        }
    }
}

impl ContactConfig {
    /// Checks the thresholds.
    pub fn validate(&self) -> Result<(), PerceptionError> {
        if !(self.force_threshold_n > 0.0 && self.force_threshold_n <= 100.0) {
            return Err(bad_config(
                "contact.force_threshold_n",
                self.force_threshold_n,
                "(0, 100]",
            ));
        }
        if !(self.proximity_threshold > 0.0 && self.proximity_threshold <= 1.0) {
            return Err(bad_config(
                "contact.proximity_threshold",
                self.proximity_threshold,
                "(0, 1]",
            ));
        }
        if self.encounter_cells >= crate::CELLS {
            return Err(bad_config(
                "contact.encounter_cells",
                self.encounter_cells,
                "[0, 87]",
            ));
        }
        if !(-1.0..=1.0).contains(&self.min_contact_height_m) {
            return Err(bad_config(
                "contact.min_contact_height_m",
                self.min_contact_height_m,
                "[-1, 1]",
            ));
        }
        Ok(())
    }
}
