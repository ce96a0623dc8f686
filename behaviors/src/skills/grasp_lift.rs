//! Admittance grasp, lift and hold: both hands regulate the normal force
//! the force allocation gave them (weight-informed), then rise together by
//! the lift height and hold there.

use handsight_control::{GraspClosing, GraspClosingConfig};
use handsight_perception::{RepresentationConfig, WeightClass};
use handsight_robot::{Hand, HandCommand, Observation, PerHand, Twist, Wrench};
use nalgebra::Vector3;

use super::hand_frames::{hand_measurement, wrists_world_z_n};
use super::{SkillStatus, SkillsConfig};
use crate::mission::MissionError;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Gripping,
    Lifting,
    Holding,
    Held,
    /// Weighed out of the target's class: going back down, grip held.
    SettingDown,
    /// Set down: both hands back off along their closing directions.
    Releasing,
}

/// A weighed-out object is let go this high above where it was gripped, m
/// (a drop it does not feel, and the hands never press it into the table).
pub const SET_DOWN_HEIGHT_M: f64 = 0.005;

/// How far each hand backs off a set-down object, along its closing
/// direction, m: clear of it, so that the hands' next moves leave it where
/// it stands.
pub const RELEASE_DISTANCE_M: f64 = 0.03;

/// What a lifted target may weigh on the wrists, N: a load outside it is
/// not the target, or not it alone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadWindow {
    /// The lightest, N (`f64::NEG_INFINITY`: no lower bound).
    pub min_n: f64,
    /// The heaviest, N (`f64::INFINITY`: no upper bound).
    pub max_n: f64,
    /// Where the bounds come from, for the reason a load is refused.
    pub basis: &'static str,
}

impl LoadWindow {
    /// The window for a target of `weight` class whose catalogue mass is
    /// `mass_kg` (`None`: unknown), or `None` when nothing bounds it.
    ///
    /// - Mass known: its weight `m g`, give or take
    ///   `skills.target_load_tolerance_n + skills.target_load_tolerance_share * m g`
    ///   (the weighing's error grows with the load: a 70 g can reads
    ///   about 7 % light, a 349 g one about 5 % heavy).
    /// - Mass unknown: up to the class's heaviest mass plus
    ///   `skills.carried_load_tolerance_n`, no lower bound (heavy: none).
    pub fn for_target(
        weight: WeightClass,
        mass_kg: Option<f64>,
        gravity_m_per_s2: f64,
        skills: &SkillsConfig,
    ) -> Option<Self> {
        if let Some(kg) = mass_kg {
            let n = kg * gravity_m_per_s2;
            let tol = skills.target_load_tolerance_n + skills.target_load_tolerance_share * n;
            return Some(Self {
                min_n: n - tol,
                max_n: n + tol,
                basis: "the target's catalogue weight",
            });
        }
        weight.max_mass_kg().map(|kg| Self {
            min_n: f64::NEG_INFINITY,
            max_n: kg * gravity_m_per_s2 + skills.carried_load_tolerance_n,
            basis: "the target's weight class",
        })
    }

    /// Whether `load_n` is inside the window (as [`LoadWindow::refusal`]
    /// judges it).
    pub fn contains(&self, load_n: f64) -> bool {
        !(load_n > self.max_n || load_n < self.min_n)
    }

    /// Why `load_n` is refused, or `None` when it is inside the window.
    pub fn refusal(&self, load_n: f64) -> Option<String> {
        if load_n > self.max_n {
            Some(format!("over {}'s {:.3} N", self.basis, self.max_n))
        } else if load_n < self.min_n {
            Some(format!("under {}'s {:.3} N", self.basis, self.min_n))
        } else {
            None
        }
    }
}

