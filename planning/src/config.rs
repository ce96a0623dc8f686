//! Planning parameters: every default in one place, from paper 003
//! (Tactile Hide-and-Seek, section III-B) where the paper gives a number,
//! otherwise a stated engineering choice.

use std::f64::consts::FRAC_PI_2;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::PlanningError;

/// All planning parameters, as in `configs/planning.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct PlanningConfig {
    /// The tactile voxel map.
    pub map: MapConfig,
    /// The hand's collision and sweep shape.
    pub hand: HandConfig,
    /// The zig-zag search.
    pub zigzag: ZigzagConfig,
    /// Push and re-push.
    pub push: PushConfig,
    /// Bimanual grasp synthesis.
    pub grasp: GraspConfig,
}

/// The tactile voxel map (paper: 2 cm voxels, unknown/free/contact).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MapConfig {
    /// Voxel edge length (paper: 2 cm).
    pub voxel_size_m: f64,
    /// World position of the workspace's minimum corner; its z is the table
    /// surface. Robot frame: x forward, y left, z up.
    pub origin_m: [f64; 3],
    /// Workspace size along x, y, z (issue 4: 60 x 80 x 15 cm). Each is
    /// rounded up to whole voxels.
    pub extent_m: [f64; 3],
    /// Proximity range `d_max` (paper eq. 5: 0.03 m); a ray without
    /// detection frees voxels up to this distance.
    pub proximity_range_m: f64,
    /// Margin added around a non-target object to make its collision region
    /// (not in the paper: one voxel).
    pub collision_margin_m: f64,
    /// Where the left and right arm regions meet, as a fraction of the y
    /// extent from the right (minimum y) edge; rounded to a voxel boundary.
    /// The paper gives each arm a distinct, non-overlapping region; 0.5
    /// splits the table in half.
    pub split_fraction: f64,
}

impl Default for MapConfig {
    fn default() -> Self {
        Self {
            voxel_size_m: 0.02,
            origin_m: [0.30, -0.40, 0.0],
            extent_m: [0.60, 0.80, 0.15],
            proximity_range_m: 0.03,
            collision_margin_m: 0.02,
            split_fraction: 0.5,
        }
    }
}

/// The hand as a box in its own frame: x is the palm normal (the skin faces
/// +x), y the hand's width, z up towards the wrist. The paper does not give
/// the TOMM hand's size; these are a typical humanoid hand held upright.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HandConfig {
    /// Half extents of the hand box along its x, y, z.
    pub half_extents_m: [f64; 3],
    /// When a hand rotates between two frames, its sweep is split into steps
    /// in which no corner moves more than this (conservative: a voxel is only
    /// freed if the hand surely passed through it).
    pub sweep_rotation_step_m: f64,
}

impl Default for HandConfig {
    fn default() -> Self {
        Self {
            half_extents_m: [0.02, 0.045, 0.08],
            sweep_rotation_step_m: 0.005,
        }
    }
}

/// The boustrophedon search over each arm's region.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ZigzagConfig {
    /// Width across the lane that one pass of the hand senses (default: the
    /// hand's width, 2 x 0.045 m).
    pub sensing_width_m: f64,
    /// Minimum overlap of neighbouring lanes as a fraction of the sensing
    /// width; lanes are spread evenly, so the real overlap is at least this
    /// and uses the fewest lanes that achieve it.
    pub lane_overlap_fraction: f64,
    /// Gap between the hand's bottom and the table while sweeping ("just
    /// above the table").
    pub sweep_clearance_m: f64,
    /// Extra gap between the hand and a collision region (which already
    /// includes `map.collision_margin_m`) when passing over or beside it;
    /// must be positive so that a planned path never touches a region.
    pub lift_clearance_m: f64,
    /// Steepest rise over run of a lift or descent; with the cosine ramp the
    /// steepest point is pi/2 times the mean slope.
    pub max_ramp_slope: f64,
    /// Shortest horizontal run of a lift or descent.
    pub min_ramp_length_m: f64,
    /// Spacing of the waypoints handed to the controller.
    pub waypoint_spacing_m: f64,
    /// Coverage at which a region counts as fully covered (paper: explore
    /// until every voxel is explored). Coverage is of the voxels the hand
    /// can reach (see [`crate::Coverage`]).
    pub coverage_done_fraction: f64,
    /// Highest the hand's bottom may rise above the table to pass over a
    /// collision region (not in the paper: about the height at which the
    /// TOMM arms still reach the whole table with the hand upright). A
    /// region whose top plus `lift_clearance_m` is higher is an
    /// `ObstacleTooTall` error for any path that must cross it.
    pub max_lift_m: f64,
    /// Rounds of gap passes after the lanes: each round predicts which
    /// reachable voxels the path so far leaves unknown (those under the
    /// lifted hand beside an obstacle, ramps included) and adds low passes
    /// over them at sweep height. 0 turns gap passes off.
    pub gap_pass_rounds: u32,
    /// Yaw of the left hand while searching (0: palm facing forward, +x).
    pub left_hand_yaw_rad: f64,
    /// Yaw of the right hand while searching.
    pub right_hand_yaw_rad: f64,
}

