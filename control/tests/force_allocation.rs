//! Grasp force allocation: known cases, infeasibility, an independent KKT
//! check of the optimum, data updates against rebuilds, and properties over
//! random grasps.

mod common;

use handsight_control::{
    AllocationConfig, AllocationOutcome, Contact, ControlError, ForceAllocator, FrictionModel,
    GraspForces, GraspLoadConfig, GraspProblem, Objective, WeightClass,
};
use handsight_robot::{Hand, Wrench};
use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;

fn solved(problem: &GraspProblem) -> GraspForces {
    match ForceAllocator::solve_once(problem, &AllocationConfig::default())
        .unwrap()
        .outcome
    {
        AllocationOutcome::Solved(forces) => forces,
        other => panic!("expected Solved, got {other:?}"),
    }
}

#[test]
fn antipodal_squeeze_of_300_g_needs_mg_over_two_mu_per_side() {
    let load = GraspLoadConfig::default();
    let mut problem = common::antipodal(0.0, 0.5);
    problem.external_wrench = load.external_wrench(WeightClass::Medium, -Vector3::z());
    let forces = solved(&problem);
    // 0.3 kg at the class's assumed mass, times the safety factor, plus the margin.
    let held_n = load.safety_factor * 0.300 * load.gravity_m_per_s2 + load.disturbance_margin_n;
    let expected_n = held_n / (2.0 * 0.5);
    for (i, f_n) in forces.normal_forces_n.iter().enumerate() {
        assert!(
            (f_n - expected_n).abs() < 1e-5 * expected_n,
            "contact {i}: {f_n} N, expected {expected_n} N"
        );
    }
    // Each side carries half the weight, tangentially, on the cone's edge.
    for force in &forces.contact_forces_n {
        assert!((force.z - held_n / 2.0).abs() < 1e-6);
    }
    // Per-hand normal force is the setpoint for the admittance grasp.
    assert_eq!(forces.hands.len(), 2);
    for hand in &forces.hands {
        assert!((hand.normal_force_n - expected_n).abs() < 1e-5 * expected_n);
    }
    assert!(forces.residual_force_n < 1e-6 && forces.residual_torque_nm < 1e-6);
}

#[test]
fn the_paper_case_without_margin_gives_exactly_mg_over_two_mu_times_safety() {
    let load = GraspLoadConfig {
        disturbance_margin_n: 0.0,
        ..Default::default()
    };
    let mut problem = common::antipodal(0.0, 0.5);
    problem.external_wrench = load.external_wrench(WeightClass::Medium, -Vector3::z());
    let forces = solved(&problem);
    let expected_n = load.safety_factor * 0.3 * 9.81 / (2.0 * 0.5);
    assert!((forces.normal_forces_n[0] - expected_n).abs() < 1e-5 * expected_n);
    assert!((forces.normal_forces_n[1] - expected_n).abs() < 1e-5 * expected_n);
}

#[test]
fn a_single_side_contact_cannot_hold_an_object() {
    let mut problem = common::antipodal(0.3 * 9.81, 0.5);
    problem.contacts.truncate(1);
    let allocation = ForceAllocator::solve_once(&problem, &AllocationConfig::default()).unwrap();
    assert_eq!(allocation.outcome, AllocationOutcome::Infeasible);
}

#[test]
fn a_torque_about_the_finger_axis_is_infeasible() {
    // Two point contacts on the x axis cannot resist a torque about it.
    let mut problem = common::antipodal(0.3 * 9.81, 0.5);
    problem.external_wrench.torque = Vector3::new(0.05, 0.0, 0.0);
    let allocation = ForceAllocator::solve_once(&problem, &AllocationConfig::default()).unwrap();
    assert_eq!(allocation.outcome, AllocationOutcome::Infeasible);
}

