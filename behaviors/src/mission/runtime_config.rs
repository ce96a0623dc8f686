//! The mission runtime's own parameters (the `[runtime]` table of a
//! mission file): decision thresholds and rates that belong to the task
//! layer rather than to perception, planning or control.

use serde::{Deserialize, Serialize};

use handsight_control::ToolGravity;

use super::{DragSettings, RidingSettings};
use crate::skills::SkillsConfig;

/// Task-layer parameters, from paper 003 where it gives them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RuntimeConfig {
    /// Control and tick rate, Hz (the paper's 100 Hz).
    pub rate_hz: f64,
    /// tau_cls: a push's decision is accepted at or above this confidence.
    pub confidence_threshold: f64,
    /// The object confidence a bimanual verification must reach to name the
    /// target and lead to the grasp (the blackboard's
    /// `verification_threshold`, `VerifyBimanual`'s `threshold` port). Not
    /// in the paper, whose verification decides by its label alone; 0.8
    /// (not tau_cls): the squeeze is a second look after a confident push,
    /// and the calibrated classifier's right answers come at 0.85-1.0.
    pub verification_threshold: f64,
    /// Re-pushes allowed after the first push of a contact (paper: 3).
    pub max_repushes: u32,
    /// The voxel map is exposed for recording every this many cycles.
    pub map_period_cycles: u32,
    /// Contact points this close above the table are the table, not an
    /// object (the fingertips' proximity sees the table while sweeping), m.
    pub table_contact_band_m: f64,
    /// A sweeping hand also stops for an object when its contact cells
    /// feel this much force together, N, however few they are (a can met
    /// with the back of the hand touches two or three cells; the paper's
    /// cell-count rule alone would let the hand drag it along).
    pub encounter_force_n: f64,
    /// ... or when fresh contact (any number of cells) has lasted this
    /// long, s: proximity contact on two or three cells that persists is an
    /// object the hand is pushing along.
    pub encounter_persist_s: f64,
    /// ... or when more than `encounter_cells` cells have seen a surface
    /// that is not marked, at raw proximity above this (0.3: about 12 mm
    /// on the simulated skin, whose contact threshold 0.6 is about 5 mm),
    /// for `near_persist_s`: an object that stays this near while the hand
    /// sweeps travels with it, pushed where no cell is (the back's three
    /// rows leave 1.3 cm strips bare at its edges; seen: a bleach bottle
    /// and the target shoved along a lane and off the table's front edge,
    /// four back cells reading the bottle at 10.5 mm for 10 s). 1.0: off.
    pub near_proximity_raw: f64,
    /// How long a near surface must persist to stop a sweep, s.
    pub near_persist_s: f64,
    /// A sweeping hand also stops for an object when one cell that looks
    /// ahead (normal within 45 degrees of the hand's motion) has seen an
    /// unmarked surface at an unchanged distance (within
    /// `riding_tolerance_m`) for this long while the hand advanced
    /// `riding_min_travel_m`: a static surface ahead comes closer at the
    /// hand's speed, one that keeps its distance is pushed along (a can met
    /// by the back's bare corner, seen by one column at 13 mm; see
    /// `mission::riding`), s. 0: off.
    pub riding_persist_s: f64,
    /// How far a riding surface's distance may wander, m (the simulated
    /// skin's proximity noise is under 0.5 mm at 13 mm).
    pub riding_tolerance_m: f64,
    /// How far the hand must advance while a surface rides, m.
    pub riding_min_travel_m: f64,
    /// A sweeping hand that no cell tells of contact, moving level at a
    /// steady speed for `drag_window_s`, whose wrist reads at least this
    /// mean force against its motion pushes something with a bare corner
    /// of its back (see `mission::drag`; a light can slides on 0.1 to
    /// 0.25 N, a free sweep's mean stays within 0.01 N): the hand steps
    /// `drag_step_m` across towards that side and 2 cm on, bringing the
    /// object before its cells, N. 0: off.
    pub drag_force_n: f64,
    /// How long the drag's mean is taken over, s.
    pub drag_window_s: f64,
    /// How far across the hand steps towards a drag's side, m.
    pub drag_step_m: f64,
    /// Time constant of the per-cell skin force baselines, s: while a cell
    /// sees no surface its reading is taken as its offset and followed
    /// with this time constant (see `SensorBaseline`); the wrist F/T bias
    /// follows with the same time constant.
    pub skin_baseline_tau_s: f64,
    /// A cell whose proximity sees no surface nearer than this cannot be
    /// touched: its force baseline follows its reading, m (the simulated
    /// skin's force spreads over 8 mm; the fingertips see the table about
    /// 2.5 cm below while sweeping). A hand all of whose cells are so is in
    /// free space, and its wrist bias follows.
    pub skin_free_distance_m: f64,
    /// Tare the wrist F/T in free space (see `SensorBaseline`): its
    /// readings have the bias taken out, the tool's weight left in.
    pub wrist_tare: bool,
    /// A free wrist reading this far from the tared weight is not taken
    /// into the bias, N (something the skin does not see is pushing).
    pub wrist_tare_outlier_n: f64,
    /// Free wrist readings that stay off the bias by more than
    /// `wrist_tare_outlier_n`, steady (within a quarter of it) for this
    /// long while the hand moves `wrist_tare_relock_travel_m`, are the
    /// bias: it is re-seated there, s (a bias that crept while an edge no
    /// cell covers pushed would else stay locked out for the rest of the
    /// run).
    pub wrist_tare_relock_s: f64,
    /// How far the hand must move over those `wrist_tare_relock_s`, m (a
    /// hand held against something does not move).
    pub wrist_tare_relock_travel_m: f64,
    /// The hand below the wrist sensor: the weight a free wrist reads. The
    /// default is the simulated hand (`[hands] mass_kg` 0.8 of
    /// `configs/sim.toml`, whose wrist reads its weight as a force at the
    /// sensor, with no moment); identify the real hand's on the robot.
    pub tool_gravity: ToolGravity,
    /// A sweep meeting an object whose contact points' mean lies this close
    /// (table plane) to a known contact's estimated centre meets that
    /// contact's object again, m (not in the paper: it pushes each object
    /// once and does not say what a moved object met again is).
    pub same_object_radius_m: f64,
    /// A candidate whose bimanual verification failed before classifying
    /// it (no feasible grasp, the squeeze touched something on the way) is
    /// left undecided and taken up again when a sweep meets it, for at
    /// most this many verifications in all.
    pub max_verification_attempts: u32,
    /// A verification grasp whose approach touched something before the
    /// hand's last move in (an object no sweep marked) is re-planned
    /// around it straight away, at most this many times per verification;
    /// past that the verification fails as before.
    pub max_grasp_replans: u32,
    /// A candidate whose verification found no feasible grasp (its
    /// neighbours leave no room for a hand) is pushed by one hand to where
    /// one fits and verified again (`Singulate`), at most this many times
    /// per contact (0: never, the paper's flow).
    pub max_singulations: u32,
    /// Once the search is over without the target, this many revisits of
    /// the contacts whose evidence gave the target the most probability
    /// (each verified with both hands; one whose verification named the
    /// target below `verification_threshold` may be revisited once more)
    /// are made before `not_found` (0: the paper's flow, which ends there).
    pub max_revisits: u32,
    /// A contact is revisited only if its evidence gives the target at
    /// least this probability (object and weight).
    pub min_revisit_probability: f64,
    /// Contact points within this of the other hand's box are the other
    /// hand, not an object (left out of the contacts and the map), m.
    pub other_hand_margin_m: f64,
    /// A mission that has met more contacts than this aborts with the
    /// reason (a search stuck meeting something it cannot mark; missions
    /// of 2-6 objects meet a few tens).
    pub max_contacts: u32,
    /// The skills' speeds, gains, tolerances and durations.
    pub skills: SkillsConfig,
}