impl Default for ZigzagConfig {
    fn default() -> Self {
        Self {
            sensing_width_m: 0.09,
            lane_overlap_fraction: 0.1,
            sweep_clearance_m: 0.005,
            lift_clearance_m: 0.005,
            max_ramp_slope: 1.0,
            min_ramp_length_m: 0.04,
            waypoint_spacing_m: 0.01,
            coverage_done_fraction: 1.0,
            max_lift_m: 0.30,
            gap_pass_rounds: 3,
            left_hand_yaw_rad: 0.0,
            right_hand_yaw_rad: 0.0,
        }
    }
}

/// Push and re-push (paper: about 5 cm along the eq. 3 normal, about 2 s,
/// up to three more pushes after a tangential move around the object).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PushConfig {
    /// Push length along `-n` (paper: about 5 cm).
    pub push_distance_m: f64,
    /// Push speed limit: 5 cm in the paper's 2 s trajectory.
    pub max_speed_m_per_s: f64,
    /// Push force limit (not in the paper; a light push that moves 0-300 g
    /// objects on a table without tipping the heavy ones).
    pub max_force_n: f64,
    /// Eq. 3 guard: `|p_hand - mean(p_contact)|` below this is degenerate.
    pub min_normal_length_m: f64,
    /// Eq. 3 guard: the normal's horizontal share below this (contact under
    /// or over the hand) is degenerate.
    pub min_horizontal_fraction: f64,
    /// Angle of each tangential move around the object centre; 90 degrees
    /// gives a box's four faces for the first push and three re-pushes.
    pub repush_angle_rad: f64,
    /// Re-pushes after the first push (paper: up to three).
    pub max_repushes: u32,
    /// The hand backs off this far from the object before moving around it.
    pub repush_standoff_m: f64,
    /// Arc waypoints are spaced at most this angle apart.
    pub arc_step_rad: f64,
    /// Depth behind the contact patch at which the object's centre is
    /// assumed when only one side has been touched (not in the paper: a
    /// typical radius of the tabletop objects).
    pub assumed_object_radius_m: f64,
    /// How far past its own search region a hand going round an object
    /// (a re-push, or a first push moved to another side) may take its
    /// centre: over the split into the other arm's region, or past the
    /// map's edge over the table's margin; never out of the workspace box,
    /// nor into the other hand. Not in the paper, whose regions are
    /// simply distinct: with 0, an object near the split can be pushed
    /// only from its own arm's side (in 200 learned missions, re-pushes
    /// of half the contacts were refused, mostly at the split).
    pub repush_reach_m: f64,
    /// How far a singulating push goes, m (not in the paper: the push
    /// that moves an object hemmed in by its neighbours to where a
    /// bimanual grasp fits, [`crate::plan_singulation`]). Longer than the
    /// classification push: a hand needs about 7 cm beside an object (its
    /// 4 cm thickness and the grasp's shortest 3 cm approach).
    pub singulation_push_m: f64,
}

impl Default for PushConfig {
    fn default() -> Self {
        Self {
            push_distance_m: 0.05,
            max_speed_m_per_s: 0.025,
            max_force_n: 5.0,
            min_normal_length_m: 0.001,
            min_horizontal_fraction: 0.2,
            repush_angle_rad: FRAC_PI_2,
            max_repushes: 3,
            repush_standoff_m: 0.02,
            arc_step_rad: 0.1,
            assumed_object_radius_m: 0.04,
            repush_reach_m: 0.08,
            singulation_push_m: 0.08,
        }
    }
}

