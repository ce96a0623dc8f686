//! Grasp fixtures shared by the control tests and benches.
#![allow(dead_code)]

use handsight_control::{Contact, FrictionModel, GraspProblem, Objective};
use handsight_robot::{Hand, Wrench};
use nalgebra::Vector3;

/// Two fingers squeezing along x at +-r, gravity along -z.
pub fn antipodal(weight_n: f64, mu: f64) -> GraspProblem {
    let r = 0.04;
    GraspProblem {
        contacts: vec![
            Contact::new(
                Vector3::new(r, 0.0, 0.0),
                Vector3::new(-1.0, 0.0, 0.0),
                mu,
                Hand::Right,
            ),
            Contact::new(
                Vector3::new(-r, 0.0, 0.0),
                Vector3::new(1.0, 0.0, 0.0),
                mu,
                Hand::Left,
            ),
        ],
        object_centre_m: Vector3::zeros(),
        external_wrench: Wrench::new(Vector3::new(0.0, 0.0, -weight_n), Vector3::zeros()),
        min_normal_force_n: 0.0,
        max_normal_force_n: 25.0,
        objective: Objective::MinSumSquares,
        friction_model: FrictionModel::Cone,
    }
}

/// `n` contacts spread over two hands on a 6 cm box: half on the +x face
/// (right hand), half on the -x face (left hand), in a deterministic grid, holding
/// a 300 g object with a small off-centre torque.
pub fn two_hand_box(n: usize) -> GraspProblem {
    let half = 0.03;
    let mut contacts = Vec::with_capacity(n);
    for i in 0..n {
        let side = if i % 2 == 0 { 1.0 } else { -1.0 };
        let j = (i / 2) as f64;
        let y = -0.02 + 0.04 * ((j * 0.618).fract());
        let z = -0.02 + 0.04 * ((j * 0.382 + 0.1).fract());
        contacts.push(Contact::new(
            Vector3::new(side * half, y, z),
            Vector3::new(-side, 0.0, 0.0),
            0.5,
            if side > 0.0 { Hand::Right } else { Hand::Left },
        ));
    }
    GraspProblem {
        contacts,
        object_centre_m: Vector3::zeros(),
        external_wrench: Wrench::new(
            Vector3::new(0.0, 0.0, -1.5 * 0.3 * 9.81),
            Vector3::new(0.0, 0.0, 0.002),
        ),
        min_normal_force_n: 0.0,
        max_normal_force_n: 25.0,
        objective: Objective::MinSumSquares,
        friction_model: FrictionModel::Cone,
    }
}
