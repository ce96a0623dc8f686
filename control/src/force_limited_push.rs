//! The force-limited push: follow the push direction at the push speed,
//! compliant on every axis, never exceeding a normal-force limit.

use handsight_robot::{Twist, Wrench};
use nalgebra::{Unit, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::admittance::task_frame_along;
use crate::{Admittance, AdmittanceConfig, AdmittanceInput, ControlError, VelocityCap};

/// Parameters of the push (paper 003: about 5 cm along the contact normal
/// in about 2 s).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PushConfig {
    /// The admittance, in a task frame whose x axis is the push direction.
    /// Along x the stiffness should be 0: the push is a velocity reference,
    /// and a blocked hand settles at the force `D_x * push_speed`.
    pub admittance: AdmittanceConfig,
    /// Push speed, m/s: 5 cm in 2 s (paper 003).
    pub push_speed_m_per_s: f64,
    /// Push length, m (paper 003).
    pub push_distance_m: f64,
    /// The normal force never exceeded, N (not in the papers).
    pub force_limit_n: f64,
    /// The stiffest contact the limit is guaranteed against, N/m (not in
    /// the papers).
    pub max_contact_stiffness_n_per_m: f64,
}

impl Default for PushConfig {
    fn default() -> Self {
        Self {
            admittance: AdmittanceConfig::contact(),
            push_speed_m_per_s: 0.025,
            push_distance_m: 0.05,
            force_limit_n: 5.0,
            max_contact_stiffness_n_per_m: 2000.0,
        }
    }
}

impl PushConfig {
    /// Checks every field; `prefix` names the config section.
    pub fn validate(&self, prefix: &str) -> Result<(), ControlError> {
        self.admittance.validate(&format!("{prefix}.admittance"))?;
        for (name, value) in [
            ("push_speed_m_per_s", self.push_speed_m_per_s),
            ("push_distance_m", self.push_distance_m),
            ("force_limit_n", self.force_limit_n),
            (
                "max_contact_stiffness_n_per_m",
                self.max_contact_stiffness_n_per_m,
            ),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ControlError::invalid(
                    format!("{prefix}.{name}"),
                    value,
                    "finite and > 0",
                ));
            }
        }
        if self.push_speed_m_per_s > self.admittance.max_linear_speed_m_per_s {
            return Err(ControlError::invalid(
                format!("{prefix}.push_speed_m_per_s"),
                self.push_speed_m_per_s,
                format!(
                    "<= admittance.max_linear_speed_m_per_s ({})",
                    self.admittance.max_linear_speed_m_per_s
                ),
            ));
        }
        let blocked_force_n = self.admittance.axis_coefficients()[0].1 * self.push_speed_m_per_s;
        if blocked_force_n >= self.force_limit_n {
            return Err(ControlError::invalid(
                format!("{prefix}.force_limit_n"),
                self.force_limit_n,
                format!("> the blocked push force D_x * push_speed = {blocked_force_n} N"),
            ));
        }
        Ok(())
    }
}

/// Measurements for one step of a hand skill.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandMeasurement {
    /// Time since the previous step, s.
    pub dt_s: f64,
    /// Wrist F/T reading, sensor frame.
    pub wrist_wrench: Option<Wrench>,
    /// Skin force virtual wrench, hand frame.
    pub skin_wrench: Option<Wrench>,
    /// Orientation of the hand in the world.
    pub world_from_hand: UnitQuaternion<f64>,
}

/// What one push step commands and sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PushStep {
    /// Commanded EE twist, world frame.
    pub twist: Twist,
    /// Contact force against the push direction, N (unfiltered).
    pub contact_force_n: f64,
    /// Distance commanded along the push direction so far, m.
    pub travelled_m: f64,
    /// True once the push distance is covered (the hand then comes to rest).
    pub done: bool,
}

/// A push along a fixed direction.
#[derive(Clone, Debug)]
pub struct ForceLimitedPush {
    config: PushConfig,
    direction: Unit<Vector3<f64>>,
    admittance: Admittance,
    travelled_m: f64,
    done: bool,
}

impl ForceLimitedPush {
    /// A push along `direction` (world frame, any nonzero length).
    pub fn new(config: PushConfig, direction: Vector3<f64>) -> Result<Self, ControlError> {
        config.validate("push")?;
        let direction = Unit::try_new(direction, 1e-9)
            .filter(|_| direction.iter().all(|c| c.is_finite()))
            .ok_or_else(|| {
                ControlError::invalid(
                    "push direction",
                    format!("{:?}", direction.as_slice()),
                    "a finite nonzero vector",
                )
            })?;
        let mut admittance = Admittance::new(config.admittance.clone())?;
        admittance.set_task_frame(task_frame_along(&direction));
        Ok(Self {
            config,
            direction,
            admittance,
            travelled_m: 0.0,
            done: false,
        })
    }

    /// The admittance underneath (state, wrench).
    pub fn admittance(&self) -> &Admittance {
        &self.admittance
    }

    fn reference(&self) -> Twist {
        if self.done {
            Twist::zero()
        } else {
            Twist::new(
                self.direction.into_inner() * self.config.push_speed_m_per_s,
                Vector3::zeros(),
            )
        }
    }

    /// One control step.
    pub fn step(&mut self, measurement: &HandMeasurement) -> Result<PushStep, ControlError> {
        let mut input = AdmittanceInput {
            dt_s: measurement.dt_s,
            wrist_wrench: measurement.wrist_wrench,
            skin_wrench: measurement.skin_wrench,
            world_from_hand: measurement.world_from_hand,
            reference_twist: self.reference(),
            reference_wrench: Wrench::zero(),
            velocity_cap: None,
        };
        let contact_force_n = -self.admittance.measure(&input)?.force.dot(&self.direction);
        input.velocity_cap = Some(VelocityCap::force_guard(
            self.direction,
            contact_force_n,
            self.config.force_limit_n,
            self.config.max_contact_stiffness_n_per_m,
            measurement.dt_s,
        ));
        let twist = self.admittance.step(&input)?;
        self.travelled_m += twist.linear.dot(&self.direction) * measurement.dt_s;
        if !self.done && self.travelled_m >= self.config.push_distance_m {
            self.done = true;
            let stop = self.reference();
            self.admittance
                .rebase_reference_twist(input.reference_twist, stop);
        }
        Ok(PushStep {
            twist,
            contact_force_n,
            travelled_m: self.travelled_m,
            done: self.done,
        })
    }
}
