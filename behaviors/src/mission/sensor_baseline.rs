//! Sensor baselines: the per-cell skin force offsets and the wrist F/T
//! bias, estimated while nothing can be touching the hand and subtracted
//! from every reading.
//!
//! - **Skin.** A skin's force channels carry per-cell offsets and drift (a
//!   few hundredths of a newton per sub-electrode, more after minutes), so
//!   a fixed 0.1 N contact threshold on raw readings starts to fire on
//!   nothing. A cell whose proximity sees no surface nearer than
//!   `free_distance_m` cannot be touched (a contact's force spreads over
//!   millimetres, not centimetres), so its reading is its offset: the
//!   baseline follows it there and is subtracted from every reading.
//! - **Wrist.** A wrist F/T sensor carries a bias of its own (the
//!   simulated one 0.3 N per axis, drawn per run: as large as the sliding
//!   force of a light can). Real F/T sensors are zeroed the same way,
//!   with the hand in free space. While none of a hand's cells sees a
//!   surface nearer than `free_distance_m`, its wrist reads only its tool's
//!   weight (`tool_gravity`, in the sensor's current orientation), its
//!   motion and the bias, so the bias follows `reading - weight` there.
//!   The corrected reading is `reading - bias`: it still carries the
//!   modelled weight, so that every consumer of the wrist wrench keeps the
//!   meaning it had. A free reading more than `outlier_n` off the
//!   corrected weight is not taken (an obstacle the skin does not see, a
//!   hard acceleration). But free readings that stay off it, steady
//!   within a quarter of `outlier_n`, for `relock_s` while the hand moves
//!   `relock_travel_m` are the bias itself: it crept while an edge no cell
//!   covers pushed the hand (seen: 2.7 N, after which the wrist read a
//!   steady 3.7 N against every sweep for the rest of the run). The bias
//!   is re-seated at their mean. A hand pressed on something does not
//!   move on steadily, and one dragging it feels the drag change as it
//!   turns and stops.
//!
//! Each estimate is the running mean of its first free readings until it
//! has `tau_s` worth of them, then a first-order filter with time
//! constant `tau_s`.

use handsight_control::ToolGravity;
use handsight_robot::{
    Hand, HandObservation, Observation, PerHand, SkinCellReading, Wrench, CELLS_PER_HAND,
};

use super::RuntimeConfig;

/// How the wrist is tared.
#[derive(Clone, Debug, PartialEq)]
pub struct WristTare {
    /// A free reading this far from the corrected weight is skipped, N.
    pub outlier_n: f64,
    /// Skipped free readings steady for this long (s) while the hand
    /// moves `relock_travel_m` (m) re-seat the bias.
    pub relock_s: f64,
    /// See `relock_s`, m.
    pub relock_travel_m: f64,
    /// The hand below the sensor: the weight a free wrist reads.
    pub tool_gravity: ToolGravity,
}

/// What the baselines follow and when.
#[derive(Clone, Debug, PartialEq)]
pub struct BaselineSettings {
    /// Time constant of every baseline, s.
    pub tau_s: f64,
    /// A cell whose proximity sees no surface nearer than this is free, m
    /// (`f64::INFINITY`: only a cell that sees nothing in range).
    pub free_distance_m: f64,
    /// The wrist tare, or `None` to pass the wrist through as read.
    pub wrist_tare: Option<WristTare>,
}

impl BaselineSettings {
    /// The mission runtime's default settings with time constant `tau_s`.
    pub fn defaults_with_tau(tau_s: f64) -> Self {
        Self {
            tau_s,
            ..Self::from_runtime(&RuntimeConfig::default())
        }
    }