impl Default for RuntimeConfig {
    fn default() -> Self {
        Self {
            rate_hz: 100.0,
            confidence_threshold: 0.9,
            verification_threshold: 0.8,
            max_repushes: 3,
            map_period_cycles: 10,
            table_contact_band_m: 0.012,
            encounter_force_n: 0.3,
            encounter_persist_s: 0.2,
            near_proximity_raw: 0.3,
            near_persist_s: 0.5,
            riding_persist_s: 0.6,
            riding_tolerance_m: 0.004,
            riding_min_travel_m: 0.02,
            drag_force_n: 0.06,
            drag_window_s: 0.5,
            drag_step_m: 0.025,
            skin_baseline_tau_s: 2.0,
            skin_free_distance_m: 0.015,
            wrist_tare: true,
            wrist_tare_outlier_n: 2.0,
            wrist_tare_relock_s: 3.0,
            wrist_tare_relock_travel_m: 0.05,
            tool_gravity: ToolGravity {
                centre_of_mass_m: [0.0; 3],
                ..ToolGravity::default()
            },
            same_object_radius_m: 0.07,
            max_verification_attempts: 2,
            max_grasp_replans: 2,
            max_singulations: 1,
            max_revisits: 2,
            min_revisit_probability: 0.01,
            other_hand_margin_m: 0.02,
            max_contacts: 300,
            skills: SkillsConfig::default(),
        }
    }
}