#[test]
fn a_weight_beyond_the_force_limit_is_infeasible() {
    // Holding 60 N with mu = 0.5 needs 60 N per side; the limit is 25 N.
    let problem = common::antipodal(60.0, 0.5);
    let allocation = ForceAllocator::solve_once(&problem, &AllocationConfig::default()).unwrap();
    assert_eq!(allocation.outcome, AllocationOutcome::Infeasible);
    // A contact's own limit binds the same way.
    let mut problem = common::antipodal(3.0, 0.5);
    problem.contacts[0].max_normal_force_n = Some(2.0);
    let allocation = ForceAllocator::solve_once(&problem, &AllocationConfig::default()).unwrap();
    assert_eq!(allocation.outcome, AllocationOutcome::Infeasible);
}

#[test]
fn running_out_of_iterations_is_numerical_trouble_not_an_error() {
    let config = AllocationConfig {
        max_iter: 1,
        ..Default::default()
    };
    let allocation = ForceAllocator::solve_once(&common::two_hand_box(16), &config).unwrap();
    assert_eq!(
        allocation.outcome,
        AllocationOutcome::NumericalTrouble {
            solver_status: "MaxIterations".into()
        }
    );
}

#[test]
fn bad_problems_are_errors_naming_the_field() {
    let config = AllocationConfig::default();
    let mut problem = common::antipodal(1.0, 0.5);
    problem.contacts[1].friction_coefficient = -0.1;
    let err = ForceAllocator::new(&problem, &config)
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("contacts[1].friction_coefficient"), "{err}");

    let mut problem = common::antipodal(1.0, 0.5);
    problem.max_normal_force_n = f64::INFINITY;
    let err = ForceAllocator::new(&problem, &config)
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("max_normal_force_n"), "{err}");

    let mut problem = common::antipodal(1.0, 0.5);
    problem.contacts.clear();
    assert_eq!(
        ForceAllocator::new(&problem, &config).err(),
        Some(ControlError::NoContacts)
    );

    let mut allocator = ForceAllocator::new(&common::antipodal(1.0, 0.5), &config).unwrap();
    assert!(allocator.update_bounds(3.0, 2.0).is_err());
    let three = common::two_hand_box(3).contacts;
    assert!(matches!(
        allocator.update_contacts(&three, Vector3::zeros()),
        Err(ControlError::StructureMismatch(_))
    ));
}

/// Checks the optimality (KKT) conditions of an allocation in the world
/// frame, from the solver's primal and dual vectors but with matrices built
/// here, independently of the crate's sparse assembly.
fn assert_kkt(allocator: &ForceAllocator, forces: &GraspForces) {
    let problem = allocator.problem();
    let k = problem.contacts.len();
    assert_eq!(problem.objective, Objective::MinSumSquares);
    let (_x, z) = allocator.raw_solution();
    let lambda_f = Vector3::new(z[0], z[1], z[2]);
    let lambda_t = Vector3::new(z[3], z[4], z[5]);
    let scale = 1.0
        + forces
            .normal_forces_n
            .iter()
            .fold(0.0_f64, |m, f| m.max(f.abs()));
    let mut complementarity = 0.0;
    for (i, contact) in problem.contacts.iter().enumerate() {
        let frame = contact.frame();
        let (n, t1, t2) = (frame.column(0), frame.column(1), frame.column(2));
        let f = forces.contact_forces_n[i];
        let mu = contact.friction_coefficient;
        let cone_dual = Vector3::new(z[6 + 3 * i], z[7 + 3 * i], z[8 + 3 * i]);
        // Rows: 6 equalities, 3 per cone, then the lower bounds (left out
        // when built with f_min = 0), then the upper bounds.
        let has_lower_rows = z.len() == 6 + 5 * k;
        let (lower_dual, upper_dual) = if has_lower_rows {
            (z[6 + 3 * k + i], z[6 + 4 * k + i])
        } else {
            (0.0, z[6 + 3 * k + i])
        };
        // Dual feasibility: the second-order cone is self-dual.
        assert!(
            cone_dual.x + 1e-7 >= cone_dual.yz().norm(),
            "cone dual {i} outside"
        );
        assert!(
            lower_dual >= -1e-9 && upper_dual >= -1e-9,
            "bound dual {i} negative"
        );
        // Stationarity of sum ||f||^2 + lambda'(G f + w) - cone - bounds, in the world frame.
        let arm = contact.position_m - problem.object_centre_m;
        let grasp_transpose_lambda = lambda_f + lambda_t.cross(&arm);
        let cone_term = n * (mu * cone_dual.x) + t1 * cone_dual.y + t2 * cone_dual.z;
        let stationarity =
            f * 2.0 + grasp_transpose_lambda - cone_term - n * lower_dual + n * upper_dual;
        assert!(
            stationarity.norm() < 1e-5 * scale,
            "contact {i}: stationarity residual {}",
            stationarity.norm()
        );
        // Complementary slackness, summed.
        let f_n = f.dot(&n);
        let slack_cone = Vector3::new(mu * f_n, f.dot(&t1), f.dot(&t2));
        complementarity += slack_cone.dot(&cone_dual)
            + (f_n - problem.min_normal_force_n) * lower_dual
            + (problem.contact_max_normal_force_n(i) - f_n) * upper_dual;
    }
    assert!(
        complementarity.abs() < 1e-5 * scale * scale,
        "complementarity {complementarity}"
    );
    // Primal feasibility, from the world forces.
    let mut wrench = Vector6::zeros();
    for (contact, f) in problem.contacts.iter().zip(&forces.contact_forces_n) {
        wrench +=
            Wrench::from_force_at(*f, contact.position_m - problem.object_centre_m).to_vector();
    }
    wrench += problem.external_wrench.to_vector();
    assert!(
        wrench.norm() < 1e-6,
        "equilibrium residual {}",
        wrench.norm()
    );
}

