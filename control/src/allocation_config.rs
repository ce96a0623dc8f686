//! Clarabel settings for the grasp force allocation.

use clarabel::solver::{DefaultSettings, DefaultSettingsBuilder};
use serde::{Deserialize, Serialize};

use crate::ControlError;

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
    /// Weight (1/N) of the `sum ||f||^2` tie-break in [`crate::Objective::MinMaxNormal`].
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

    pub(crate) fn solver_settings(&self) -> DefaultSettings<f64> {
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
