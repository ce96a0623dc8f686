//! What a grasp force allocation returns: an outcome the behaviour tree
//! acts on, and when solved the forces per contact and per hand.

use handsight_robot::Hand;
use nalgebra::Vector3;
use serde::Serialize;

/// How an allocation ended. Not an error: the behaviour tree acts on it
/// (infeasible means re-grasp or abort, never lift).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum AllocationOutcome {
    /// Forces that hold the object, within the solver's tolerances.
    Solved(GraspForces),
    /// No forces satisfy equilibrium, the cones and the bounds.
    Infeasible,
    /// The solver stopped without a certificate either way
    /// (reduced accuracy, iteration limit, numerical error).
    NumericalTrouble {
        /// Clarabel's status, e.g. `AlmostSolved` or `MaxIterations`.
        solver_status: String,
    },
}

/// One solve's outcome and cost.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Allocation {
    /// What came out.
    #[serde(flatten)]
    pub outcome: AllocationOutcome,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Wall time of the solve (and, for a cold solve, the build), seconds.
    pub solve_time_s: f64,
}

/// The forces of a solved allocation, all in the world frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraspForces {
    /// Force each contact applies to the object, N, in problem order.
    pub contact_forces_n: Vec<Vector3<f64>>,
    /// Each contact's normal force `f_i . n_i`, N.
    pub normal_forces_n: Vec<f64>,
    /// One entry per hand that has contacts, left first.
    pub hands: Vec<HandForce>,
    /// `||sum f_i + w_ext.force||`, N.
    pub residual_force_n: f64,
    /// `||sum (p_i - c) x f_i + w_ext.torque||`, N m.
    pub residual_torque_nm: f64,
    /// Largest `||f_t|| - mu f_n` over the contacts (<= 0 inside), N.
    pub max_cone_violation_n: f64,
    /// Largest violation of a normal-force bound (<= 0 inside), N.
    pub max_bound_violation_n: f64,
    /// The objective's value (N^2, or N for min-max).
    pub objective: f64,
}

/// The resultant of one hand's contact forces.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HandForce {
    /// Which hand, as in [`crate::Contact::hand`].
    pub hand: Hand,
    /// Sum of the hand's contact forces, N.
    pub resultant_force_n: Vector3<f64>,
    /// The resultant along the hand's mean inward normal, N: the normal-force
    /// setpoint for the admittance grasp.
    pub normal_force_n: f64,
    /// Unit mean inward normal of the hand's contacts (zero if they cancel).
    pub mean_inward_normal: Vector3<f64>,
}
