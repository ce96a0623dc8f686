//! The skills' own parameters: speeds, gains, tolerances and durations of
//! the motions that the controllers in `handsight-control` do not set.

use serde::{Deserialize, Serialize};

use crate::mission::MissionError;

/// Skill parameters (the `[runtime.skills]` table of a mission file). Paper
/// 003 values where it gives them; the rest are stated engineering choices.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SkillsConfig {
    /// Hand speed along the zig-zag lanes, m/s (not in the paper).
    pub sweep_speed_m_per_s: f64,
    /// A sweeping hand that gets no closer to its waypoint for this long
    /// gives the waypoint up, s.
    pub sweep_stall_s: f64,
    /// Hand speed for repositioning and grasp approaches, m/s.
    pub transit_speed_m_per_s: f64,
    /// Proportional gain of pose tracking, 1/s: commanded speed per metre
    /// of position error (capped by the skill's speed).
    pub position_gain_per_s: f64,
    /// Proportional gain of orientation tracking, 1/s.
    pub rotation_gain_per_s: f64,
    /// A waypoint counts as reached within this distance, m.
    pub waypoint_tolerance_m: f64,
    /// A push the object holds back ends after this factor times its
    /// nominal duration (distance / speed).
    pub push_time_factor: f64,
    /// Back-off along the push normal after a push, m (paper: "a small
    /// retraction").
    pub push_retract_m: f64,
    /// A skill fails when it takes more than this factor times its nominal
    /// duration, plus `timeout_margin_s`.
    pub timeout_factor: f64,
    /// Added to every skill timeout, s.
    pub timeout_margin_s: f64,
    /// Skin cells reading less total force than this count as untouched
    /// in the controllers' skin wrench, N (about 3 sigma of a cell's noise).
    pub skin_deadband_n: f64,
    /// Gap between palm and object at which grasp closing starts, m.
    pub pre_touch_gap_m: f64,
    /// Hand-centre height for moves over the workspace, m above the table:
    /// the hand's underside must clear every object it may meet, unmarked
    /// ones too (0.35: the catalogue's tallest, the 0.26 m cereal box, plus
    /// the planner hand's 0.08 m half-height and 1 cm; a mission file
    /// checks it against its catalogue).
    pub transit_height_m: f64,
    /// How long the bimanual verification squeeze records once both hands
    /// touch, s (>= one window of T = 100 frames at 100 Hz).
    pub verification_record_s: f64,
    /// Friction coefficient assumed between skin and object for the force
    /// allocation (not measured by touch).
    pub assumed_friction: f64,
    /// Time the allocated grip force is regulated before lifting, s.
    pub grip_settle_s: f64,
    /// Lift height, m (issue #8: 10 cm).
    pub lift_height_m: f64,
    /// Lift speed, m/s.
    pub lift_speed_m_per_s: f64,
    /// Hold time at the top, s (issue #8: 2 s).
    pub hold_s: f64,
    /// A hand whose contact force stays below the closing threshold this
    /// long while gripping has lost the object, s.
    pub lost_contact_s: f64,
    /// A skill stops pressing when a skin cell of its hand feels more than
    /// this, N: well below the safety limit (`limits.max_skin_cell_force_n`,
    /// 15 N), which aborts the mission.
    pub guard_skin_cell_force_n: f64,
    /// ... or when its wrist feels more than this, N (the safety limit
    /// `limits.max_wrist_force_n` is 40 N; the hand's own weight is about 8 N
    /// of the reading).
    pub guard_wrist_force_n: f64,
    /// A hand moving through free space (grasp approach, going round for a
    /// re-push) has touched something when a skin cell feels this much, N
    /// (cell noise is about 0.02 N).
    pub approach_touch_force_n: f64,
    /// A grasp holds the object only if the wrists carry at least this much
    /// more weight holding than gripping on the table, N (the lightest
    /// catalogue object, a 10 g paper cup, weighs 0.098 N; the simulated
    /// wrists' noise, 0.05 N a frame, averages to under 0.005 N over the
    /// hold).
    pub min_carried_load_n: f64,
    /// When the target's catalogue mass is unknown, a lifted object is
    /// weighed against the target's weight class: a load more than this
    /// above the class's heaviest (light 150 g, 1.47 N; medium 300 g,
    /// 2.94 N; heavy has no bound) is not the target, or not it alone (a
    /// neighbour came up with it). It is set down again, N. That check is
    /// one-sided.
    pub carried_load_tolerance_n: f64,
    /// When the target's catalogue mass `m` is known, a lifted object
    /// weighing more than this plus `target_load_tolerance_share * m g`
    /// away from `m g`, either way, is not the target: set down again, N.
    /// Measured against the free hands over 215 retrieved 70 g cans
    /// (0.687 N): 0.615 to 0.664 N, 5th to 95th percentile; the light
    /// non-targets lifted in their place read 0.922 N (a 100 g cube) and
    /// 1.735 N (a 180 g cup).
    pub target_load_tolerance_n: f64,
    /// The share of the target's weight its window grows by, beside
    /// `target_load_tolerance_n`, [0, 1]: the weighing's error grows with
    /// the load (a 349 g can reads 5 % heavy against the grip).
    pub target_load_tolerance_share: f64,
    /// A sweeping hand whose wrist force (world frame) is this far from
    /// its free-sweep baseline is blocked by something its skin does not
    /// feel (the wrist end and the box's edges carry no cells): it holds
    /// still, and the stall rule gives the waypoint up, N. Free sweeps stay
    /// within 5 N of the baseline (measured: p99.9 4.6 N over a whole
    /// mission); a blocked hand's reading rose 30 N in 0.5 s before a
    /// fingertip cell read 31 N in one frame.
    pub sweep_block_force_n: f64,
    /// A verification squeeze whose two palms feel the object, on average,
    /// farther than this across the palm from its middle (horizontally,
    /// perpendicular to the closing direction) opens, moves both hands that
    /// far across and closes again, m: the palm is 8 cm wide, and a 6.6 cm
    /// can held 4.8 cm off its middle sits on its edge and slips out when
    /// lifted (not in paper 003).
    pub recentre_offset_m: f64,
    /// At most this many such re-centrings per squeeze (0: never, the
    /// paper's squeeze). The palm's outer cell rows lie 2.6 cm from its
    /// middle, so an object touching it farther out reads about that:
    /// the second re-centring moves the rest of the way.
    pub max_recentres: u32,
    /// How far both hands open before moving across to re-centre, m: more
    /// than an object's radius (the 3.3 cm can), so that a palm whose edge
    /// touched something standing beside the hand clears it going across.
    pub recentre_open_m: f64,
    /// A hand that a re-centring brought back in, standing still, whose
    /// wrist force in the table plane is this far from what it read free
    /// before the closing presses something beside or behind it, N: both
    /// hands go back in where they were. The hand box's edges carry few
    /// cells: a right hand moved 1 cm across pressed a heavy sugar box at
    /// 2.7 N (truth) with no cell past 1 N; its wrist read 1.10 N off, the
    /// free left one 0.09 N.
    pub recentre_block_force_n: f64,
}

