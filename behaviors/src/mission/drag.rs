//! Drag on a sweeping hand that no cell sees: an object pushed by the
//! bare corner of the hand's back.
//!
//! The back's three rows of cells reach 1.73 cm either side of its middle
//! and its edges 4 cm: a can whose centre passes 5.1 to 7.4 cm beside the
//! hand's middle meets the corner where no cell looks (see
//! `mission::riding` for the band nearer in, which one column sees). A
//! light can slides on 0.1 to 0.25 N, far under any cell's threshold, and
//! is pushed along the lane and off the map. A hand sweeping at a steady
//! speed needs no force from its wrist: the mean wrist force against the
//! motion over half a second is then the drag of what it pushes (the
//! sensor's 0.05 N noise averages to 0.007 N), and the vertical torque
//! about the hand's middle says on which side (the drag's lever arm
//! across the motion is the torque over the drag).

use std::collections::VecDeque;

use handsight_robot::HandObservation;
use nalgebra::Vector3;

/// The watch's settings (from `RuntimeConfig`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DragSettings {
    /// The mean drag that means something is pushed, N (0: the watch is
    /// off).
    pub force_n: f64,
    /// How long the hand must sweep steadily for the mean, s.
    pub window_s: f64,
}

/// The slowest a sweep is watched at, m/s.
const MIN_SPEED_M_PER_S: f64 = 0.03;

/// How far the hand's velocity may differ across the window and still be
/// steady, m/s (1 cm/s over 0.01 s would take 0.8 N for the 0.8 kg hand).
const STEADY_M_PER_S: f64 = 0.002;

/// A watch not updated for this long has missed frames, s.
const STALE_S: f64 = 0.05;

#[derive(Clone, Copy, Debug)]
struct Sample {
    t_s: f64,
    velocity: Vector3<f64>,
    force: Vector3<f64>,
    torque_z: f64,
}

/// Something dragging on the hand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drag {
    /// The mean force against the motion, N.
    pub force_n: f64,
    /// Where across the motion it acts, m from the hand's middle, along
    /// `across` (signed).
    pub offset_m: f64,
    /// The horizontal unit vector across the motion (world z cross the
    /// motion's direction).
    pub across: Vector3<f64>,
    /// The motion's horizontal direction (unit, world).
    pub ahead: Vector3<f64>,
}

/// One hand's drag watch.
#[derive(Clone, Debug, Default)]
pub struct DragWatch {
    samples: VecDeque<Sample>,
    last_s: f64,
}

impl DragWatch {
    /// Takes in a frame at `now_s` with the hand's wrist force and torque
    /// in the world frame (bias taken out); returns the drag once the hand
    /// has swept level at a steady speed for `settings.window_s` with a
    /// mean force against its motion of at least `settings.force_n`.
    pub fn update(
        &mut self,
        hand: &HandObservation,
        force_world_n: Vector3<f64>,
        torque_world_nm: Vector3<f64>,
        now_s: f64,
        settings: &DragSettings,
    ) -> Option<Drag> {
        let stale = now_s - self.last_s > STALE_S;
        self.last_s = now_s;
        let v = hand.twist.linear;
        let level = Vector3::new(v.x, v.y, 0.0);
        if stale
            || settings.force_n <= 0.0
            || level.norm() < MIN_SPEED_M_PER_S
            || v.z.abs() > STEADY_M_PER_S
        {
            self.reset();
            return None;
        }
        self.samples.push_back(Sample {
            t_s: now_s,
            velocity: v,
            force: force_world_n,
            torque_z: torque_world_nm.z,
        });
        // The window holds the last `window_s` in which the velocity stayed
        // within `STEADY_M_PER_S` of the current one.
        while self.samples.front().is_some_and(|s| {
            now_s - s.t_s > settings.window_s + 1e-6 || (s.velocity - v).norm() > STEADY_M_PER_S
        }) {
            self.samples.pop_front();
        }
        let first = self.samples.front()?;
        if now_s - first.t_s < settings.window_s - 1e-6
            || self
                .samples
                .iter()
                .any(|s| (s.velocity - v).norm() > STEADY_M_PER_S)
        {
            return None;
        }
        let ahead = level.normalize();
        let n = self.samples.len() as f64;
        let force_n = self
            .samples
            .iter()
            .map(|s| -s.force.dot(&ahead))
            .sum::<f64>()
            / n;
        if force_n < settings.force_n {
            return None;
        }
        let torque_z = self.samples.iter().map(|s| s.torque_z).sum::<f64>() / n;
        let across = Vector3::z().cross(&ahead);
        self.reset();
        Some(Drag {
            force_n,
            offset_m: torque_z / force_n,
            across,
            ahead,
        })
    }

