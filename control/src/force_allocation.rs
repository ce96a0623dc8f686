//! Grasp force allocation as a second-order cone program, solved by
//! Clarabel: build once per set of contacts, then update the data (wrench,
//! bounds, contact geometry) and solve again. The program is laid out in
//! [`crate::grasp_socp`]'s table.

use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSolver, IPSolver, SolverStatus};
use handsight_robot::Wrench;
use nalgebra::{Matrix3, Vector3};

use crate::grasp_problem::validate_bounds;
use crate::grasp_socp::{a_pattern, a_values, b_vector, cones, p_matrix, Layout};
use crate::{
    Allocation, AllocationConfig, AllocationOutcome, Contact, ControlError, GraspForces,
    GraspProblem, HandForce,
};

/// A built Clarabel problem for one set of contacts, solved and re-solved
/// as the wrench, the bounds or the contact geometry change.
pub struct ForceAllocator {
    config: AllocationConfig,
    problem: GraspProblem,
    frames: Vec<Matrix3<f64>>,
    layout: Layout,
    a_values: Vec<f64>,
    b: Vec<f64>,
    solver: DefaultSolver<f64>,
    build_time_s: f64,
}

impl ForceAllocator {
    /// Validates `problem` and builds the solver for it.
    pub fn new(problem: &GraspProblem, config: &AllocationConfig) -> Result<Self, ControlError> {
        problem.validate()?;
        config.validate("force_allocation")?;
        let start = Instant::now();
        let layout = Layout::new(problem);
        let frames: Vec<Matrix3<f64>> = problem.contacts.iter().map(Contact::frame).collect();
        let (colptr, rowval) = a_pattern(&layout);
        let a_values = a_values(problem, &frames, &layout);
        let a = CscMatrix::new(
            layout.rows,
            layout.columns,
            colptr,
            rowval,
            a_values.clone(),
        );
        let p = p_matrix(&layout, problem.objective, config);
        let mut q = vec![0.0; layout.columns];
        if layout.epigraph {
            q[layout.columns - 1] = 1.0;
        }
        let b = b_vector(problem, &layout);
        let cones = cones(&layout);
        let solver = DefaultSolver::new(&p, &q, &a, &b, &cones, config.solver_settings())
            .map_err(|e| ControlError::Solver(e.to_string()))?;
        Ok(Self {
            config: config.clone(),
            problem: problem.clone(),
            frames,
            layout,
            a_values,
            b,
            solver,
            build_time_s: start.elapsed().as_secs_f64(),
        })
    }

    /// Builds and solves once: the cold path.
    pub fn solve_once(
        problem: &GraspProblem,
        config: &AllocationConfig,
    ) -> Result<Allocation, ControlError> {
        let mut allocator = Self::new(problem, config)?;
        let mut allocation = allocator.solve();
        allocation.solve_time_s += allocator.build_time_s;
        Ok(allocation)
    }

    /// The problem as it stands after the updates so far.
    pub fn problem(&self) -> &GraspProblem {
        &self.problem
    }

    /// Seconds it took to build the solver.
    pub fn build_time_s(&self) -> f64 {
        self.build_time_s
    }

    /// Changes the external wrench (about the object centre); a data update.
    pub fn update_wrench(&mut self, external_wrench: &Wrench) -> Result<(), ControlError> {
        if !external_wrench.is_finite() {
            return Err(ControlError::invalid(
                "external_wrench",
                format!("{external_wrench:?}"),
                "finite force and torque",
            ));
        }
        self.problem.external_wrench = *external_wrench;
        let w = external_wrench.to_vector();
        for (row, value) in self.b.iter_mut().take(6).enumerate() {
            *value = -w[row];
        }
        self.solver
            .update_b(&self.b)
            .map_err(|e| ControlError::Solver(e.to_string()))
    }

    /// Changes the normal-force bounds of every contact; a data update,
    /// except when a solver built for `min_normal_force_n = 0` (which
    /// leaves the redundant lower-bound rows out) gets a positive one: then
    /// it is rebuilt.
    pub fn update_bounds(
        &mut self,
        min_normal_force_n: f64,
        max_normal_force_n: f64,
    ) -> Result<(), ControlError> {
        validate_bounds(min_normal_force_n, max_normal_force_n)?;
        let mut candidate = self.problem.clone();
        candidate.min_normal_force_n = min_normal_force_n;
        candidate.max_normal_force_n = max_normal_force_n;
        candidate.validate()?;
        if min_normal_force_n > 0.0 && !self.layout.lower_bounds {
            // Built for f_min = 0 without the lower-bound rows: the
            // structure changes, so this one update is a rebuild.
            *self = Self::new(&candidate, &self.config)?;
            return Ok(());
        }
        self.problem = candidate;
        self.b = b_vector(&self.problem, &self.layout);
        self.solver
            .update_b(&self.b)
            .map_err(|e| ControlError::Solver(e.to_string()))
    }

