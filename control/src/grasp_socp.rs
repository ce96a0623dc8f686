//! The grasp force allocation as a conic program in Clarabel's form
//! `min 1/2 x'Px + q'x` subject to `A x + s = b`, `s` in a product of cones,
//! with the sparse matrices built directly.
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

use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;
use nalgebra::Matrix3;

use crate::{AllocationConfig, FrictionModel, GraspProblem, Objective};

/// Where things are in `x` and in the rows of `A`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Layout {
    pub(crate) contacts: usize,
    pub(crate) friction_rows_per_contact: usize,
    pub(crate) pyramid: bool,
    pub(crate) epigraph: bool,
    pub(crate) lower_bounds: bool,
    pub(crate) lower_row: usize,
    pub(crate) upper_row: usize,
    pub(crate) epigraph_row: usize,
    pub(crate) rows: usize,
    pub(crate) columns: usize,
}

impl Layout {
    pub(crate) fn new(problem: &GraspProblem) -> Self {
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

/// The fixed sparsity pattern of `A`, column by column, rows ascending.
pub(crate) fn a_pattern(layout: &Layout) -> (Vec<usize>, Vec<usize>) {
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
pub(crate) fn a_values(
    problem: &GraspProblem,
    frames: &[Matrix3<f64>],
    layout: &Layout,
) -> Vec<f64> {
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
pub(crate) fn b_vector(problem: &GraspProblem, layout: &Layout) -> Vec<f64> {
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
pub(crate) fn p_matrix(
    layout: &Layout,
    objective: Objective,
    config: &AllocationConfig,
) -> CscMatrix<f64> {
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
pub(crate) fn cones(layout: &Layout) -> Vec<SupportedConeT<f64>> {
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