    /// The settings the mission runtime `runtime` uses.
    pub fn from_runtime(runtime: &RuntimeConfig) -> Self {
        Self {
            tau_s: runtime.skin_baseline_tau_s,
            free_distance_m: runtime.skin_free_distance_m,
            wrist_tare: runtime.wrist_tare.then(|| WristTare {
                outlier_n: runtime.wrist_tare_outlier_n,
                relock_s: runtime.wrist_tare_relock_s,
                relock_travel_m: runtime.wrist_tare_relock_travel_m,
                tool_gravity: runtime.tool_gravity.clone(),
            }),
        }
    }
}

/// One running estimate: the mean of its first readings, then a
/// first-order filter.
#[derive(Clone, Copy, Debug, Default)]
struct Follower {
    readings: u32,
}

impl Follower {
    /// The weight of the next reading.
    fn gain(&mut self, alpha: f64) -> f64 {
        self.readings = self.readings.saturating_add(1);
        (1.0 / f64::from(self.readings)).max(alpha)
    }

    fn started(&self) -> bool {
        self.readings > 0
    }
}

/// Free wrist readings the outlier bound skipped, while they stay steady:
/// their mean, how long (s) and where the hand was at the first.
#[derive(Clone, Copy, Debug)]
struct Lockout {
    mean: Wrench,
    readings: Follower,
    free_s: f64,
    from_m: nalgebra::Vector3<f64>,
}

/// The baselines of both hands: skin cells and wrist.
#[derive(Clone, Debug)]
pub struct SensorBaseline {
    settings: BaselineSettings,
    cell_forces_n: PerHand<Vec<[f64; 3]>>,
    cells: PerHand<Vec<Follower>>,
    wrist_bias: PerHand<Wrench>,
    wrist: PerHand<Follower>,
    lockout: PerHand<Option<Lockout>>,
}

impl SensorBaseline {
    /// Zero baselines that will follow as `settings` says.
    pub fn new(settings: BaselineSettings) -> Self {
        let zeros = || vec![[0.0; 3]; CELLS_PER_HAND];
        let none = || vec![Follower::default(); CELLS_PER_HAND];
        Self {
            settings,
            cell_forces_n: PerHand::new(zeros(), zeros()),
            cells: PerHand::new(none(), none()),
            wrist_bias: PerHand::new(Wrench::zero(), Wrench::zero()),
            wrist: PerHand::new(Follower::default(), Follower::default()),
            lockout: PerHand::new(None, None),
        }
    }

    /// The mission runtime's baselines.
    pub fn from_runtime(runtime: &RuntimeConfig) -> Self {
        Self::new(BaselineSettings::from_runtime(runtime))
    }

    /// The wrist bias estimated for `hand` so far (sensor frame).
    pub fn wrist_bias(&self, hand: Hand) -> Wrench {
        self.wrist_bias[hand]
    }

    /// Updates the baselines from `obs` and writes the corrected readings
    /// into `out`.
    pub fn correct(&mut self, obs: &Observation, dt_s: f64, out: &mut Observation) {
        out.clone_from(obs);
        let alpha = (dt_s / self.settings.tau_s).clamp(0.0, 1.0);
        let free_distance_m = self.settings.free_distance_m;
        for hand in Hand::BOTH {
            let hand_is_free = out.hands[hand]
                .skin
                .cells
                .iter()
                .all(|c| !c.valid || is_free(c, free_distance_m));
            self.correct_wrist(hand, &mut out.hands[hand], hand_is_free, alpha, dt_s);
            for (k, cell) in out.hands[hand].skin.cells.iter_mut().enumerate() {
                if k >= CELLS_PER_HAND || !cell.valid {
                    continue;
                }
                let base = &mut self.cell_forces_n[hand][k];
                if is_free(cell, free_distance_m) {
                    let gain = self.cells[hand][k].gain(alpha);
                    for (b, f) in base.iter_mut().zip(cell.forces_n) {
                        *b += gain * (f - *b);
                    }
                }
                for (f, b) in cell.forces_n.iter_mut().zip(*base) {
                    *f -= b;
                }
            }
        }
    }