impl Default for SkillsConfig {
    fn default() -> Self {
        Self {
            sweep_speed_m_per_s: 0.05,
            sweep_stall_s: 3.0,
            transit_speed_m_per_s: 0.08,
            position_gain_per_s: 4.0,
            rotation_gain_per_s: 3.0,
            waypoint_tolerance_m: 0.006,
            push_time_factor: 1.5,
            push_retract_m: 0.01,
            timeout_factor: 3.0,
            timeout_margin_s: 2.0,
            skin_deadband_n: 0.05,
            pre_touch_gap_m: 0.015,
            transit_height_m: 0.35,
            verification_record_s: 1.5,
            assumed_friction: 0.4,
            grip_settle_s: 0.5,
            lift_height_m: 0.10,
            lift_speed_m_per_s: 0.05,
            hold_s: 2.0,
            lost_contact_s: 0.3,
            guard_skin_cell_force_n: 9.0,
            guard_wrist_force_n: 28.0,
            approach_touch_force_n: 1.0,
            min_carried_load_n: 0.05,
            carried_load_tolerance_n: 0.5,
            target_load_tolerance_n: 0.1,
            target_load_tolerance_share: 0.15,
            sweep_block_force_n: 8.0,
            recentre_offset_m: 0.01,
            max_recentres: 2,
            recentre_open_m: 0.05,
            recentre_block_force_n: 0.7,
        }
    }
}