impl RuntimeConfig {
    /// The drag watch's settings.
    pub fn drag(&self) -> DragSettings {
        DragSettings {
            force_n: self.drag_force_n,
            window_s: self.drag_window_s,
        }
    }

    /// The riding-surface watch's settings.
    pub fn riding(&self) -> RidingSettings {
        RidingSettings {
            persist_s: self.riding_persist_s,
            tolerance_m: self.riding_tolerance_m,
            min_travel_m: self.riding_min_travel_m,
        }
    }

    /// Checks every field against its allowed range; the error names it.
    pub fn validate(&self) -> Result<(), String> {
        // (field, value, low, low allowed, high): every real field's range.
        let reals = [
            ("rate_hz", self.rate_hz, 0.0, false, 1000.0),
            (
                "confidence_threshold",
                self.confidence_threshold,
                0.0,
                false,
                1.0,
            ),
            (
                "verification_threshold",
                self.verification_threshold,
                0.0,
                true,
                1.0,
            ),
            (
                "table_contact_band_m",
                self.table_contact_band_m,
                0.0,
                true,
                0.1,
            ),
            (
                "encounter_force_n",
                self.encounter_force_n,
                0.0,
                false,
                20.0,
            ),
            (
                "encounter_persist_s",
                self.encounter_persist_s,
                0.0,
                true,
                10.0,
            ),
            (
                "near_proximity_raw",
                self.near_proximity_raw,
                0.0,
                false,
                1.0,
            ),
            ("near_persist_s", self.near_persist_s, 0.0, true, 10.0),
            ("riding_persist_s", self.riding_persist_s, 0.0, true, 10.0),
            (
                "riding_tolerance_m",
                self.riding_tolerance_m,
                0.0,
                false,
                0.03,
            ),
            ("drag_force_n", self.drag_force_n, 0.0, true, 20.0),
            ("drag_window_s", self.drag_window_s, 0.0, false, 10.0),
            ("drag_step_m", self.drag_step_m, 0.0, true, 0.1),
            (
                "riding_min_travel_m",
                self.riding_min_travel_m,
                0.0,
                true,
                1.0,
            ),
            (
                "skin_baseline_tau_s",
                self.skin_baseline_tau_s,
                0.0,
                false,
                3600.0,
            ),
            (
                "skin_free_distance_m",
                self.skin_free_distance_m,
                0.0,
                true,
                1.0,
            ),
            (
                "wrist_tare_outlier_n",
                self.wrist_tare_outlier_n,
                0.0,
                false,
                100.0,
            ),
            (
                "wrist_tare_relock_s",
                self.wrist_tare_relock_s,
                0.0,
                false,
                3600.0,
            ),
            (
                "wrist_tare_relock_travel_m",
                self.wrist_tare_relock_travel_m,
                0.0,
                true,
                10.0,
            ),
            (
                "same_object_radius_m",
                self.same_object_radius_m,
                0.0,
                true,
                0.5,
            ),
            (
                "min_revisit_probability",
                self.min_revisit_probability,
                0.0,
                true,
                1.0,
            ),
            (
                "other_hand_margin_m",
                self.other_hand_margin_m,
                0.0,
                true,
                0.1,
            ),
        ];
        for (field, v, low, low_allowed, high) in reals {
            let above_low = if low_allowed { v >= low } else { v > low };
            if !(v.is_finite() && above_low && v <= high) {
                let open = if low_allowed { '[' } else { '(' };
                return Err(format!(
                    "runtime.{field} = {v}: must be in {open}{low}, {high}]"
                ));
            }
        }
        // (field, value, low, high): the counts.
        let counts = [
            ("max_repushes", self.max_repushes, 0, 10),
            ("map_period_cycles", self.map_period_cycles, 1, u32::MAX),
            (
                "max_verification_attempts",
                self.max_verification_attempts,
                1,
                10,
            ),
            ("max_grasp_replans", self.max_grasp_replans, 0, 10),
            ("max_singulations", self.max_singulations, 0, 10),
            ("max_revisits", self.max_revisits, 0, 20),
            ("max_contacts", self.max_contacts, 1, 100_000),
        ];
        for (field, v, low, high) in counts {
            if !(low..=high).contains(&v) {
                return Err(if high == u32::MAX {
                    format!("runtime.{field} = {v}: must be >= {low}")
                } else {
                    format!("runtime.{field} = {v}: must be in {low}..={high}")
                });
            }
        }
        self.tool_gravity
            .validate("runtime.tool_gravity")
            .map_err(|e| e.to_string())?;
        self.skills.validate().map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::RuntimeConfig;

    #[test]
    fn a_bad_field_is_named_with_its_range() {
        assert_eq!(RuntimeConfig::default().validate(), Ok(()));
        let bad = |change: fn(&mut RuntimeConfig)| {
            let mut c = RuntimeConfig::default();
            change(&mut c);
            c.validate().unwrap_err()
        };
        assert_eq!(
            bad(|c| c.rate_hz = 0.0),
            "runtime.rate_hz = 0: must be in (0, 1000]"
        );
        assert_eq!(
            bad(|c| c.table_contact_band_m = -0.01),
            "runtime.table_contact_band_m = -0.01: must be in [0, 0.1]"
        );
        assert_eq!(
            bad(|c| c.encounter_persist_s = f64::NAN),
            "runtime.encounter_persist_s = NaN: must be in [0, 10]"
        );
        assert_eq!(
            bad(|c| c.skin_free_distance_m = 2.0),
            "runtime.skin_free_distance_m = 2: must be in [0, 1]"
        );
        assert!(bad(|c| c.tool_gravity.mass_kg = -1.0).contains("runtime.tool_gravity.mass_kg"));
        assert_eq!(
            bad(|c| c.max_repushes = 11),
            "runtime.max_repushes = 11: must be in 0..=10"
        );
        assert_eq!(
            bad(|c| c.map_period_cycles = 0),
            "runtime.map_period_cycles = 0: must be >= 1"
        );
        assert_eq!(
            bad(|c| c.max_verification_attempts = 0),
            "runtime.max_verification_attempts = 0: must be in 1..=10"
        );
    }
}