/// Bimanual grasp synthesis from the accumulated object point cloud.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GraspConfig {
    /// The hands start this far outside their grasp poses, along the axis.
    pub approach_distance_m: f64,
    /// When no axis is free of collision regions at `approach_distance_m`,
    /// approaches 1 cm shorter each are tried, down to this (retreats no
    /// longer than the approach): in clutter a neighbour's region often
    /// lies within the full approach of the target's only free sides.
    /// Equal to `approach_distance_m`: only the full approach.
    pub min_approach_distance_m: f64,
    /// After releasing, the hands back off this far along the axis.
    pub retreat_distance_m: f64,
    /// How far the grasp keeps its hands from a marked object's voxel
    /// bounds (the sweeps keep `map.collision_margin_m`). Those bounds
    /// already reach up to a voxel beyond the surface felt, and the
    /// approach is force-guarded: a hand that touches something on its way
    /// stops, and the grasp is re-planned around what it touched. 0: the
    /// bounds themselves.
    pub obstacle_margin_m: f64,
    /// Candidate grasp axes in the table plane are this far apart.
    pub axis_search_step_rad: f64,
    /// A grasp axis must have at least this lateral (y) component, so that
    /// the left hand stays left of the right one (0.5: within 60 degrees of
    /// the y axis).
    pub min_axis_lateral_component: f64,
    /// Gap between the hand's bottom and the table at the grasp.
    pub table_clearance_m: f64,
    /// Widest object the two hands can hold.
    pub max_object_width_m: f64,
    /// Minimum corner of the box the left hand can reach (not in the paper:
    /// set from your robot).
    pub left_reach_min_m: [f64; 3],
    /// Maximum corner of the box the left hand can reach.
    pub left_reach_max_m: [f64; 3],
    /// Minimum corner of the box the right hand can reach.
    pub right_reach_min_m: [f64; 3],
    /// Maximum corner of the box the right hand can reach.
    pub right_reach_max_m: [f64; 3],
}

impl Default for GraspConfig {
    fn default() -> Self {
        Self {
            approach_distance_m: 0.10,
            min_approach_distance_m: 0.03,
            retreat_distance_m: 0.10,
            obstacle_margin_m: 0.0,
            axis_search_step_rad: 5.0_f64.to_radians(),
            min_axis_lateral_component: 0.5,
            table_clearance_m: 0.01,
            max_object_width_m: 0.30,
            left_reach_min_m: [0.15, -0.30, 0.0],
            left_reach_max_m: [1.05, 0.70, 0.60],
            right_reach_min_m: [0.15, -0.70, 0.0],
            right_reach_max_m: [1.05, 0.30, 0.60],
        }
    }
}

fn check(
    field: &'static str,
    value: f64,
    ok: bool,
    range: &'static str,
) -> Result<(), PlanningError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(PlanningError::InvalidConfig {
            field,
            value: value.to_string(),
            range,
        })
    }
}

fn positive(field: &'static str, v: f64) -> Result<(), PlanningError> {
    check(field, v, v > 0.0, "(0, inf)")
}

fn non_negative(field: &'static str, v: f64) -> Result<(), PlanningError> {
    check(field, v, v >= 0.0, "[0, inf)")
}

fn finite3(field: &'static str, v: [f64; 3]) -> Result<(), PlanningError> {
    for x in v {
        check(field, x, true, "finite numbers")?;
    }
    Ok(())
}