impl SkillsConfig {
    /// Checks every field; the error names it and its range.
    pub fn validate(&self) -> Result<(), MissionError> {
        let positive = [
            ("sweep_speed_m_per_s", self.sweep_speed_m_per_s, 1.0),
            ("transit_speed_m_per_s", self.transit_speed_m_per_s, 1.0),
            ("sweep_stall_s", self.sweep_stall_s, 600.0),
            ("position_gain_per_s", self.position_gain_per_s, 100.0),
            ("rotation_gain_per_s", self.rotation_gain_per_s, 100.0),
            ("waypoint_tolerance_m", self.waypoint_tolerance_m, 0.1),
            ("timeout_factor", self.timeout_factor, 100.0),
            ("push_time_factor", self.push_time_factor, 100.0),
            ("pre_touch_gap_m", self.pre_touch_gap_m, 0.2),
            ("transit_height_m", self.transit_height_m, 1.0),
            ("verification_record_s", self.verification_record_s, 30.0),
            ("assumed_friction", self.assumed_friction, 2.0),
            ("lift_height_m", self.lift_height_m, 0.5),
            ("lift_speed_m_per_s", self.lift_speed_m_per_s, 1.0),
            ("lost_contact_s", self.lost_contact_s, 10.0),
            (
                "guard_skin_cell_force_n",
                self.guard_skin_cell_force_n,
                1000.0,
            ),
            ("guard_wrist_force_n", self.guard_wrist_force_n, 1000.0),
            (
                "approach_touch_force_n",
                self.approach_touch_force_n,
                1000.0,
            ),
            ("min_carried_load_n", self.min_carried_load_n, 100.0),
            (
                "carried_load_tolerance_n",
                self.carried_load_tolerance_n,
                100.0,
            ),
            (
                "target_load_tolerance_n",
                self.target_load_tolerance_n,
                100.0,
            ),
            ("sweep_block_force_n", self.sweep_block_force_n, 1000.0),
            ("recentre_offset_m", self.recentre_offset_m, 0.1),
            ("recentre_open_m", self.recentre_open_m, 0.2),
            ("recentre_block_force_n", self.recentre_block_force_n, 100.0),
        ];
        for (name, v, max) in positive {
            if !(v.is_finite() && v > 0.0 && v <= max) {
                return Err(MissionError::config(
                    format!("runtime.skills.{name}"),
                    v,
                    format!("in (0, {max}]"),
                ));
            }
        }
        let non_negative = [
            ("push_retract_m", self.push_retract_m, 0.1),
            ("skin_deadband_n", self.skin_deadband_n, 1.0),
            ("timeout_margin_s", self.timeout_margin_s, 60.0),
            ("grip_settle_s", self.grip_settle_s, 10.0),
            ("hold_s", self.hold_s, 60.0),
            (
                "target_load_tolerance_share",
                self.target_load_tolerance_share,
                1.0,
            ),
        ];
        for (name, v, max) in non_negative {
            if !(v.is_finite() && (0.0..=max).contains(&v)) {
                return Err(MissionError::config(
                    format!("runtime.skills.{name}"),
                    v,
                    format!("in [0, {max}]"),
                ));
            }
        }
        if self.max_recentres > 10 {
            return Err(MissionError::config(
                "runtime.skills.max_recentres",
                self.max_recentres,
                "in [0, 10]",
            ));
        }
        Ok(())
    }

    /// The timeout of a motion that nominally takes `nominal_s`.
    pub fn timeout_s(&self, nominal_s: f64) -> f64 {
        self.timeout_factor * nominal_s + self.timeout_margin_s
    }
}