    fn correct_wrist(
        &mut self,
        hand: Hand,
        obs: &mut HandObservation,
        free: bool,
        alpha: f64,
        dt_s: f64,
    ) {
        let Some(tare) = &self.settings.wrist_tare else {
            return;
        };
        if !obs.wrist_wrench.is_finite() {
            return;
        }
        let weight = tare.tool_gravity.wrench_in_sensor(&obs.pose.orientation);
        let offset = obs.wrist_wrench - weight;
        let bias = &mut self.wrist_bias[hand];
        let follower = &mut self.wrist[hand];
        let plausible = !follower.started() || (offset.force - bias.force).norm() <= tare.outlier_n;
        let lockout = &mut self.lockout[hand];
        if free && plausible {
            let gain = follower.gain(alpha);
            *bias += (offset - *bias) * gain;
            *lockout = None;
        } else if free {
            let here = obs.pose.position_m;
            let steady = lockout
                .is_some_and(|l| (offset.force - l.mean.force).norm() <= tare.outlier_n / 4.0);
            let l = match lockout {
                Some(l) if steady => {
                    // The plain running mean (no filter: alpha 0).
                    l.mean += (offset - l.mean) * l.readings.gain(0.0);
                    l.free_s += dt_s;
                    l
                }
                _ => {
                    let mut readings = Follower::default();
                    readings.gain(0.0);
                    lockout.insert(Lockout {
                        mean: offset,
                        readings,
                        free_s: 0.0,
                        from_m: here,
                    })
                }
            };
            if l.free_s >= tare.relock_s && (here - l.from_m).norm() >= tare.relock_travel_m {
                *bias = l.mean;
                *lockout = None;
            }
        } else {
            *lockout = None;
        }
        obs.wrist_wrench -= *bias;
    }
}