#[test]
fn optimum_satisfies_the_kkt_conditions() {
    for n in [2, 4, 8, 16, 44, 88] {
        let mut problem = common::two_hand_box(n);
        if n == 2 {
            // Two contacts need the wrench to have no moment about their line.
            problem = common::antipodal(4.0, 0.6);
        }
        problem.min_normal_force_n = 0.2;
        let mut allocator = ForceAllocator::new(&problem, &AllocationConfig::default()).unwrap();
        match allocator.solve().outcome {
            AllocationOutcome::Solved(forces) => assert_kkt(&allocator, &forces),
            other => panic!("{n} contacts: {other:?}"),
        }
    }
}

#[test]
fn an_active_upper_bound_shows_in_the_kkt_conditions() {
    // Three contacts; the third is limited so tightly that its bound binds.
    let mut problem = common::two_hand_box(4);
    problem.contacts[0].max_normal_force_n = Some(0.5);
    let mut allocator = ForceAllocator::new(&problem, &AllocationConfig::default()).unwrap();
    let AllocationOutcome::Solved(forces) = allocator.solve().outcome else {
        panic!("expected a solution");
    };
    assert!((forces.normal_forces_n[0] - 0.5).abs() < 1e-5);
    assert_kkt(&allocator, &forces);
}

/// Two solutions of one strongly convex problem (`sum ||f||^2` has Hessian
/// 2I) that are each optimal to within the duality gap `g` are within
/// `sqrt(g)` of the optimum, so within `2 sqrt(g)` of each other.
fn assert_same(a: &GraspForces, b: &GraspForces) {
    let config = AllocationConfig::default();
    let gap = config.tol_gap_abs + config.tol_gap_rel * b.objective.abs();
    let distance = a
        .contact_forces_n
        .iter()
        .zip(&b.contact_forces_n)
        .map(|(fa, fb)| (fa - fb).norm_squared())
        .sum::<f64>()
        .sqrt();
    assert!(
        distance <= 2.0 * gap.sqrt(),
        "solutions {distance} N apart, bound {}",
        2.0 * gap.sqrt()
    );
    assert!((a.objective - b.objective).abs() <= 2.0 * gap);
}