    /// Forgets the window.
    pub fn reset(&mut self) {
        self.samples.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use handsight_robot::{EePose, Twist};
    use nalgebra::UnitQuaternion;

    const SETTINGS: DragSettings = DragSettings {
        force_n: 0.06,
        window_s: 0.5,
    };

    fn hand(v: Vector3<f64>) -> HandObservation {
        HandObservation {
            pose: EePose::new(Vector3::new(0.3, 0.1, 0.085), UnitQuaternion::identity()),
            twist: Twist::new(v, Vector3::zeros()),
            wrist_wrench: Default::default(),
            skin: Default::default(),
        }
    }

    /// Sweeps -x at 5 cm/s for 1 s at 100 Hz with a drag of `drag_n`
    /// acting `offset_m` to the hand's +y (the can at the corner there),
    /// with the sensor's noise; returns the first drag reported.
    fn sweep(drag_n: f64, offset_m: f64, velocity: impl Fn(f64) -> Vector3<f64>) -> Option<Drag> {
        let mut watch = DragWatch::default();
        let mut seed = 7u64;
        let mut noise = move |s: f64| {
            // A small LCG: uniform noise of standard deviation `s`.
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * s * 12f64.sqrt()
        };
        (0..100).find_map(|i| {
            let t = i as f64 * 0.01;
            // The drag pushes the hand +x (against its motion) at +y:
            // torque z = r x F = (0, offset, 0) x (drag, 0, 0) = -offset * drag.
            let force = Vector3::new(drag_n + noise(0.05), noise(0.05), noise(0.05));
            let torque = Vector3::new(0.0, 0.0, -offset_m * drag_n + noise(0.003));
            watch.update(&hand(velocity(t)), force, torque, t, &SETTINGS)
        })
    }

    #[test]
    fn a_steady_drag_at_a_corner_is_found_with_its_side() {
        let d = sweep(0.1, 0.05, |_| Vector3::new(-0.05, 0.0, 0.0)).expect("found");
        assert!((d.force_n - 0.1).abs() < 0.01, "{d:?}");
        // Across = z cross (-x) = -y: the can's +y offset reads negative.
        assert!((d.across - -Vector3::y()).norm() < 1e-9, "{d:?}");
        assert!((d.offset_m + 0.05).abs() < 0.01, "{d:?}");
    }

    #[test]
    fn a_free_sweep_or_an_unsteady_one_reports_nothing() {
        // Noise alone.
        assert_eq!(sweep(0.0, 0.0, |_| Vector3::new(-0.05, 0.0, 0.0)), None);
        // A lane's turn: the velocity swings, the force it takes is not drag.
        let turning = |t: f64| Vector3::new(-0.05 * (3.0 * t).cos(), -0.05 * (3.0 * t).sin(), 0.0);
        assert_eq!(sweep(0.5, 0.05, turning), None);
        // Too slow, or rising over something.
        assert_eq!(sweep(0.5, 0.05, |_| Vector3::new(-0.02, 0.0, 0.0)), None);
        assert_eq!(sweep(0.5, 0.05, |_| Vector3::new(-0.05, 0.0, 0.01)), None);
    }
}