/// Grasp with the allocated force, lift, hold.
///
/// Ends [`SkillStatus::Succeeded`] after `hold_s` at the lift height with
/// the object's weight on the wrists (the grip is then still held and the
/// hands still); [`SkillStatus::Failed`] when a hand's contact force stays
/// below the closing threshold for `lost_contact_s` (the object slipped or
/// was lost), the lift times out, or the wrists carry less than
/// `min_carried_load_n` more while holding than while gripping on the table
/// (the hands press something, each other or the object's rim, that did
/// not come up with them: skin contact alone cannot tell).
///
/// With [`GraspLiftHold::with_expected_load`], a load outside its window
/// after the hold (not what the target weighs) sets the object down again,
/// grip held, to `SET_DOWN_HEIGHT_M` (5 mm) over where it was gripped;
/// both hands then back off `RELEASE_DISTANCE_M` (3 cm) along their
/// closing directions, and the grasp fails
/// ([`GraspLiftHold::weighed_out_n`] says what it weighed).
///
/// The load is the change of the two wrists' summed vertical force (world
/// frame), the mean over the hold against the mean over the second half of
/// the grip's settling: each sensor's bias cancels, and its noise averages
/// down over a few hundred frames.
#[derive(Clone, Debug)]
pub struct GraspLiftHold {
    closers: PerHand<GraspClosing>,
    directions: PerHand<Vector3<f64>>,
    grip_force_n: PerHand<f64>,
    threshold_n: f64,
    skills: SkillsConfig,
    phase: Phase,
    status: SkillStatus,
    phase_s: f64,
    start_z_m: Option<f64>,
    lifted_m: f64,
    held_s: f64,
    below_s: PerHand<f64>,
    contact_force_n: PerHand<f64>,
    tare: PerHand<Wrench>,
    /// Sum and count of the wrists' summed world-z force while gripping
    /// (second half of the settling) and while holding.
    gripping_z: (f64, usize),
    holding_z: (f64, usize),
    carried_load_n: Option<f64>,
    expected_load: Option<LoadWindow>,
    free_wrists_z_n: Option<f64>,
    /// The load weighed against `expected_load`, N (after the hold).
    weighed_n: Option<f64>,
    /// Why the object is being set down (weighed out), until it is down.
    setting_down: Option<String>,
}

impl GraspLiftHold {
    /// Grip along `directions` (world, palm toward object) with
    /// `grip_force_n` per hand; `tare` is the skin tare taken with the hands
    /// free ([`crate::skills::VerificationSqueeze::tare`]).
    pub fn new(
        directions: PerHand<Vector3<f64>>,
        grip_force_n: PerHand<f64>,
        tare: PerHand<Wrench>,
        closing: &GraspClosingConfig,
        skills: &SkillsConfig,
    ) -> Result<Self, MissionError> {
        skills.validate()?;
        let mut closers = PerHand {
            left: GraspClosing::new(closing.clone(), directions.left)?,
            right: GraspClosing::new(closing.clone(), directions.right)?,
        };
        for hand in Hand::BOTH {
            closers[hand].set_normal_force_setpoint_n(grip_force_n[hand])?;
        }
        Ok(Self {
            closers,
            directions: directions.map(|_, d| d.normalize()),
            grip_force_n,
            threshold_n: closing.contact_threshold_n,
            skills: skills.clone(),
            phase: Phase::Gripping,
            status: SkillStatus::Running,
            phase_s: 0.0,
            start_z_m: None,
            lifted_m: 0.0,
            held_s: 0.0,
            below_s: PerHand::default(),
            contact_force_n: PerHand::default(),
            tare,
            gripping_z: (0.0, 0),
            holding_z: (0.0, 0),
            carried_load_n: None,
            expected_load: None,
            free_wrists_z_n: None,
            weighed_n: None,
            setting_down: None,
        })
    }

    /// This grasp, weighing what it lifted: a load outside `window` after
    /// the hold is not the target. The load weighed is the wrists'
    /// summed vertical force holding against `free_wrists_z_n` (N, the
    /// same with the hands free on their way in,
    /// [`crate::skills::VerificationSqueeze::free_wrists_z_n`]), not
    /// against the grip on the table, when it is known: a hand pressing
    /// the table or a neighbour while gripping lightens that reading (a
    /// light can alone read 2.67 N against it, 0.72 N against the free
    /// hands); else [`GraspLiftHold::carried_load_n`].
    pub fn with_expected_load(mut self, window: LoadWindow, free_wrists_z_n: Option<f64>) -> Self {
        self.expected_load = Some(window);
        self.free_wrists_z_n = free_wrists_z_n;
        self
    }

