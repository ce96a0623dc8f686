//! Where an object touches the palms of a squeeze, and what a hand
//! re-centring it presses on its way (see the squeeze's module,
//! [`super::VerificationSqueeze`]): the palms' pressed cells, each less its
//! free reading, weighted by force; the cells off the palm; the wrist's
//! force in the table plane.

use handsight_robot::{Hand, HandObservation, Observation, PerHand};
use nalgebra::{Point3, Vector3};

use super::SkillsConfig;

/// One re-centring of the squeeze (see the module).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Recentre {
    /// Where the object touched each palm (left, right), m across the palm
    /// from its middle along [`Recentre::across`] (force-weighted over the
    /// recording).
    pub palm_offsets_m: [f64; 2],
    /// The horizontal unit vector across the palms (world): up crossed
    /// with the left hand's closing direction.
    pub across: Vector3<f64>,
    /// How far both hands moved (world, m): the mean of the two offsets
    /// along `across`.
    pub shift_m: Vector3<f64>,
    /// The hand that touched something opening or moving across, if one
    /// did: both hands then went back in where they were and closed
    /// again unshifted, and the squeeze re-centres no more.
    pub blocked_by: Option<Hand>,
}

/// Per hand, the force-weighted sum of the palm's pressed cells' offsets
/// across the palm, and the sum of their weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct PalmOffsets(PerHand<(f64, f64)>);

impl Default for PalmOffsets {
    fn default() -> Self {
        Self(PerHand::new((0.0, 0.0), (0.0, 0.0)))
    }
}

impl PalmOffsets {
    /// Adds this frame's palm contacts: each palm cell (normal within 25
    /// degrees of the palm's) pressed past `deadband_n` more than its free
    /// reading in `cell_tare_n`, weighted by its force above that, at its
    /// offset along `across` from the hand's origin.
    pub(super) fn add(
        &mut self,
        obs: &Observation,
        across: Vector3<f64>,
        cell_tare_n: &PerHand<Vec<f64>>,
        deadband_n: f64,
    ) {
        for hand in Hand::BOTH {
            let h = &obs.hands[hand];
            let pose = h.pose.to_isometry();
            let tare = &cell_tare_n[hand];
            for (k, c) in h.skin.cells.iter().enumerate().filter(|(_, c)| c.valid) {
                let free_n = tare.get(k).copied().unwrap_or(0.0);
                let w = c.total_force_n() - free_n - deadband_n;
                if w <= 0.0 || c.normal_in_hand().z < 0.9 {
                    continue;
                }
                let p = pose * Point3::from(c.pose_in_hand.translation.vector);
                let offset = (p.coords - h.pose.position_m).dot(&across);
                let (sum, weight) = &mut self.0[hand];
                *sum += w * offset;
                *weight += w;
            }
        }
    }

    /// The re-centring these offsets call for, if any: both palms felt the
    /// object off to the same side, by half `offset_m` each at least and
    /// past it together.
    pub(super) fn shift(&self, across: Vector3<f64>, offset_m: f64) -> Option<Recentre> {
        let mean = |(sum, weight): (f64, f64)| (weight > 0.0).then(|| sum / weight);
        let left = mean(self.0.left)?;
        let right = mean(self.0.right)?;
        // Both palms' cells together: a palm that the object touches
        // beyond its outer cells feels little and counts little.
        let shift = (self.0.left.0 + self.0.right.0) / (self.0.left.1 + self.0.right.1);
        // Both palms must feel it off to the same side, each by half the
        // offset at least: a face as wide as the palm presses it where the
        // contact solver puts its corners (an 8 cm box read +1.7 cm on one
        // palm and -1.3 cm on the other).
        let agree = left * right > 0.0 && left.abs().min(right.abs()) >= offset_m / 2.0;
        (agree && shift.abs() > offset_m).then(|| Recentre {
            palm_offsets_m: [left, right],
            across,
            shift_m: across * shift,
            blocked_by: None,
        })
    }
}

/// Each skin cell's total force, N, in the layout's order.
pub(super) fn cell_forces_n(hand: &HandObservation) -> Vec<f64> {
    hand.skin.cells.iter().map(|c| c.total_force_n()).collect()
}

/// A wrist's force in the table plane (world), N.
pub(super) fn wrist_xy_n(hand: &HandObservation) -> Vector3<f64> {
    let f = hand.pose.to_isometry().rotation * hand.wrist_wrench.force;
    Vector3::new(f.x, f.y, 0.0)
}

/// Whether a hand's cells off the palm (its edges and back) press
/// something: together past `approach_touch_force_n`, each counted past
/// the skin deadband. An edge pressing a neighbour spreads over several
/// cells: a heavy sugar box shoved at 2.7 N had no cell reach 1 N.
pub(super) fn off_palm_touch(hand: &HandObservation, skills: &SkillsConfig) -> bool {
    let off_palm_n: f64 = hand
        .skin
        .cells
        .iter()
        .filter(|c| c.valid && c.normal_in_hand().z < 0.9)
        .map(|c| (c.total_force_n() - skills.skin_deadband_n).max(0.0))
        .sum();
    off_palm_n >= skills.approach_touch_force_n
}