/// Whether `cell` sees no surface nearer than `free_distance_m`.
fn is_free(cell: &SkinCellReading, free_distance_m: f64) -> bool {
    cell.distance_m.is_none_or(|d| d >= free_distance_m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use handsight_robot::{EePose, SkinFrame, SkinLayout};
    use nalgebra::{UnitQuaternion, Vector3};

    fn settings() -> BaselineSettings {
        BaselineSettings {
            tau_s: 2.0,
            free_distance_m: 0.015,
            wrist_tare: Some(WristTare {
                outlier_n: 2.0,
                relock_s: 3.0,
                relock_travel_m: 0.05,
                tool_gravity: ToolGravity::default(),
            }),
        }
    }

    /// Both hands in free space, palm forward, wrist reading the tool's
    /// weight plus `bias`; every cell's sub-electrodes read `offset_n`.
    fn free_frame(bias: Wrench, offset_n: f64) -> Observation {
        let mut obs = Observation::new(0.0, PerHand::default());
        let q = UnitQuaternion::from_euler_angles(0.0, -std::f64::consts::FRAC_PI_2, 0.0);
        for hand in Hand::BOTH {
            let h = &mut obs.hands[hand];
            h.pose = EePose::new(Vector3::new(0.3, 0.0, 0.1), q);
            h.skin = SkinFrame::idle(&SkinLayout::tomm_hand());
            h.wrist_wrench = ToolGravity::default().wrench_in_sensor(&q) + bias;
            for c in h.skin.cells.iter_mut() {
                c.valid = true;
                c.distance_m = None;
                c.forces_n = [offset_n; 3];
            }
        }
        obs
    }

    #[test]
    fn a_free_hand_reads_its_weight_without_the_bias_from_the_first_frame() {
        let bias = Wrench::new(Vector3::new(0.3, -0.2, 0.1), Vector3::new(0.01, 0.0, 0.0));
        let obs = free_frame(bias, 0.05);
        let mut b = SensorBaseline::new(settings());
        let mut out = Observation::default();
        b.correct(&obs, 0.01, &mut out);
        let q = obs.hands.left.pose.orientation;
        let weight = ToolGravity::default().wrench_in_sensor(&q);
        let rest = out.hands.left.wrist_wrench - weight;
        assert!(rest.force.norm() < 1e-12 && rest.torque.norm() < 1e-12);
        assert!(out.hands.right.skin.cells[3]
            .forces_n
            .iter()
            .all(|f| f.abs() < 1e-12));
        assert!((b.wrist_bias(Hand::Left).force - bias.force).norm() < 1e-12);
    }

    #[test]
    fn the_bias_is_the_mean_of_the_first_free_readings() {
        let mut b = SensorBaseline::new(settings());
        let mut out = Observation::default();
        for x in [0.2, 0.4, 0.6] {
            let bias = Wrench::new(Vector3::new(x, 0.0, 0.0), Vector3::zeros());
            b.correct(&free_frame(bias, 0.0), 0.01, &mut out);
        }
        assert!((b.wrist_bias(Hand::Right).force.x - 0.4).abs() < 1e-12);
    }

    #[test]
    fn a_touching_hand_keeps_its_bias_and_feels_the_contact() {
        let bias = Wrench::new(Vector3::new(0.3, 0.0, 0.0), Vector3::zeros());
        let mut b = SensorBaseline::new(settings());
        let mut out = Observation::default();
        b.correct(&free_frame(bias, 0.0), 0.01, &mut out);
        // A push: one cell sees the object at 2 mm and the wrist 1.2 N more.
        let mut obs = free_frame(bias, 0.0);
        let push = Wrench::new(Vector3::new(1.2, 0.0, 0.0), Vector3::zeros());
        obs.hands.left.wrist_wrench += push;
        obs.hands.left.skin.cells[7].distance_m = Some(0.002);
        obs.hands.left.skin.cells[7].forces_n = [0.4, 0.0, 0.0];
        for _ in 0..500 {
            b.correct(&obs, 0.01, &mut out);
        }
        let q = obs.hands.left.pose.orientation;
        let felt = out.hands.left.wrist_wrench - ToolGravity::default().wrench_in_sensor(&q);
        assert!((felt.force - push.force).norm() < 1e-12, "{felt:?}");
        assert!((out.hands.left.skin.cells[7].forces_n[0] - 0.4).abs() < 1e-12);
        // The other hand stayed free: its bias is still the true one.
        assert!((b.wrist_bias(Hand::Right).force - bias.force).norm() < 1e-12);
    }

    #[test]
    fn a_surface_beyond_the_free_distance_does_not_stop_the_baselines() {
        let mut b = SensorBaseline::new(settings());
        let mut out = Observation::default();
        let mut obs = free_frame(Wrench::zero(), 0.03);
        // The fingertips see the table 2.5 cm below while sweeping.
        obs.hands.left.skin.cells[33].distance_m = Some(0.025);
        b.correct(&obs, 0.01, &mut out);
        assert!(out.hands.left.skin.cells[33].forces_n[0].abs() < 1e-12);
        // Within the free distance the cell may be touched: its baseline
        // and the wrist's bias hold.
        obs.hands.left.skin.cells[33].distance_m = Some(0.01);
        obs.hands.left.skin.cells[33].forces_n = [0.5; 3];
        obs.hands.left.wrist_wrench.force.x += 0.5;
        b.correct(&obs, 0.01, &mut out);
        assert!((out.hands.left.skin.cells[33].forces_n[0] - 0.47).abs() < 1e-12);
        assert!(b.wrist_bias(Hand::Left).force.norm() < 1e-12);
    }

    #[test]
    fn an_unfelt_push_on_a_free_hand_is_not_taken_into_the_bias() {
        let mut b = SensorBaseline::new(settings());
        let mut out = Observation::default();
        b.correct(&free_frame(Wrench::zero(), 0.0), 0.01, &mut out);
        // The hand's underside, away from its cells, rests on an object.
        let blocked = Wrench::new(Vector3::new(6.0, 0.0, 0.0), Vector3::zeros());
        for _ in 0..100 {
            b.correct(&free_frame(blocked, 0.0), 0.01, &mut out);
        }
        assert!(b.wrist_bias(Hand::Left).force.norm() < 1e-12);
    }

    /// `frames` free frames 10 ms apart with the wrist's bias `bias`, the
    /// hands moving `speed_m_per_s` along x from x = 0.3 m; the frame
    /// `jitter` is added to the bias every other frame.
    fn sweep_free(
        b: &mut SensorBaseline,
        bias: Wrench,
        jitter: Wrench,
        speed_m_per_s: f64,
        frames: usize,
    ) {
        let mut out = Observation::default();
        for k in 0..frames {
            let extra = if k % 2 == 0 { jitter } else { Wrench::zero() };
            let mut obs = free_frame(bias + extra, 0.0);
            for hand in Hand::BOTH {
                obs.hands[hand].pose.position_m.x = 0.3 + speed_m_per_s * 0.01 * k as f64;
            }
            b.correct(&obs, 0.01, &mut out);
        }
    }

    #[test]
    fn a_bias_off_by_more_than_the_outlier_bound_is_re_seated_once_it_stays_steady_on_the_move() {
        let mut b = SensorBaseline::new(settings());
        sweep_free(&mut b, Wrench::zero(), Wrench::zero(), 0.0, 1);
        // The sensor now reads 2.7 N more (the bias crept while something
        // no cell saw pushed the hand, and the push has let go).
        let stuck = Wrench::new(Vector3::new(-2.4, 1.3, 0.0), Vector3::zeros());
        // Held still for 10 s: the hand may be pressed on something.
        sweep_free(&mut b, stuck, Wrench::zero(), 0.0, 1000);
        assert!(b.wrist_bias(Hand::Left).force.norm() < 1e-12);
        // Moving 5 cm/s, unsteady (0.6 N every other frame): not the bias.
        let jitter = Wrench::new(Vector3::new(0.6, 0.0, 0.0), Vector3::zeros());
        sweep_free(&mut b, stuck, jitter, 0.05, 1000);
        assert!(b.wrist_bias(Hand::Left).force.norm() < 1e-12);
        // Steady for 2.9 s while moving 14.5 cm: not yet.
        sweep_free(&mut b, stuck, Wrench::zero(), 0.05, 290);
        assert!(b.wrist_bias(Hand::Left).force.norm() < 1e-12);
        // Steady for 3 s while moving 5 cm: re-seated at the mean.
        let mut b = SensorBaseline::new(settings());
        sweep_free(&mut b, Wrench::zero(), Wrench::zero(), 0.0, 1);
        sweep_free(&mut b, stuck, Wrench::zero(), 1.0 / 60.0, 302);
        let seated = b.wrist_bias(Hand::Left).force;
        assert!((seated - stuck.force).norm() < 1e-12, "{seated:?}");
        let mut out = Observation::default();
        b.correct(&free_frame(stuck, 0.0), 0.01, &mut out);
        let q = out.hands.left.pose.orientation;
        let rest = out.hands.left.wrist_wrench - ToolGravity::default().wrench_in_sensor(&q);
        assert!(rest.force.norm() < 1e-12, "{rest:?}");
    }

    #[test]
    fn without_a_wrist_tare_the_wrist_passes_through() {
        let mut s = settings();
        s.wrist_tare = None;
        let mut b = SensorBaseline::new(s);
        let mut out = Observation::default();
        let obs = free_frame(
            Wrench::new(Vector3::new(0.3, 0.0, 0.0), Vector3::zeros()),
            0.0,
        );
        b.correct(&obs, 0.01, &mut out);
        assert_eq!(out.hands.left.wrist_wrench, obs.hands.left.wrist_wrench);
    }
}