impl PlanningConfig {
    /// Reads and validates a TOML file.
    pub fn from_file(path: &Path) -> Result<Self, PlanningError> {
        let text = std::fs::read_to_string(path).map_err(|source| PlanningError::ConfigRead {
            path: path.to_path_buf(),
            source,
        })?;
        let config: Self = toml::from_str(&text).map_err(|e| PlanningError::ConfigParse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        config.validate()?;
        Ok(config)
    }

    /// Checks every field; the error names the first bad one and its range.
    pub fn validate(&self) -> Result<(), PlanningError> {
        self.map.validate()?;
        self.hand.validate()?;
        self.zigzag.validate()?;
        self.push.validate()?;
        self.grasp.validate()
    }
}

impl MapConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), PlanningError> {
        check(
            "map.voxel_size_m",
            self.voxel_size_m,
            self.voxel_size_m >= 0.001 && self.voxel_size_m <= 1.0,
            "[0.001, 1] m",
        )?;
        finite3("map.origin_m", self.origin_m)?;
        for &e in &self.extent_m {
            check(
                "map.extent_m",
                e,
                e >= self.voxel_size_m && e / self.voxel_size_m <= 4096.0,
                "[voxel_size_m, 4096 voxels] on each axis",
            )?;
        }
        let cells = self
            .extent_m
            .iter()
            .map(|e| (e / self.voxel_size_m).ceil())
            .product::<f64>();
        check(
            "map.extent_m",
            cells,
            cells <= 64.0e6,
            "at most 64 million voxels in all",
        )?;
        positive("map.proximity_range_m", self.proximity_range_m)?;
        non_negative("map.collision_margin_m", self.collision_margin_m)?;
        check(
            "map.split_fraction",
            self.split_fraction,
            self.split_fraction > 0.0 && self.split_fraction < 1.0,
            "(0, 1)",
        )?;
        let ny = (self.extent_m[1] / self.voxel_size_m).ceil();
        let split = (self.split_fraction * ny).round();
        check(
            "map.split_fraction",
            self.split_fraction,
            split >= 1.0 && split <= ny - 1.0,
            "a split that leaves at least one voxel column to each arm",
        )
    }
}

impl HandConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), PlanningError> {
        for h in self.half_extents_m {
            check(
                "hand.half_extents_m",
                h,
                h > 0.0 && h <= 1.0,
                "(0, 1] m each",
            )?;
        }
        let min_half = self
            .half_extents_m
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        check(
            "hand.sweep_rotation_step_m",
            self.sweep_rotation_step_m,
            self.sweep_rotation_step_m > 0.0 && self.sweep_rotation_step_m < min_half,
            "(0, smallest hand half extent) m",
        )
    }
}

impl ZigzagConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), PlanningError> {
        positive("zigzag.sensing_width_m", self.sensing_width_m)?;
        check(
            "zigzag.lane_overlap_fraction",
            self.lane_overlap_fraction,
            (0.0..0.9).contains(&self.lane_overlap_fraction),
            "[0, 0.9)",
        )?;
        non_negative("zigzag.sweep_clearance_m", self.sweep_clearance_m)?;
        positive("zigzag.lift_clearance_m", self.lift_clearance_m)?;
        check(
            "zigzag.max_ramp_slope",
            self.max_ramp_slope,
            self.max_ramp_slope > 0.0 && self.max_ramp_slope <= 10.0,
            "(0, 10]",
        )?;
        positive("zigzag.min_ramp_length_m", self.min_ramp_length_m)?;
        check(
            "zigzag.waypoint_spacing_m",
            self.waypoint_spacing_m,
            self.waypoint_spacing_m >= 0.0005 && self.waypoint_spacing_m <= 0.1,
            "[0.0005, 0.1] m",
        )?;
        check(
            "zigzag.coverage_done_fraction",
            self.coverage_done_fraction,
            self.coverage_done_fraction > 0.0 && self.coverage_done_fraction <= 1.0,
            "(0, 1]",
        )?;
        check(
            "zigzag.max_lift_m",
            self.max_lift_m,
            self.max_lift_m > self.sweep_clearance_m && self.max_lift_m <= 2.0,
            "(sweep_clearance_m, 2] m",
        )?;
        check(
            "zigzag.gap_pass_rounds",
            f64::from(self.gap_pass_rounds),
            self.gap_pass_rounds <= 8,
            "[0, 8]",
        )?;
        check(
            "zigzag.left_hand_yaw_rad",
            self.left_hand_yaw_rad,
            true,
            "finite",
        )?;
        check(
            "zigzag.right_hand_yaw_rad",
            self.right_hand_yaw_rad,
            true,
            "finite",
        )
    }
}

