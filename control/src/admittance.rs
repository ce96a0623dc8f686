//! The 6-D admittance law `M a + D v + K (x - x_ref) = w_ext - w_ref`,
//! stepped with the trapezoidal rule and turned into a clamped EE twist.
//!
//! The state is the deviation `e = x - x_ref` and its rate, per axis of the
//! task frame. The commanded twist is `v_ref + de/dt`. Each step:
//!
//! 1. the measured wrench (wrist F/T with the tool's weight removed, the
//!    skin's virtual wrench, or a blend), rotated into the world, low-pass
//!    filtered;
//! 2. `u = w_ext - w_ref` in the task frame, zero on unselected axes;
//! 3. per axis, the trapezoidal (Tustin) step of `M e'' + D e' + K e = u`:
//!    A-stable, so stable for every positive `M, D` and `K >= 0` and every
//!    `dt`, second-order accurate and without numerical damping;
//! 4. the twist is clamped to the speed limits, then its change to the
//!    acceleration limits, then to an optional directional cap, and the
//!    state is set back to what was commanded (no wind-up).
//!
//! Because the output's change per step is bounded by the acceleration
//! limit whatever happens to the parameters, a parameter change never makes
//! the output jump; only the directional cap may brake harder (it guards a
//! force limit, so safety wins over smoothness).

use handsight_robot::{Twist, Wrench};
use nalgebra::{Rotation3, Unit, UnitQuaternion, Vector3, Vector6};

use crate::{AdmittanceConfig, ControlError, WrenchFilter, WrenchSource};

/// An upper bound on the commanded linear velocity along one direction
/// (negative to force a retreat).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityCap {
    /// Direction, world frame.
    pub direction: Unit<Vector3<f64>>,
    /// Largest allowed `v . direction`, m/s.
    pub max_speed_m_per_s: f64,
}

impl VelocityCap {
    /// The cap that keeps a contact force along `-direction` at or below
    /// `limit_n` against any contact no stiffer than
    /// `max_contact_stiffness_n_per_m`, given the force `force_n` measured
    /// now and a step of `dt_s`: advancing `v dt` adds at most
    /// `k_max v dt`, so `v <= (limit - force) / (k_max dt)` (negative, a
    /// retreat, when the force is already above the limit).
    pub fn force_guard(
        direction: Unit<Vector3<f64>>,
        force_n: f64,
        limit_n: f64,
        max_contact_stiffness_n_per_m: f64,
        dt_s: f64,
    ) -> Self {
        Self {
            direction,
            max_speed_m_per_s: (limit_n - force_n) / (max_contact_stiffness_n_per_m * dt_s),
        }
    }
}