    /// Moves the contacts (positions, normals, friction, limits) and the
    /// object centre, keeping their number and order; a data update.
    pub fn update_contacts(
        &mut self,
        contacts: &[Contact],
        object_centre_m: Vector3<f64>,
    ) -> Result<(), ControlError> {
        if contacts.len() != self.layout.contacts {
            return Err(ControlError::StructureMismatch(format!(
                "{} contacts given, the solver was built for {}",
                contacts.len(),
                self.layout.contacts
            )));
        }
        let mut candidate = self.problem.clone();
        candidate.contacts = contacts.to_vec();
        candidate.object_centre_m = object_centre_m;
        candidate.validate()?;
        self.problem = candidate;
        self.frames = self.problem.contacts.iter().map(Contact::frame).collect();
        self.a_values = a_values(&self.problem, &self.frames, &self.layout);
        self.b = b_vector(&self.problem, &self.layout);
        self.solver
            .update_A(&self.a_values)
            .map_err(|e| ControlError::Solver(e.to_string()))?;
        self.solver
            .update_b(&self.b)
            .map_err(|e| ControlError::Solver(e.to_string()))
    }

    /// Solves the current problem.
    pub fn solve(&mut self) -> Allocation {
        let start = Instant::now();
        self.solver.solve();
        let solution = &self.solver.solution;
        let outcome = match solution.status {
            SolverStatus::Solved => AllocationOutcome::Solved(self.forces()),
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                AllocationOutcome::Infeasible
            }
            other => AllocationOutcome::NumericalTrouble {
                solver_status: format!("{other:?}"),
            },
        };
        Allocation {
            outcome,
            iterations: self.solver.solution.iterations,
            solve_time_s: start.elapsed().as_secs_f64(),
        }
    }

    /// The solver's last primal vector `x` (contact-frame forces, then the
    /// epigraph variable) and dual vector `z`, for independent checks.
    pub fn raw_solution(&self) -> (&[f64], &[f64]) {
        (&self.solver.solution.x, &self.solver.solution.z)
    }

    fn forces(&self) -> GraspForces {
        let x = &self.solver.solution.x;
        let problem = &self.problem;
        let mut contact_forces_n = Vec::with_capacity(self.layout.contacts);
        let mut normal_forces_n = Vec::with_capacity(self.layout.contacts);
        let mut force_sum = problem.external_wrench.force;
        let mut torque_sum = problem.external_wrench.torque;
        let mut max_cone_violation_n = f64::NEG_INFINITY;
        let mut max_bound_violation_n = f64::NEG_INFINITY;
        let mut hands: Vec<HandForce> = Vec::new();
        for (i, contact) in problem.contacts.iter().enumerate() {
            let local = Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
            let force = self.frames[i] * local;
            let normal = local.x;
            force_sum += force;
            torque_sum += (contact.position_m - problem.object_centre_m).cross(&force);
            let tangential = local.y.hypot(local.z);
            max_cone_violation_n =
                max_cone_violation_n.max(tangential - contact.friction_coefficient * normal);
            max_bound_violation_n = max_bound_violation_n
                .max(problem.min_normal_force_n - normal)
                .max(normal - problem.contact_max_normal_force_n(i));
            let unit_normal = self.frames[i].column(0).into_owned();
            match hands.iter_mut().find(|h| h.hand == contact.hand) {
                Some(hand) => {
                    hand.resultant_force_n += force;
                    hand.mean_inward_normal += unit_normal;
                }
                None => hands.push(HandForce {
                    hand: contact.hand,
                    resultant_force_n: force,
                    normal_force_n: 0.0,
                    mean_inward_normal: unit_normal,
                }),
            }
            contact_forces_n.push(force);
            normal_forces_n.push(normal);
        }
        for hand in &mut hands {
            let norm = hand.mean_inward_normal.norm();
            hand.mean_inward_normal = if norm > 1e-9 {
                hand.mean_inward_normal / norm
            } else {
                Vector3::zeros()
            };
            hand.normal_force_n = hand.resultant_force_n.dot(&hand.mean_inward_normal);
        }
        hands.sort_by_key(|h| h.hand);
        GraspForces {
            contact_forces_n,
            normal_forces_n,
            hands,
            residual_force_n: force_sum.norm(),
            residual_torque_nm: torque_sum.norm(),
            max_cone_violation_n,
            max_bound_violation_n,
            objective: self.solver.solution.obj_val,
        }
    }
}
