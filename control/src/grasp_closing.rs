//! Grasp closing: approach along the closing direction until the hand's
//! contact force crosses a threshold (0.3 N, paper 003), then regulate the
//! normal force to a setpoint (from the force allocation).

use handsight_robot::{Twist, Wrench};
use nalgebra::{Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::admittance::task_frame_along;
use crate::{
    Admittance, AdmittanceConfig, AdmittanceInput, ControlError, HandMeasurement, VelocityCap,
};

/// Parameters of the closing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GraspClosingConfig {
    /// The admittance, in a task frame whose x axis is the closing
    /// direction; along x the stiffness should be 0, so that the force
    /// settles exactly at the setpoint.
    pub admittance: AdmittanceConfig,
    /// Approach speed before contact, m/s (not in the papers; slow enough
    /// that one 10 ms step against a 2000 N/m object adds 0.1 N).
    pub approach_speed_m_per_s: f64,
    /// Contact force per hand that ends the approach, N (paper 003).
    pub contact_threshold_n: f64,
    /// The normal force never exceeded, N: the gripper's 25 N (paper 004).
    pub force_limit_n: f64,
    /// The stiffest contact the limit is guaranteed against, N/m.
    pub max_contact_stiffness_n_per_m: f64,
}

impl Default for GraspClosingConfig {
    fn default() -> Self {
        Self {
            admittance: AdmittanceConfig::contact(),
            approach_speed_m_per_s: 0.005,
            contact_threshold_n: 0.3,
            force_limit_n: 25.0,
            max_contact_stiffness_n_per_m: 2000.0,
        }
    }
}

impl GraspClosingConfig {
    /// Checks every field; `prefix` names the config section.
    pub fn validate(&self, prefix: &str) -> Result<(), ControlError> {
        self.admittance.validate(&format!("{prefix}.admittance"))?;
        for (name, value) in [
            ("approach_speed_m_per_s", self.approach_speed_m_per_s),
            ("contact_threshold_n", self.contact_threshold_n),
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
        if self.contact_threshold_n >= self.force_limit_n {
            return Err(ControlError::invalid(
                format!("{prefix}.contact_threshold_n"),
                self.contact_threshold_n,
                format!("< force_limit_n ({} N)", self.force_limit_n),
            ));
        }
        if self.approach_speed_m_per_s > self.admittance.max_linear_speed_m_per_s {
            return Err(ControlError::invalid(
                format!("{prefix}.approach_speed_m_per_s"),
                self.approach_speed_m_per_s,
                format!(
                    "<= admittance.max_linear_speed_m_per_s ({})",
                    self.admittance.max_linear_speed_m_per_s
                ),
            ));
        }
        Ok(())
    }
}

/// Where the closing is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClosingPhase {
    /// Moving toward the object, no contact yet.
    Approaching,
    /// In contact: regulating the normal force to the setpoint.
    Regulating,
}

/// What one closing step commands and sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosingStep {
    /// Commanded EE twist, world frame.
    pub twist: Twist,
    /// Contact force against the closing direction, N (unfiltered).
    pub contact_force_n: f64,
    /// The phase after this step.
    pub phase: ClosingPhase,
}

/// One hand closing on an object.
#[derive(Clone, Debug)]
pub struct GraspClosing {
    config: GraspClosingConfig,
    direction: Unit<Vector3<f64>>,
    admittance: Admittance,
    phase: ClosingPhase,
    setpoint_n: f64,
}

impl GraspClosing {
    /// Closing along `direction` (world frame, toward the object). The
    /// force setpoint starts at the contact threshold.
    pub fn new(config: GraspClosingConfig, direction: Vector3<f64>) -> Result<Self, ControlError> {
        config.validate("grasp_closing")?;
        let direction = Unit::try_new(direction, 1e-9)
            .filter(|_| direction.iter().all(|c| c.is_finite()))
            .ok_or_else(|| {
                ControlError::invalid(
                    "grasp_closing direction",
                    format!("{:?}", direction.as_slice()),
                    "a finite nonzero vector",
                )
            })?;
        let mut admittance = Admittance::new(config.admittance.clone())?;
        admittance.set_task_frame(task_frame_along(&direction));
        Ok(Self {
            setpoint_n: config.contact_threshold_n,
            config,
            direction,
            admittance,
            phase: ClosingPhase::Approaching,
        })
    }

    /// The phase now.
    pub fn phase(&self) -> ClosingPhase {
        self.phase
    }

    /// The admittance underneath (state, wrench).
    pub fn admittance(&self) -> &Admittance {
        &self.admittance
    }

    /// Sets the normal-force setpoint, N (e.g. a hand's
    /// [`crate::HandForce::normal_force_n`]); it must lie in
    /// `(0, force_limit_n)`. The change reaches the output through the
    /// admittance, so the command does not jump.
    pub fn set_normal_force_setpoint_n(&mut self, setpoint_n: f64) -> Result<(), ControlError> {
        if !(setpoint_n.is_finite() && setpoint_n > 0.0 && setpoint_n < self.config.force_limit_n) {
            return Err(ControlError::invalid(
                "grasp_closing normal_force_setpoint_n",
                setpoint_n,
                format!("in (0, force_limit_n = {} N)", self.config.force_limit_n),
            ));
        }
        self.setpoint_n = setpoint_n;
        Ok(())
    }

    fn references(&self) -> (Twist, Wrench) {
        match self.phase {
            ClosingPhase::Approaching => (
                Twist::new(
                    self.direction.into_inner() * self.config.approach_speed_m_per_s,
                    Vector3::zeros(),
                ),
                Wrench::zero(),
            ),
            // w_ref = -F_set n: at rest, the contact pushes back with F_set.
            ClosingPhase::Regulating => (
                Twist::zero(),
                Wrench::new(
                    -self.direction.into_inner() * self.setpoint_n,
                    Vector3::zeros(),
                ),
            ),
        }
    }

    /// One control step.
    pub fn step(&mut self, measurement: &HandMeasurement) -> Result<ClosingStep, ControlError> {
        let (reference_twist, reference_wrench) = self.references();
        let mut input = AdmittanceInput {
            dt_s: measurement.dt_s,
            wrist_wrench: measurement.wrist_wrench,
            skin_wrench: measurement.skin_wrench,
            world_from_hand: measurement.world_from_hand,
            reference_twist,
            reference_wrench,
            velocity_cap: None,
        };
        let contact_force_n = -self.admittance.measure(&input)?.force.dot(&self.direction);
        if self.phase == ClosingPhase::Approaching
            && contact_force_n >= self.config.contact_threshold_n
        {
            // Stop approaching: move the reference, not the command.
            self.phase = ClosingPhase::Regulating;
            let (stop, force) = self.references();
            self.admittance
                .rebase_reference_twist(reference_twist, stop);
            input.reference_twist = stop;
            input.reference_wrench = force;
        }
        // Never into the object faster than the approach speed (a lost
        // contact under force regulation would otherwise come back at
        // F_set / D), nor past the force limit.
        let mut cap = VelocityCap::force_guard(
            self.direction,
            contact_force_n,
            self.config.force_limit_n,
            self.config.max_contact_stiffness_n_per_m,
            measurement.dt_s,
        );
        cap.max_speed_m_per_s = cap
            .max_speed_m_per_s
            .min(self.config.approach_speed_m_per_s);
        input.velocity_cap = Some(cap);
        let twist = self.admittance.step(&input)?;
        Ok(ClosingStep {
            twist,
            contact_force_n,
            phase: self.phase,
        })
    }
}
