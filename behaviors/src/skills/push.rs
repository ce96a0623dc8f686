//! Push: one hand pushes about 5 cm into an object along the contact
//! normal (paper 003, III-B b) with the force-limited push controller,
//! recording every frame for classification, then backs off a little.

use handsight_control::{ForceLimitedPush, PushConfig};
use handsight_perception::RepresentationConfig;
use handsight_robot::{Hand, HandCommand, Observation, PerHand, Twist, Wrench};
use nalgebra::{Isometry3, Translation3, Unit, Vector3};

use super::force_guard::guard_crossed;
use super::hand_frames::{hand_measurement, skin_tare};
use super::pose_tracking::{distance_m, track_pose};
use super::{SkillStatus, SkillsConfig, Trajectory};
use crate::mission::MissionError;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Pushing,
    Retracting,
    Finished,
}

/// One push of one hand. Drive it with [`PushSkill::step`] once per cycle
/// and send the returned command to that hand; the other hand is not
/// touched. The frames recorded while pushing are in
/// [`PushSkill::trajectory`].
///
/// The skin is tared at the first step (the hand is expected to be near
/// the object, not pressing it). Ends [`SkillStatus::Succeeded`] once the
/// push distance is covered, or the object held the hand back for
/// `push_time_factor` times the push's duration, or a cell or the wrist
/// felt more than the skills' guard force ([`PushSkill::blocked`],
/// [`PushSkill::guard`]),
/// and the hand has backed off `push_retract_m`; [`SkillStatus::Failed`]
/// when the back-off takes longer than the timeout (the hand then holds
/// still).
#[derive(Clone, Debug)]
pub struct PushSkill {
    hand: Hand,
    direction: Unit<Vector3<f64>>,
    controller: ForceLimitedPush,
    skills: SkillsConfig,
    trajectory: Trajectory,
    phase: Phase,
    status: SkillStatus,
    elapsed_s: f64,
    timeout_s: f64,
    start_m: Option<Vector3<f64>>,
    tare: Option<Wrench>,
    push_s: f64,
    max_push_s: f64,
    blocked: bool,
    retract_to: Option<Isometry3<f64>>,
    peak_contact_force_n: f64,
    guard: Option<String>,
}

impl PushSkill {
    /// A push of `hand` along `direction` (world frame, into the object;
    /// the vertical part is kept as given).
    pub fn new(
        hand: Hand,
        direction: Vector3<f64>,
        push: &PushConfig,
        skills: &SkillsConfig,
    ) -> Result<Self, MissionError> {
        skills.validate()?;
        let controller = ForceLimitedPush::new(push.clone(), direction)?;
        let direction = Unit::new_normalize(direction);
        let nominal_s = (push.push_distance_m + skills.push_retract_m) / push.push_speed_m_per_s;
        Ok(Self {
            hand,
            direction,
            controller,
            skills: skills.clone(),
            trajectory: Trajectory::new(PerHand::from_fn(|h| h == hand)),
            phase: Phase::Pushing,
            status: SkillStatus::Running,
            elapsed_s: 0.0,
            timeout_s: skills.timeout_s(nominal_s),
            start_m: None,
            tare: None,
            push_s: 0.0,
            max_push_s: skills.push_time_factor * push.push_distance_m / push.push_speed_m_per_s,
            blocked: false,
            retract_to: None,
            peak_contact_force_n: 0.0,
            guard: None,
        })
    }

    /// One cycle: returns the command for [`PushSkill::hand`].
    pub fn step(
        &mut self,
        obs: &Observation,
        dt_s: f64,
        representation: &RepresentationConfig,
    ) -> Result<HandCommand, MissionError> {
        let h = &obs.hands[self.hand];
        self.start_m.get_or_insert(h.pose.position_m);
        if self.tare.is_none() {
            self.tare = Some(skin_tare(h, representation, self.skills.skin_deadband_n)?);
        }
        let tare = self.tare.unwrap_or_else(Wrench::zero);
        if self.phase == Phase::Finished {
            return Ok(HandCommand::Twist(Twist::zero()));
        }
        self.elapsed_s += dt_s;
        if self.elapsed_s > self.timeout_s {
            self.phase = Phase::Finished;
            self.status = SkillStatus::Failed(format!(
                "push not finished after {:.1} s (timeout)",
                self.timeout_s
            ));
            return Ok(HandCommand::Twist(Twist::zero()));
        }
        match self.phase {
            Phase::Pushing => {
                self.trajectory.record(obs, representation)?;
                let m =
                    hand_measurement(h, dt_s, representation, self.skills.skin_deadband_n, &tare)?;
                let step = self.controller.step(&m)?;
                self.peak_contact_force_n = self.peak_contact_force_n.max(step.contact_force_n);
                self.push_s += dt_s;
                // A push the object stops (too heavy for the blocked-push
                // force) still gives a trajectory: end it after its time.
                // A push whose hand presses a cell or its wrist past the
                // skills' guard (the object wedged against another, or
                // pressed from the side the force limit does not see) ends
                // there too, well before the safety limit.
                if self.guard.is_none() {
                    self.guard = guard_crossed(h, &self.skills);
                }
                self.blocked =
                    !step.done && (self.push_s >= self.max_push_s || self.guard.is_some());
                if step.done || self.blocked {
                    self.phase = Phase::Retracting;
                    let back = h.pose.position_m
                        - self.direction.into_inner() * self.skills.push_retract_m;
                    self.retract_to = Some(Isometry3::from_parts(
                        Translation3::from(back),
                        h.pose.orientation,
                    ));
                }
                Ok(HandCommand::Twist(step.twist))
            }
            Phase::Retracting => {
                let target = self.retract_to.unwrap_or_else(|| h.pose.to_isometry());
                if distance_m(&h.pose, &target) < self.skills.waypoint_tolerance_m * 0.5 {
                    self.phase = Phase::Finished;
                    self.status = SkillStatus::Succeeded;
                    return Ok(HandCommand::Twist(Twist::zero()));
                }
                Ok(HandCommand::Twist(track_pose(
                    &h.pose,
                    &target,
                    self.skills.position_gain_per_s,
                    self.skills.rotation_gain_per_s,
                    self.skills.transit_speed_m_per_s,
                )))
            }
            Phase::Finished => Ok(HandCommand::Twist(Twist::zero())),
        }
    }

    /// Where the push stands.
    pub fn status(&self) -> &SkillStatus {
        &self.status
    }

    /// The pushing hand.
    pub fn hand(&self) -> Hand {
        self.hand
    }

    /// The push direction (world, unit).
    pub fn direction(&self) -> Unit<Vector3<f64>> {
        self.direction
    }

    /// Hand position at the first step, m (world).
    pub fn start_m(&self) -> Option<Vector3<f64>> {
        self.start_m
    }

    /// The frames recorded while pushing (one hand active).
    pub fn trajectory(&self) -> &Trajectory {
        &self.trajectory
    }

    /// Whether the push ended held back by the object, short of its distance.
    pub fn blocked(&self) -> bool {
        self.blocked
    }

    /// Why the push was cut short by the skills' force guard, if it was.
    pub fn guard(&self) -> Option<&str> {
        self.guard.as_deref()
    }

    /// Largest contact force against the push direction so far, N.
    pub fn peak_contact_force_n(&self) -> f64 {
        self.peak_contact_force_n
    }
}