/// A task frame whose x axis is `direction` (the push or closing axis).
pub fn task_frame_along(direction: &Unit<Vector3<f64>>) -> Rotation3<f64> {
    Rotation3::rotation_between(&Vector3::x(), direction).unwrap_or_else(|| {
        // Antiparallel to x: half a turn about z.
        Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

/// One control step's measurements and references.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdmittanceInput {
    /// Time since the previous step, s (> 0).
    pub dt_s: f64,
    /// Wrist F/T reading, in the sensor frame, about its origin.
    pub wrist_wrench: Option<Wrench>,
    /// Skin force virtual wrench on the hand, in the hand frame (taken to be
    /// the F/T sensor frame), about its origin.
    pub skin_wrench: Option<Wrench>,
    /// Orientation of the hand (and sensor) frame in the world.
    pub world_from_hand: UnitQuaternion<f64>,
    /// Reference twist `v_ref` of the path being followed, world frame.
    pub reference_twist: Twist,
    /// Desired contact wrench `w_ref`, world frame.
    pub reference_wrench: Wrench,
    /// Optional directional speed cap, applied last.
    pub velocity_cap: Option<VelocityCap>,
}

impl AdmittanceInput {
    /// A step of `dt_s` at rest in a world-aligned hand, with no wrench and
    /// no reference motion; set the fields that matter.
    pub fn at_rest(dt_s: f64) -> Self {
        Self {
            dt_s,
            wrist_wrench: None,
            skin_wrench: None,
            world_from_hand: UnitQuaternion::identity(),
            reference_twist: Twist::zero(),
            reference_wrench: Wrench::zero(),
            velocity_cap: None,
        }
    }
}

/// The admittance controller of one hand.
#[derive(Clone, Debug)]
pub struct Admittance {
    config: AdmittanceConfig,
    coefficients: [(f64, f64, f64); 6],
    world_from_task: Rotation3<f64>,
    deviation: Vector6<f64>,
    deviation_rate: Vector6<f64>,
    filter: WrenchFilter,
    raw_external_wrench: Wrench,
    output: Twist,
}

impl Admittance {
    /// A controller at rest with a world-aligned task frame.
    pub fn new(config: AdmittanceConfig) -> Result<Self, ControlError> {
        config.validate("admittance")?;
        Ok(Self {
            coefficients: config.axis_coefficients(),
            filter: WrenchFilter::new(config.filter_cutoff_hz),
            config,
            world_from_task: Rotation3::identity(),
            deviation: Vector6::zeros(),
            deviation_rate: Vector6::zeros(),
            raw_external_wrench: Wrench::zero(),
            output: Twist::zero(),
        })
    }

    /// The current parameters.
    pub fn config(&self) -> &AdmittanceConfig {
        &self.config
    }

    /// Changes the parameters. The state is kept, so the commanded twist
    /// continues from where it is, at most an acceleration limit per step.
    pub fn set_config(&mut self, config: AdmittanceConfig) -> Result<(), ControlError> {
        config.validate("admittance")?;
        self.coefficients = config.axis_coefficients();
        self.filter.set_cutoff_hz(config.filter_cutoff_hz);
        self.config = config;
        Ok(())
    }

    /// Sets the task frame the per-axis parameters refer to. The deviation
    /// is re-expressed in the new axes, so nothing jumps.
    pub fn set_task_frame(&mut self, world_from_task: Rotation3<f64>) {
        let change = world_from_task.inverse() * self.world_from_task;
        let rotate = |v: &Vector6<f64>| {
            let linear = change * Vector3::new(v[0], v[1], v[2]);
            let angular = change * Vector3::new(v[3], v[4], v[5]);
            Vector6::new(
                linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
            )
        };
        self.deviation = rotate(&self.deviation);
        self.deviation_rate = rotate(&self.deviation_rate);
        self.world_from_task = world_from_task;
    }

    /// Moves the reference twist from `old` to `new` without moving the
    /// commanded twist: the difference goes into the deviation rate, and the
    /// law then brings it back smoothly.
    pub fn rebase_reference_twist(&mut self, old: Twist, new: Twist) {
        let shift = self.to_task(&(old - new).to_vector());
        self.deviation_rate += shift;
    }

    /// The last commanded twist, world frame.
    pub fn output(&self) -> Twist {
        self.output
    }

    /// The deviation `x - x_ref` (m, then small-angle rad), task frame.
    pub fn deviation(&self) -> Vector6<f64> {
        self.deviation
    }

    /// The filtered external wrench on the hand, world frame.
    pub fn external_wrench(&self) -> Wrench {
        self.filter.value().unwrap_or_default()
    }

    /// The unfiltered external wrench on the hand of the last step, world frame.
    pub fn raw_external_wrench(&self) -> Wrench {
        self.raw_external_wrench
    }

    fn to_task(&self, world: &Vector6<f64>) -> Vector6<f64> {
        let inverse = self.world_from_task.inverse();
        let linear = inverse * Vector3::new(world[0], world[1], world[2]);
        let angular = inverse * Vector3::new(world[3], world[4], world[5]);
        Vector6::new(
            linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
        )
    }

    fn to_world(&self, task: &Vector6<f64>) -> Twist {
        Twist::new(
            self.world_from_task * Vector3::new(task[0], task[1], task[2]),
            self.world_from_task * Vector3::new(task[3], task[4], task[5]),
        )
    }

    /// The unfiltered external wrench on the hand from the configured
    /// source, world frame: what [`Admittance::step`] will see for `input`.
    pub fn measure(&self, input: &AdmittanceInput) -> Result<Wrench, ControlError> {
        let wrist = || -> Result<Wrench, ControlError> {
            let reading = input.wrist_wrench.ok_or_else(|| {
                ControlError::invalid(
                    "admittance input wrist_wrench",
                    "none",
                    "a reading (wrench_source uses the wrist F/T)",
                )
            })?;
            Ok(self
                .config
                .tool_gravity
                .compensate(reading, &input.world_from_hand))
        };
        let skin = || {
            input.skin_wrench.ok_or_else(|| {
                ControlError::invalid(
                    "admittance input skin_wrench",
                    "none",
                    "a reading (wrench_source uses the skin)",
                )
            })
        };
        let in_hand = match self.config.wrench_source {
            WrenchSource::WristFt => wrist()?,
            WrenchSource::Skin => skin()?,
            WrenchSource::Blend { skin_weight } => {
                wrist()? * (1.0 - skin_weight) + skin()? * skin_weight
            }
        };
        Ok(in_hand.rotated(&input.world_from_hand.to_rotation_matrix()))
    }

    /// One control step: returns the commanded EE twist, world frame.
    pub fn step(&mut self, input: &AdmittanceInput) -> Result<Twist, ControlError> {
        let dt_s = input.dt_s;
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(ControlError::invalid(
                "admittance input dt_s",
                dt_s,
                "finite and > 0 s",
            ));
        }
        for (name, finite) in [
            (
                "wrist_wrench",
                input.wrist_wrench.is_none_or(|w| w.is_finite()),
            ),
            (
                "skin_wrench",
                input.skin_wrench.is_none_or(|w| w.is_finite()),
            ),
            ("reference_wrench", input.reference_wrench.is_finite()),
            ("reference_twist", input.reference_twist.is_finite()),
            (
                "world_from_hand",
                input.world_from_hand.coords.iter().all(|c| c.is_finite()),
            ),
        ] {
            if !finite {
                return Err(ControlError::invalid(
                    format!("admittance input {name}"),
                    "non-finite",
                    "finite numbers",
                ));
            }
        }
        let raw = self.measure(input)?;
        let filtered = self.filter.update(raw, dt_s);
        self.raw_external_wrench = raw;
        let mut u = self.to_task(&(filtered - input.reference_wrench).to_vector());
        let h = 0.5 * dt_s;
        let mut rate = Vector6::zeros();
        for axis in 0..6 {
            if !self.config.selected_axes[axis] {
                u[axis] = 0.0;
            }
            let (mass, damping, stiffness) = self.coefficients[axis];
            let (e, de) = (self.deviation[axis], self.deviation_rate[axis]);
            let rhs_position = e + h * de;
            let rhs_rate = -h * stiffness / mass * e
                + (1.0 - h * damping / mass) * de
                + 2.0 * h * u[axis] / mass;
            let determinant = 1.0 + h * damping / mass + h * h * stiffness / mass;
            rate[axis] = (-h * stiffness / mass * rhs_position + rhs_rate) / determinant;
        }
        let mut twist = input.reference_twist + self.to_world(&rate);
        twist.linear = clamp_norm(twist.linear, self.config.max_linear_speed_m_per_s);
        twist.angular = clamp_norm(twist.angular, self.config.max_angular_speed_rad_per_s);
        twist.linear = self.output.linear
            + clamp_norm(
                twist.linear - self.output.linear,
                self.config.max_linear_acceleration_m_per_s2 * dt_s,
            );
        twist.angular = self.output.angular
            + clamp_norm(
                twist.angular - self.output.angular,
                self.config.max_angular_acceleration_rad_per_s2 * dt_s,
            );
        if let Some(cap) = input.velocity_cap {
            let along = twist.linear.dot(&cap.direction);
            if along > cap.max_speed_m_per_s {
                twist.linear -= cap.direction.into_inner() * (along - cap.max_speed_m_per_s);
            }
        }
        // What was commanded is the state (no wind-up); the position is the
        // trapezoidal integral of the commanded rate.
        let commanded_rate = self.to_task(&(twist - input.reference_twist).to_vector());
        self.deviation += (self.deviation_rate + commanded_rate) * h;
        self.deviation_rate = commanded_rate;
        self.output = twist;
        Ok(twist)
    }
}

fn clamp_norm(v: Vector3<f64>, limit: f64) -> Vector3<f64> {
    let norm = v.norm();
    if norm > limit {
        v * (limit / norm)
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changing_the_task_frame_keeps_the_world_deviation() {
        let config = AdmittanceConfig {
            wrench_source: WrenchSource::Skin,
            stiffness_n_per_m: [10.0, 200.0, 50.0],
            ..Default::default()
        };
        let mut admittance = Admittance::new(config).unwrap();
        let mut input = AdmittanceInput::at_rest(0.01);
        input.skin_wrench = Some(Wrench::new(Vector3::new(1.0, 2.0, 0.0), Vector3::zeros()));
        for _ in 0..50 {
            admittance.step(&input).unwrap();
        }
        let world = |a: &Admittance| {
            a.world_from_task * Vector3::new(a.deviation[0], a.deviation[1], a.deviation[2])
        };
        let before = world(&admittance);
        let output = admittance.output();
        admittance.set_task_frame(task_frame_along(&Unit::new_normalize(Vector3::new(
            0.0, 1.0, 1.0,
        ))));
        assert!((world(&admittance) - before).norm() < 1e-15);
        let next = admittance.step(&input).unwrap();
        assert!((next.linear - output.linear).norm() <= 1.0 * 0.01 + 1e-12);
    }

    #[test]
    fn the_task_frame_x_axis_is_the_direction() {
        for d in [Vector3::x(), -Vector3::x(), Vector3::new(0.3, -2.0, 0.5)] {
            let direction = Unit::new_normalize(d);
            let frame = task_frame_along(&direction);
            assert!((frame * Vector3::x() - direction.into_inner()).norm() < 1e-12);
        }
    }
}
