//! Grasp force allocation as a second-order cone program, solved by Clarabel.
//!
//! Variables: each contact's force in its own frame `(f_n, f_t1, f_t2)`, so
//! a friction cone is the identity map into a 3-D second-order cone
//! `(mu f_n, f_t1, f_t2)`, and `sum ||f_i||^2` is `x'x` whatever the frame.
//! Rows of `A x + s = b`, in order:
//!
//! | rows | cone | meaning |
//! | --- | --- | --- |
//! | 6 | zero | `G f = -w_ext` (force, then torque about the object centre) |
//! | 3 per contact | second-order | `(mu f_n, f_t1, f_t2)` (or `sides` nonnegative rows of a pyramid) |
//! | 1 per contact | nonnegative | `f_n - f_min >= 0` (only if `f_min > 0` when built: the cone already gives `f_n >= 0`) |
//! | 1 per contact | nonnegative | `f_max,i - f_n >= 0` |
//! | 1 per contact | nonnegative | `t - f_n >= 0` (only for [`Objective::MinMaxNormal`]) |
//!
//! The grasp matrix block of every contact is stored in full (18 entries,
//! zeros included), so a change of wrench, bounds or even contact geometry
//! is a data update of the same sparsity pattern, not a rebuild.

use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use handsight_robot::Wrench;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::grasp_problem::validate_bounds;
use crate::{Contact, ControlError, FrictionModel, GraspProblem, Objective};

/// Solver settings for the allocation. Clarabel's defaults are 1e-8
/// everywhere; the duality gap is loosened to 1e-6 (forces optimal to about
/// a micronewton per newton) and feasibility kept at 1e-8, on which the
/// equilibrium residual (< 1e-6 N) depends. Not from the papers: tuned by
/// the criterion bench in `benches/force_allocation.rs`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AllocationConfig {
    /// Absolute duality-gap tolerance (objective units, N^2).
    pub tol_gap_abs: f64,
    /// Relative duality-gap tolerance.
    pub tol_gap_rel: f64,
    /// Relative primal/dual feasibility tolerance: sets the equilibrium residual.
    pub tol_feas: f64,
    /// Absolute infeasibility-certificate tolerance.
    pub tol_infeas_abs: f64,
    /// Relative infeasibility-certificate tolerance.
    pub tol_infeas_rel: f64,
    /// Interior-point iteration limit.
    pub max_iter: u32,
    /// Iterations of Ruiz equilibration when the solver is built.
    pub equilibrate_max_iter: u32,
    /// Iterative refinement of each KKT solve. Off by default: on these
    /// small well-scaled problems it cost about 35 % of the solve time and
    /// the equilibrium residual stayed below 1e-9 N without it.
    pub iterative_refinement: bool,
    /// Weight (1/N) of the `sum ||f||^2` tie-break in [`Objective::MinMaxNormal`].
    pub min_max_tie_break_per_n: f64,
}

impl Default for AllocationConfig {
    fn default() -> Self {
        Self {
            tol_gap_abs: 1e-6,
            tol_gap_rel: 1e-6,
            tol_feas: 1e-8,
            tol_infeas_abs: 1e-8,
            tol_infeas_rel: 1e-8,
            max_iter: 100,
            equilibrate_max_iter: 10,
            iterative_refinement: false,
            min_max_tie_break_per_n: 1e-3,
        }
    }
}

