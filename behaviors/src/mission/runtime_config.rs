//! The mission runtime's own parameters (the `[runtime]` table of a
//! mission file): decision thresholds and rates that belong to the task
//! layer rather than to perception, planning or control.

use serde::{Deserialize, Serialize};

use crate::skills::SkillsConfig;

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
    /// Time constant of the per-cell skin force baselines, s: while a cell
    /// sees no surface its reading is taken as its offset and followed
    /// with this time constant (see `SkinBaseline`).
    pub skin_baseline_tau_s: f64,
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
    /// Once the search is over without the target, this many of the
    /// contacts whose evidence gave the target the most probability are
    /// revisited and verified with both hands before `not_found` (0: the
    /// paper's flow, which ends there).
    pub max_revisits: u32,
    /// A contact is revisited only if its evidence gives the target at
    /// least this probability (object and weight).
    pub min_revisit_probability: f64,
    /// Contact points within this of the other hand's box are the other
    /// hand, not an object (left out of the contacts and the map), m.
    pub other_hand_margin_m: f64,
    /// The skills' speeds, gains, tolerances and durations.
    pub skills: SkillsConfig,
}

impl Default for RuntimeConfig {
    fn default() -> Self {
        Self {
            rate_hz: 100.0,
            confidence_threshold: 0.9,
            max_repushes: 3,
            map_period_cycles: 10,
            table_contact_band_m: 0.012,
            encounter_force_n: 0.3,
            encounter_persist_s: 0.2,
            skin_baseline_tau_s: 2.0,
            same_object_radius_m: 0.07,
            max_verification_attempts: 2,
            max_revisits: 2,
            min_revisit_probability: 0.01,
            other_hand_margin_m: 0.02,
            skills: SkillsConfig::default(),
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
        if !(self.table_contact_band_m.is_finite()
            && (0.0..=0.1).contains(&self.table_contact_band_m))
        {
            return Err(format!(
                "runtime.table_contact_band_m = {}: must be in [0, 0.1]",
                self.table_contact_band_m
            ));
        }
        if !(self.encounter_force_n.is_finite()
            && self.encounter_force_n > 0.0
            && self.encounter_force_n <= 20.0)
        {
            return Err(format!(
                "runtime.encounter_force_n = {}: must be in (0, 20]",
                self.encounter_force_n
            ));
        }
        if !(self.encounter_persist_s.is_finite()
            && (0.0..=10.0).contains(&self.encounter_persist_s))
        {
            return Err(format!(
                "runtime.encounter_persist_s = {}: must be in [0, 10]",
                self.encounter_persist_s
            ));
        }
        if !(self.skin_baseline_tau_s.is_finite()
            && self.skin_baseline_tau_s > 0.0
            && self.skin_baseline_tau_s <= 3600.0)
        {
            return Err(format!(
                "runtime.skin_baseline_tau_s = {}: must be in (0, 3600]",
                self.skin_baseline_tau_s
            ));
        }
        if !(self.same_object_radius_m.is_finite()
            && (0.0..=0.5).contains(&self.same_object_radius_m))
        {
            return Err(format!(
                "runtime.same_object_radius_m = {}: must be in [0, 0.5]",
                self.same_object_radius_m
            ));
        }
        if !(1..=10).contains(&self.max_verification_attempts) {
            return Err(format!(
                "runtime.max_verification_attempts = {}: must be in 1..=10",
                self.max_verification_attempts
            ));
        }
        if self.max_revisits > 20 {
            return Err(format!(
                "runtime.max_revisits = {}: must be in 0..=20",
                self.max_revisits
            ));
        }
        if !(self.min_revisit_probability.is_finite()
            && (0.0..=1.0).contains(&self.min_revisit_probability))
        {
            return Err(format!(
                "runtime.min_revisit_probability = {}: must be in [0, 1]",
                self.min_revisit_probability
            ));
        }
        if !(self.other_hand_margin_m.is_finite()
            && (0.0..=0.1).contains(&self.other_hand_margin_m))
        {
            return Err(format!(
                "runtime.other_hand_margin_m = {}: must be in [0, 0.1]",
                self.other_hand_margin_m
            ));
        }
        self.skills.validate().map_err(|e| e.to_string())
    }
}
