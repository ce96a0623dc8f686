//! The skills' own force guards, set below the mission's safety limits:
//! a skill that feels one crossed ends its motion (a push stops pushing, an
//! approach stops moving) so that the safety layer, which aborts the whole
//! mission, stays the last resort.

use handsight_robot::HandObservation;

use super::SkillsConfig;

/// The largest total force any valid skin cell of `hand` feels, N.
pub fn max_cell_force_n(hand: &HandObservation) -> f64 {
    hand.skin
        .cells
        .iter()
        .filter(|c| c.valid)
        .map(|c| c.total_force_n())
        .fold(0.0, f64::max)
}

/// The wrist force magnitude of `hand`, N.
pub fn wrist_force_n(hand: &HandObservation) -> f64 {
    hand.wrist_wrench.force.norm()
}

/// `Some(why)` when `hand` feels more than the skills' guard forces
/// (`guard_skin_cell_force_n` on a cell, `guard_wrist_force_n` at the wrist).
pub fn guard_crossed(hand: &HandObservation, skills: &SkillsConfig) -> Option<String> {
    let cell = max_cell_force_n(hand);
    if cell > skills.guard_skin_cell_force_n {
        return Some(format!(
            "a skin cell felt {cell:.2} N > runtime.skills.guard_skin_cell_force_n = {} N",
            skills.guard_skin_cell_force_n
        ));
    }
    let wrist = wrist_force_n(hand);
    if wrist > skills.guard_wrist_force_n {
        return Some(format!(
            "the wrist felt {wrist:.2} N > runtime.skills.guard_wrist_force_n = {} N",
            skills.guard_wrist_force_n
        ));
    }
    None
}

/// Whether a hand moving through free space has touched something: a
/// skin cell feels at least `approach_touch_force_n`.
pub fn touched(hand: &HandObservation, skills: &SkillsConfig) -> bool {
    max_cell_force_n(hand) >= skills.approach_touch_force_n
}