#[test]
fn updating_the_data_gives_what_a_rebuild_gives() {
    let config = AllocationConfig::default();
    let problem = common::two_hand_box(16);
    let mut allocator = ForceAllocator::new(&problem, &config).unwrap();
    allocator.solve();

    let mut heavier = problem.clone();
    heavier.external_wrench = Wrench::new(
        Vector3::new(0.5, 0.0, -6.0),
        Vector3::new(0.01, 0.0, -0.003),
    );
    allocator.update_wrench(&heavier.external_wrench).unwrap();
    let AllocationOutcome::Solved(updated) = allocator.solve().outcome else {
        panic!()
    };
    assert_same(&updated, &solved(&heavier));

    heavier.min_normal_force_n = 0.4;
    heavier.max_normal_force_n = 5.0;
    allocator.update_bounds(0.4, 5.0).unwrap();
    let AllocationOutcome::Solved(updated) = allocator.solve().outcome else {
        panic!()
    };
    assert_same(&updated, &solved(&heavier));
    assert!(updated.normal_forces_n.iter().all(|f| *f > 0.4 - 1e-6));

    // Moving every contact (including onto a zero moment arm) is still an update.
    let mut moved = heavier.clone();
    for contact in &mut moved.contacts {
        contact.position_m.y = 0.0;
        contact.position_m.z *= 0.5;
        contact.friction_coefficient = 0.8;
    }
    moved.object_centre_m = Vector3::new(0.0, 0.0, 0.001);
    allocator
        .update_contacts(&moved.contacts, moved.object_centre_m)
        .unwrap();
    let AllocationOutcome::Solved(updated) = allocator.solve().outcome else {
        panic!()
    };
    assert_same(&updated, &solved(&moved));
}

#[test]
fn a_positive_lower_bound_after_building_with_none_still_binds() {
    let config = AllocationConfig::default();
    let problem = common::two_hand_box(8);
    assert_eq!(problem.min_normal_force_n, 0.0);
    let mut allocator = ForceAllocator::new(&problem, &config).unwrap();
    allocator.solve();
    allocator.update_bounds(2.0, 25.0).unwrap();
    let AllocationOutcome::Solved(forces) = allocator.solve().outcome else {
        panic!()
    };
    assert!(
        forces.normal_forces_n.iter().all(|f| *f >= 2.0 - 1e-6),
        "{:?}",
        forces.normal_forces_n
    );
    assert_kkt(&allocator, &forces);
    // And back to zero: a plain update of the rows now present.
    allocator.update_bounds(0.0, 25.0).unwrap();
    let AllocationOutcome::Solved(forces) = allocator.solve().outcome else {
        panic!()
    };
    let mut fresh = ForceAllocator::new(&problem, &config).unwrap();
    let AllocationOutcome::Solved(expected) = fresh.solve().outcome else {
        panic!()
    };
    assert_same(&forces, &expected);
}

#[test]
fn min_max_objective_lowers_the_largest_normal_force() {
    let mut problem = common::two_hand_box(8);
    problem.external_wrench.torque = Vector3::new(0.0, 0.03, 0.01);
    let sum_squares = solved(&problem);
    problem.objective = Objective::MinMaxNormal;
    let min_max = solved(&problem);
    let largest = |f: &GraspForces| f.normal_forces_n.iter().fold(0.0_f64, |m, v| m.max(*v));
    assert!(largest(&min_max) <= largest(&sum_squares) + 1e-6);
    assert!(min_max.residual_force_n < 1e-6 && min_max.residual_torque_nm < 1e-6);
    assert!(min_max.max_cone_violation_n < 1e-6);
}

#[test]
fn the_inscribed_pyramid_is_conservative() {
    let cone = solved(&common::antipodal(4.0, 0.5));
    let mut problem = common::antipodal(4.0, 0.5);
    problem.friction_model = FrictionModel::Pyramid { sides: 8 };
    let pyramid = solved(&problem);
    let worst = 1.0 / (std::f64::consts::PI / 8.0).cos();
    for (p, c) in pyramid.normal_forces_n.iter().zip(&cone.normal_forces_n) {
        assert!(
            *p >= c - 1e-6 && *p <= c * worst + 1e-6,
            "pyramid {p} vs cone {c}"
        );
    }
    assert!(pyramid.max_cone_violation_n < 1e-6);
}