    /// One cycle: the command for both hands.
    pub fn step(
        &mut self,
        obs: &Observation,
        dt_s: f64,
        representation: &RepresentationConfig,
    ) -> Result<PerHand<HandCommand>, MissionError> {
        if matches!(self.status, SkillStatus::Failed(_)) {
            return Ok(both_still());
        }
        self.phase_s += dt_s;
        if self.phase == Phase::Releasing {
            let speed = self.skills.lift_speed_m_per_s;
            if self.phase_s * speed >= RELEASE_DISTANCE_M {
                self.status = SkillStatus::Failed(self.setting_down.take().unwrap_or_default());
                return Ok(both_still());
            }
            let away = |d: Vector3<f64>| {
                HandCommand::Twist(Twist {
                    linear: -d * speed,
                    angular: Vector3::zeros(),
                })
            };
            return Ok(PerHand::new(
                away(self.directions.left),
                away(self.directions.right),
            ));
        }
        let mean_z = 0.5 * (obs.hands.left.pose.position_m.z + obs.hands.right.pose.position_m.z);
        let start_z = *self.start_z_m.get_or_insert(mean_z);
        self.lifted_m = mean_z - start_z;
        let lift = match self.phase {
            Phase::Lifting => self.skills.lift_speed_m_per_s,
            Phase::SettingDown => -self.skills.lift_speed_m_per_s,
            _ => 0.0,
        };
        let wrists_z = wrists_world_z_n(obs);
        match self.phase {
            Phase::Gripping if self.phase_s >= 0.5 * self.skills.grip_settle_s => {
                self.gripping_z.0 += wrists_z;
                self.gripping_z.1 += 1;
            }
            Phase::Holding => {
                self.holding_z.0 += wrists_z;
                self.holding_z.1 += 1;
            }
            _ => {}
        }
        let mut out = PerHand::new(HandCommand::Hold, HandCommand::Hold);
        for hand in Hand::BOTH {
            let m = hand_measurement(
                &obs.hands[hand],
                dt_s,
                representation,
                self.skills.skin_deadband_n,
                &self.tare[hand],
            )?;
            let step = self.closers[hand].step(&m)?;
            self.contact_force_n[hand] = step.contact_force_n;
            let mut twist = step.twist;
            twist.linear += Vector3::new(0.0, 0.0, lift);
            out[hand] = HandCommand::Twist(twist);
            if step.contact_force_n < self.threshold_n && self.phase != Phase::Gripping {
                self.below_s[hand] += dt_s;
            } else {
                self.below_s[hand] = 0.0;
            }
            if self.below_s[hand] > self.skills.lost_contact_s {
                if self.setting_down.is_some() {
                    // Down on the table, or slipped out on the way: either
                    // way it is no longer held; the hands back off.
                    self.phase = Phase::Releasing;
                    self.phase_s = 0.0;
                    return Ok(both_still());
                }
                self.status = SkillStatus::Failed(format!(
                    "{} hand lost contact while {} (below {} N for {:.2} s)",
                    hand.name(),
                    if self.phase == Phase::Lifting {
                        "lifting"
                    } else {
                        "holding"
                    },
                    self.threshold_n,
                    self.below_s[hand]
                ));
                return Ok(both_still());
            }
        }
        match self.phase {
            Phase::Gripping if self.phase_s >= self.skills.grip_settle_s => {
                self.phase = Phase::Lifting;
                self.phase_s = 0.0;
            }
            Phase::Lifting if self.lifted_m >= self.skills.lift_height_m => {
                self.phase = Phase::Holding;
                self.phase_s = 0.0;
            }
            Phase::Lifting
                if self.phase_s
                    > self
                        .skills
                        .timeout_s(self.skills.lift_height_m / self.skills.lift_speed_m_per_s) =>
            {
                self.status = SkillStatus::Failed(format!(
                    "lift reached {:.3} m of {:.3} m before the timeout",
                    self.lifted_m, self.skills.lift_height_m
                ));
            }
            Phase::Holding => {
                self.held_s = self.phase_s;
                if self.phase_s >= self.skills.hold_s {
                    self.phase = Phase::Held;
                    let mean = |(sum, n): (f64, usize)| sum / n.max(1) as f64;
                    // The reading goes down (more negative z) by the weight
                    // the hands took from the table.
                    let carried = mean(self.gripping_z) - mean(self.holding_z);
                    self.carried_load_n = Some(carried);
                    let min = self.skills.min_carried_load_n;
                    let weighed = self
                        .free_wrists_z_n
                        .map_or(carried, |free| free - mean(self.holding_z));
                    self.weighed_n = Some(weighed);
                    let outside = self.expected_load.and_then(|w| w.refusal(weighed));
                    self.status = match outside {
                        _ if carried < min => SkillStatus::Failed(format!(
                            "the wrists carry {carried:.3} N more holding than gripping, below \
                             skills.min_carried_load_n = {min} N: the object did not come up"
                        )),
                        Some(why) => {
                            self.phase = Phase::SettingDown;
                            self.phase_s = 0.0;
                            self.setting_down = Some(format!(
                                "the wrists carry {weighed:.3} N more holding than free, {why}: \
                                 not the target (or not it alone); set down again"
                            ));
                            SkillStatus::Running
                        }
                        _ => SkillStatus::Succeeded,
                    };
                }
            }
            Phase::SettingDown
                if self.lifted_m <= SET_DOWN_HEIGHT_M
                    || self.phase_s
                        > self.skills.timeout_s(
                            self.skills.lift_height_m / self.skills.lift_speed_m_per_s,
                        ) =>
            {
                self.phase = Phase::Releasing;
                self.phase_s = 0.0;
            }
            _ => {}
        }
        Ok(out)
    }