impl AllocationConfig {
    /// Checks every field; `prefix` names the config section.
    pub fn validate(&self, prefix: &str) -> Result<(), ControlError> {
        for (name, value) in [
            ("tol_gap_abs", self.tol_gap_abs),
            ("tol_gap_rel", self.tol_gap_rel),
            ("tol_feas", self.tol_feas),
            ("tol_infeas_abs", self.tol_infeas_abs),
            ("tol_infeas_rel", self.tol_infeas_rel),
        ] {
            if !(value.is_finite() && value > 0.0 && value < 1e-2) {
                return Err(ControlError::invalid(
                    format!("{prefix}.{name}"),
                    value,
                    "in (0, 1e-2)",
                ));
            }
        }
        if self.max_iter == 0 {
            return Err(ControlError::invalid(
                format!("{prefix}.max_iter"),
                0,
                ">= 1",
            ));
        }
        if !(self.min_max_tie_break_per_n.is_finite() && self.min_max_tie_break_per_n > 0.0) {
            return Err(ControlError::invalid(
                format!("{prefix}.min_max_tie_break_per_n"),
                self.min_max_tie_break_per_n,
                "finite and > 0",
            ));
        }
        Ok(())
    }

    fn solver_settings(&self) -> DefaultSettings<f64> {
        DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .tol_gap_abs(self.tol_gap_abs)
            .tol_gap_rel(self.tol_gap_rel)
            .tol_feas(self.tol_feas)
            .tol_infeas_abs(self.tol_infeas_abs)
            .tol_infeas_rel(self.tol_infeas_rel)
            .max_iter(self.max_iter)
            .equilibrate_max_iter(self.equilibrate_max_iter)
            .iterative_refinement_enable(self.iterative_refinement)
            .build()
            .expect("every setting is validated or a constant")
    }
}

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
    /// One entry per hand that has contacts, by hand index.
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
    /// Hand index, as in [`Contact::hand`].
    pub hand: usize,
    /// Sum of the hand's contact forces, N.
    pub resultant_force_n: Vector3<f64>,
    /// The resultant along the hand's mean inward normal, N: the normal-force
    /// setpoint for the admittance grasp.
    pub normal_force_n: f64,
    /// Unit mean inward normal of the hand's contacts (zero if they cancel).
    pub mean_inward_normal: Vector3<f64>,
}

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

/// Where things are in `x` and in the rows of `A`.
#[derive(Clone, Copy, Debug)]
struct Layout {
    contacts: usize,
    friction_rows_per_contact: usize,
    pyramid: bool,
    epigraph: bool,
    lower_bounds: bool,
    lower_row: usize,
    upper_row: usize,
    epigraph_row: usize,
    rows: usize,
    columns: usize,
}