/// A random grasp: contacts on a sphere around the centre, normals pointing
/// inward with some tilt, friction 0.3-1.0, a gravity-like load.
fn random_grasp() -> impl Strategy<Value = GraspProblem> {
    let contact = (
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
        (-0.3..0.3f64, -0.3..0.3f64, -0.3..0.3f64),
        0.03..0.08f64,
        0.3..1.0f64,
        prop::bool::ANY.prop_map(|right| if right { Hand::Right } else { Hand::Left }),
        prop::option::weighted(0.2, 2.0..25.0f64),
    )
        .prop_filter_map(
            "direction too short",
            |(d, tilt, radius, mu, hand, limit)| {
                let direction = Vector3::new(d.0, d.1, d.2);
                (direction.norm() > 0.2).then(|| {
                    let direction = direction.normalize();
                    let mut contact = Contact::new(
                        direction * radius,
                        -direction + Vector3::new(tilt.0, tilt.1, tilt.2),
                        mu,
                        hand,
                    );
                    contact.max_normal_force_n = limit;
                    contact
                })
            },
        );
    (
        prop::collection::vec(contact, 2..=88),
        (-5.0..5.0f64, -5.0..5.0f64, -10.0..0.0f64),
        (-0.05..0.05f64, -0.05..0.05f64, -0.05..0.05f64),
        0.0..0.5f64,
        prop::bool::ANY,
    )
        .prop_map(|(contacts, force, torque, min_n, min_max)| GraspProblem {
            contacts,
            object_centre_m: Vector3::zeros(),
            external_wrench: Wrench::new(
                Vector3::new(force.0, force.1, force.2),
                Vector3::new(torque.0, torque.1, torque.2),
            ),
            min_normal_force_n: min_n,
            max_normal_force_n: 25.0,
            objective: if min_max {
                Objective::MinMaxNormal
            } else {
                Objective::MinSumSquares
            },
            friction_model: FrictionModel::Cone,
        })
}

proptest! {
    // A fixed seed: every run (CI included) tries the same cases.
    #![proptest_config(ProptestConfig {
        cases: 96,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261224),
        ..ProptestConfig::default()
    })]

    #[test]
    fn solved_forces_are_in_equilibrium_inside_cones_and_bounds(problem in random_grasp()) {
        let allocation = ForceAllocator::solve_once(&problem, &AllocationConfig::default()).unwrap();
        if let AllocationOutcome::Solved(forces) = allocation.outcome {
            prop_assert!(forces.residual_force_n < 1e-6, "force residual {}", forces.residual_force_n);
            prop_assert!(forces.residual_torque_nm < 1e-6, "torque residual {}", forces.residual_torque_nm);
            // Solver tolerance: feasibility 1e-8 relative to forces of at most 25 N.
            prop_assert!(forces.max_cone_violation_n < 1e-6, "cone violation {}", forces.max_cone_violation_n);
            prop_assert!(forces.max_bound_violation_n < 1e-6, "bound violation {}", forces.max_bound_violation_n);
            for (i, contact) in problem.contacts.iter().enumerate() {
                let f = forces.contact_forces_n[i];
                let n = contact.inward_normal.normalize();
                let f_n = f.dot(&n);
                let f_t = (f - n * f_n).norm();
                prop_assert!(f_t <= contact.friction_coefficient * f_n + 1e-6);
                prop_assert!(f_n >= problem.min_normal_force_n - 1e-6);
                prop_assert!(f_n <= problem.contact_max_normal_force_n(i) + 1e-6);
            }
        }
    }
}

#[test]
fn most_random_grasps_are_solved() {
    // Guards the property test against a generator that only makes
    // infeasible problems (which would make it pass vacuously).
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let strategy = random_grasp();
    let mut solved = 0;
    let total = 40;
    for _ in 0..total {
        let problem = strategy.new_tree(&mut runner).unwrap().current();
        let allocation =
            ForceAllocator::solve_once(&problem, &AllocationConfig::default()).unwrap();
        if matches!(allocation.outcome, AllocationOutcome::Solved(_)) {
            solved += 1;
        }
    }
    assert!(
        solved * 2 > total,
        "only {solved} of {total} random grasps solved"
    );
}