impl PushConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), PlanningError> {
        check(
            "push.push_distance_m",
            self.push_distance_m,
            self.push_distance_m > 0.0 && self.push_distance_m <= 0.5,
            "(0, 0.5] m",
        )?;
        positive("push.max_speed_m_per_s", self.max_speed_m_per_s)?;
        positive("push.max_force_n", self.max_force_n)?;
        positive("push.min_normal_length_m", self.min_normal_length_m)?;
        check(
            "push.min_horizontal_fraction",
            self.min_horizontal_fraction,
            self.min_horizontal_fraction > 0.0 && self.min_horizontal_fraction <= 1.0,
            "(0, 1]",
        )?;
        check(
            "push.repush_angle_rad",
            self.repush_angle_rad,
            self.repush_angle_rad > 0.0 && self.repush_angle_rad <= std::f64::consts::PI,
            "(0, pi]",
        )?;
        check(
            "push.max_repushes",
            f64::from(self.max_repushes),
            self.max_repushes <= 16,
            "[0, 16]",
        )?;
        non_negative("push.repush_standoff_m", self.repush_standoff_m)?;
        check(
            "push.arc_step_rad",
            self.arc_step_rad,
            self.arc_step_rad > 0.0 && self.arc_step_rad <= 1.0,
            "(0, 1] rad",
        )?;
        non_negative("push.assumed_object_radius_m", self.assumed_object_radius_m)?;
        check(
            "push.repush_reach_m",
            self.repush_reach_m,
            (0.0..=0.3).contains(&self.repush_reach_m),
            "[0, 0.3] m",
        )?;
        check(
            "push.singulation_push_m",
            self.singulation_push_m,
            self.singulation_push_m > 0.0 && self.singulation_push_m <= 0.3,
            "(0, 0.3] m",
        )
    }
}

impl GraspConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), PlanningError> {
        positive("grasp.approach_distance_m", self.approach_distance_m)?;
        check(
            "grasp.min_approach_distance_m",
            self.min_approach_distance_m,
            self.min_approach_distance_m > 0.0
                && self.min_approach_distance_m <= self.approach_distance_m,
            "(0, grasp.approach_distance_m]",
        )?;
        non_negative("grasp.retreat_distance_m", self.retreat_distance_m)?;
        check(
            "grasp.obstacle_margin_m",
            self.obstacle_margin_m,
            (0.0..=0.1).contains(&self.obstacle_margin_m),
            "[0, 0.1] m",
        )?;
        check(
            "grasp.axis_search_step_rad",
            self.axis_search_step_rad,
            self.axis_search_step_rad >= 1e-4 && self.axis_search_step_rad <= 0.5,
            "[1e-4, 0.5] rad",
        )?;
        check(
            "grasp.min_axis_lateral_component",
            self.min_axis_lateral_component,
            (0.0..=1.0).contains(&self.min_axis_lateral_component),
            "[0, 1]",
        )?;
        non_negative("grasp.table_clearance_m", self.table_clearance_m)?;
        positive("grasp.max_object_width_m", self.max_object_width_m)?;
        for (field, lo, hi) in [
            (
                "grasp.left_reach_max_m",
                self.left_reach_min_m,
                self.left_reach_max_m,
            ),
            (
                "grasp.right_reach_max_m",
                self.right_reach_min_m,
                self.right_reach_max_m,
            ),
        ] {
            finite3(field, lo)?;
            finite3(field, hi)?;
            for i in 0..3 {
                check(
                    field,
                    hi[i],
                    hi[i] > lo[i],
                    "above the matching reach minimum",
                )?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        PlanningConfig::default().validate().unwrap();
    }

    #[test]
    fn bad_voxel_size_is_named() {
        let mut c = PlanningConfig::default();
        c.map.voxel_size_m = 0.0;
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("map.voxel_size_m"), "{e}");
    }

    #[test]
    fn nan_is_rejected() {
        let mut c = PlanningConfig::default();
        c.push.push_distance_m = f64::NAN;
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("push.push_distance_m"), "{e}");
    }

    #[test]
    fn unknown_fields_are_rejected() {
        let r: Result<PlanningConfig, _> = toml::from_str("[map]\nvoxel_size = 0.02\n");
        assert!(r.is_err());
    }
}