impl Layout {
    fn new(problem: &GraspProblem) -> Self {
        let contacts = problem.contacts.len();
        let (friction_rows_per_contact, pyramid) = match problem.friction_model {
            FrictionModel::Cone => (3, false),
            FrictionModel::Pyramid { sides } => (sides, true),
        };
        let epigraph = problem.objective == Objective::MinMaxNormal;
        // With f_min = 0 the cone alone keeps f_n >= 0: the rows would be
        // redundant, and leaving them out saves a row per contact.
        let lower_bounds = problem.min_normal_force_n > 0.0;
        let lower_row = 6 + friction_rows_per_contact * contacts;
        let upper_row = lower_row + if lower_bounds { contacts } else { 0 };
        let epigraph_row = upper_row + contacts;
        let rows = epigraph_row + if epigraph { contacts } else { 0 };
        let columns = 3 * contacts + usize::from(epigraph);
        Self {
            contacts,
            friction_rows_per_contact,
            pyramid,
            epigraph,
            lower_bounds,
            lower_row,
            upper_row,
            epigraph_row,
            rows,
            columns,
        }
    }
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

/// The fixed sparsity pattern of `A`, column by column, rows ascending.
fn a_pattern(layout: &Layout) -> (Vec<usize>, Vec<usize>) {
    let mut colptr = Vec::with_capacity(layout.columns + 1);
    let mut rowval = Vec::new();
    colptr.push(0);
    let k = layout.friction_rows_per_contact;
    for i in 0..layout.contacts {
        for component in 0..3 {
            rowval.extend(0..6);
            let first = 6 + k * i;
            if layout.pyramid {
                // Every face involves every component.
                rowval.extend(first..first + k);
            } else {
                // Exact cone: one row per component.
                rowval.push(first + component);
            }
            if component == 0 {
                if layout.lower_bounds {
                    rowval.push(layout.lower_row + i);
                }
                rowval.push(layout.upper_row + i);
                if layout.epigraph {
                    rowval.push(layout.epigraph_row + i);
                }
            }
            colptr.push(rowval.len());
        }
    }
    if layout.epigraph {
        rowval.extend((0..layout.contacts).map(|i| layout.epigraph_row + i));
        colptr.push(rowval.len());
    }
    (colptr, rowval)
}

/// The values of `A`, in the order of [`a_pattern`].
fn a_values(problem: &GraspProblem, frames: &[Matrix3<f64>], layout: &Layout) -> Vec<f64> {
    let mut values = Vec::new();
    let pyramid_sides = layout.friction_rows_per_contact;
    for (i, contact) in problem.contacts.iter().enumerate() {
        let arm = contact.position_m - problem.object_centre_m;
        let mu = contact.friction_coefficient;
        for component in 0..3 {
            let direction = frames[i].column(component).into_owned();
            values.extend(direction.iter());
            values.extend(arm.cross(&direction).iter());
            match problem.friction_model {
                FrictionModel::Cone => values.push(if component == 0 { -mu } else { -1.0 }),
                FrictionModel::Pyramid { .. } => {
                    // Face j: mu cos(pi/N) f_n - u_j . f_t >= 0, inscribed in the cone.
                    let half_angle = std::f64::consts::PI / pyramid_sides as f64;
                    for face in 0..pyramid_sides {
                        let angle = 2.0 * half_angle * face as f64;
                        values.push(match component {
                            0 => -mu * half_angle.cos(),
                            1 => angle.cos(),
                            _ => angle.sin(),
                        });
                    }
                }
            }
            if component == 0 {
                if layout.lower_bounds {
                    values.push(-1.0);
                }
                values.push(1.0);
                if layout.epigraph {
                    values.push(1.0);
                }
            }
        }
    }
    if layout.epigraph {
        values.extend(std::iter::repeat_n(-1.0, layout.contacts));
    }
    values
}

/// The right-hand side `b`.
fn b_vector(problem: &GraspProblem, layout: &Layout) -> Vec<f64> {
    let mut b = vec![0.0; layout.rows];
    let w = problem.external_wrench.to_vector();
    for row in 0..6 {
        b[row] = -w[row];
    }
    for i in 0..layout.contacts {
        if layout.lower_bounds {
            b[layout.lower_row + i] = -problem.min_normal_force_n;
        }
        b[layout.upper_row + i] = problem.contact_max_normal_force_n(i);
    }
    b
}

/// The objective's `P` (upper triangle): diagonal on the force variables.
fn p_matrix(layout: &Layout, objective: Objective, config: &AllocationConfig) -> CscMatrix<f64> {
    let force_variables = 3 * layout.contacts;
    let weight = match objective {
        Objective::MinSumSquares => 2.0,
        Objective::MinMaxNormal => 2.0 * config.min_max_tie_break_per_n,
    };
    let mut colptr: Vec<usize> = (0..=force_variables).collect();
    if layout.epigraph {
        colptr.push(force_variables);
    }
    CscMatrix::new(
        layout.columns,
        layout.columns,
        colptr,
        (0..force_variables).collect(),
        vec![weight; force_variables],
    )
}

/// The cones, in row order.
fn cones(layout: &Layout) -> Vec<SupportedConeT<f64>> {
    let mut cones = vec![SupportedConeT::ZeroConeT(6)];
    let bound_rows = layout.rows - layout.lower_row;
    if !layout.pyramid {
        cones.extend(std::iter::repeat_n(
            SupportedConeT::SecondOrderConeT(3),
            layout.contacts,
        ));
        cones.push(SupportedConeT::NonnegativeConeT(bound_rows));
    } else {
        let pyramid_rows = layout.friction_rows_per_contact * layout.contacts;
        cones.push(SupportedConeT::NonnegativeConeT(pyramid_rows + bound_rows));
    }
    cones
}