    /// Where the grasp stands.
    pub fn status(&self) -> &SkillStatus {
        &self.status
    }

    /// How far the hands have risen since the grasp began, m.
    pub fn lifted_m(&self) -> f64 {
        self.lifted_m
    }

    /// How long the object has been held at the lift height, s.
    pub fn held_s(&self) -> f64 {
        self.held_s
    }

    /// The weight the wrists took up by the lift, N (after the hold).
    pub fn carried_load_n(&self) -> Option<f64> {
        self.carried_load_n
    }

    /// The load weighed after the hold, N: against the free hands when
    /// [`GraspLiftHold::with_expected_load`] gave their reading, else against
    /// the grip on the table ([`GraspLiftHold::carried_load_n`]).
    pub fn weighed_n(&self) -> Option<f64> {
        self.weighed_n
    }

    /// The load carried, N, when it was outside
    /// [`GraspLiftHold::with_expected_load`]'s window (the object was set
    /// down again).
    pub fn weighed_out_n(&self) -> Option<f64> {
        match (self.weighed_n, self.expected_load) {
            (Some(load), Some(w)) if !w.contains(load) => Some(load),
            _ => None,
        }
    }

    /// The allocated grip force per hand, N.
    pub fn grip_force_n(&self) -> PerHand<f64> {
        self.grip_force_n
    }

    /// Each hand's last measured contact force, N.
    pub fn contact_force_n(&self) -> PerHand<f64> {
        self.contact_force_n
    }
}

/// Both hands commanded to stand still (zero twist).
fn both_still() -> PerHand<HandCommand> {
    PerHand::new(
        HandCommand::Twist(Twist::zero()),
        HandCommand::Twist(Twist::zero()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_s_window_comes_from_its_mass_else_its_class() {
        let skills = SkillsConfig::default();
        // 70 g: 0.687 N +- (0.1 + 0.15 * 0.687) N.
        let can = LoadWindow::for_target(WeightClass::Light, Some(0.07), 9.81, &skills).unwrap();
        assert!((can.min_n - 0.4838).abs() < 1e-3 && (can.max_n - 0.8897).abs() < 1e-3);
        assert!(can.refusal(0.922).unwrap().starts_with("over"));
        assert!(can.refusal(0.40).unwrap().starts_with("under"));
        assert_eq!(can.refusal(0.634), None);
        assert!(can.contains(0.634) && !can.contains(0.922) && !can.contains(0.40));
        // No mass: the class's heaviest plus the tolerance, no lower bound.
        let medium = LoadWindow::for_target(WeightClass::Medium, None, 9.81, &skills).unwrap();
        assert!((medium.max_n - (0.3 * 9.81 + 0.5)).abs() < 1e-9);
        assert_eq!(medium.refusal(0.0), None);
        assert_eq!(
            LoadWindow::for_target(WeightClass::Heavy, None, 9.81, &skills),
            None
        );
    }
}
