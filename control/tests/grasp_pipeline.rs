//! The weight class sets the load, the allocation sets each hand's normal
//! force, and grasp closing brings each hand to it.

mod common;

use handsight_control::{
    AllocationOutcome, ClosingPhase, ControlConfig, ForceAllocator, GraspClosing, HandMeasurement,
    Objective, WeightClass,
};
use handsight_robot::Wrench;
use nalgebra::{UnitQuaternion, Vector3};

#[test]
fn both_hands_close_then_hold_the_allocated_normal_force() {
    let config = ControlConfig::default();
    let contacts = common::antipodal(0.0, 0.5).contacts;
    let problem = config.grasp_load.problem(
        contacts.clone(),
        Vector3::zeros(),
        WeightClass::Medium,
        -Vector3::z(),
        Objective::MinSumSquares,
    );
    let AllocationOutcome::Solved(forces) =
        ForceAllocator::solve_once(&problem, &config.force_allocation)
            .unwrap()
            .outcome
    else {
        panic!("the 300 g antipodal grasp is feasible");
    };
    // Each hand closes along its contact's inward normal onto a soft object
    // (1000 N/m) whose surface is 1 cm away.
    for contact in &contacts {
        let setpoint_n = forces
            .hands
            .iter()
            .find(|h| h.hand == contact.hand)
            .unwrap()
            .normal_force_n;
        let direction = contact.inward_normal.normalize();
        let mut closing = GraspClosing::new(config.grasp_closing.clone(), direction).unwrap();
        let mut travelled_m = 0.0;
        let mut force_n = 0.0;
        for _ in 0..3000 {
            force_n = 1000.0 * (travelled_m - 0.01_f64).max(0.0);
            let contact_wrench = Wrench::new(-direction * force_n, Vector3::zeros());
            let measurement = HandMeasurement {
                dt_s: 0.01,
                wrist_wrench: Some(
                    config
                        .grasp_closing
                        .admittance
                        .tool_gravity
                        .wrench_in_sensor(&UnitQuaternion::identity())
                        + contact_wrench,
                ),
                skin_wrench: Some(contact_wrench),
                world_from_hand: UnitQuaternion::identity(),
            };
            let step = closing.step(&measurement).unwrap();
            if step.phase == ClosingPhase::Regulating {
                closing.set_normal_force_setpoint_n(setpoint_n).unwrap();
            }
            travelled_m += step.twist.linear.dot(&direction) * 0.01;
        }
        assert_eq!(closing.phase(), ClosingPhase::Regulating);
        assert!(
            (force_n - setpoint_n).abs() < 1e-3,
            "{:?}: holds {force_n} N, allocated {setpoint_n} N",
            contact.hand
        );
    }
}
