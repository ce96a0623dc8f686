//! The skills' own force guards, set below the mission's safety limits:
//! a skill that feels one crossed ends its motion (a push stops pushing, an
//! approach stops moving) so that the safety layer, which aborts the whole
//! mission, stays the last resort.

use handsight_robot::HandObservation;
use nalgebra::{Unit, Vector3};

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

/// When a valid skin cell of `hand` feels more than the skills' cell guard
/// force (`guard_skin_cell_force_n`): the unit direction, world frame,
/// away from what presses the hand (minus the pressed cells' outward
/// normals weighted by their forces). A hand moving along a path that
/// presses this hard (into the other hand, or into something rising
/// under it) backs off along it instead of pressing on to the safety
/// limit.
pub fn skin_guard_away(hand: &HandObservation, skills: &SkillsConfig) -> Option<Vector3<f64>> {
    if max_cell_force_n(hand) <= skills.guard_skin_cell_force_n {
        return None;
    }
    let pressed: Vector3<f64> = hand
        .skin
        .cells
        .iter()
        .filter(|c| c.valid)
        .map(|c| hand.pose.orientation * c.normal_in_hand() * c.total_force_n().max(0.0))
        .sum();
    Unit::try_new(-pressed, 1e-9).map(Unit::into_inner)
}

/// Whether a hand moving through free space has touched something: a
/// skin cell feels at least `approach_touch_force_n`.
pub fn touched(hand: &HandObservation, skills: &SkillsConfig) -> bool {
    max_cell_force_n(hand) >= skills.approach_touch_force_n
}

#[cfg(test)]
mod tests {
    use super::*;
    use handsight_robot::{EePose, SkinLayout, SkinRegion};
    use nalgebra::UnitQuaternion;

    /// A hand turned a quarter turn about z with one cell of `region`
    /// pressed by `force_n` (spread over its three sub-electrodes).
    fn pressed(region: SkinRegion, force_n: f64) -> HandObservation {
        let layout = SkinLayout::tomm_hand();
        let pose = EePose::new(
            Vector3::new(0.3, 0.1, 0.1),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
        );
        let mut hand = HandObservation::idle(pose, &layout);
        let k = layout
            .cells
            .iter()
            .position(|c| c.region == region)
            .unwrap();
        hand.skin.cells[k].forces_n = [force_n / 3.0; 3];
        hand
    }

    #[test]
    fn a_cell_pressed_past_the_guard_backs_the_hand_off_along_minus_its_normal() {
        let skills = SkillsConfig::default();
        let hand = pressed(SkinRegion::Palm, skills.guard_skin_cell_force_n + 1.0);
        let away = skin_guard_away(&hand, &skills).expect("past the guard");
        // Palm cells face the hand frame's +z; the hand is only turned
        // about z, so away from the palm's press is world -z.
        assert!(
            (away - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-9,
            "{away}"
        );
        let tip = pressed(SkinRegion::TipEdge, skills.guard_skin_cell_force_n + 1.0);
        let away = skin_guard_away(&tip, &skills).unwrap();
        // The tip edge faces the hand's +x, world +y after the quarter turn.
        assert!(
            (away - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-9,
            "{away}"
        );
    }

    #[test]
    fn a_press_below_the_guard_or_on_an_invalid_cell_asks_for_nothing() {
        let skills = SkillsConfig::default();
        let light = pressed(SkinRegion::Palm, skills.guard_skin_cell_force_n - 0.5);
        assert_eq!(skin_guard_away(&light, &skills), None);
        let mut dead = pressed(SkinRegion::Palm, 3.0 * skills.guard_skin_cell_force_n);
        for c in &mut dead.skin.cells {
            c.valid = false;
        }
        assert_eq!(skin_guard_away(&dead, &skills), None);
    }
}
