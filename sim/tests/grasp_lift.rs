//! Two hands squeezing a 300 g box: enough normal force lifts and holds it,
//! too little lets it slip.

mod common;

use common::*;
use handsight_robot::{Command, Hand, HandCommand, Robot, Twist};
use handsight_sim::{ObjectShape, Placement, Scene, SimConfig, SimRobot, WeightClass};
use nalgebra::Vector3;

const HALF_WIDTH_M: f64 = 0.04;
const PALM_OFFSET_M: f64 = 0.015;

/// Squeezes with about `force_n` per hand (set-point pressed `force / k` into
/// the box), lifts 10 cm at 5 cm/s, holds 2 s; returns how far the box rose
/// and the mean normal force the hands really applied while holding.
fn squeeze_lift(force_n: f64) -> (f64, f64) {
    let config = SimConfig::with_seed(5);
    let scene = Scene {
        placements: vec![Placement {
            name: "test_box_300g".into(),
            weight: WeightClass::Heavy,
            mass_kg: 0.3,
            shape: ObjectShape::Box {
                size_m: [0.08, 2.0 * HALF_WIDTH_M, 0.1],
            },
            friction: 0.5,
            position_m: [0.3, 0.0],
            yaw_rad: 0.0,
        }],
    };
    let k = config.hands.stiffness_n_per_m;
    let mut robot = SimRobot::new(config, &scene).unwrap();
    let left_q = palm_facing(Vector3::new(0.0, -1.0, 0.0));
    let right_q = palm_facing(Vector3::new(0.0, 1.0, 0.0));
    let at = |y: f64| Vector3::new(0.3, y, 0.065);
    let clear = HALF_WIDTH_M + PALM_OFFSET_M + 0.02;
    go_to(
        &mut robot,
        [(at(clear), left_q), (at(-clear), right_q)],
        2.5,
    );
    let press = HALF_WIDTH_M + PALM_OFFSET_M - force_n / k;
    go_to(
        &mut robot,
        [(at(press), left_q), (at(-press), right_q)],
        1.0,
    );
    let start_z = robot.ground_truth().objects[0].pose.translation.z;
    let mut up = Command::hold();
    let lift = Twist::new(Vector3::new(0.0, 0.0, 0.05), Vector3::zeros());
    up.hands.left = HandCommand::Twist(lift);
    up.hands.right = HandCommand::Twist(lift);
    run(&mut robot, &up, 2.0);
    robot.command(&Command::hold()).unwrap();
    let mut held = 0.0;
    let steps = 200;
    for _ in 0..steps {
        robot.step(DT_S).unwrap();
        let t = robot.ground_truth();
        held += t.hand_contacts_n[Hand::Left]
            .iter()
            .map(|(_, f)| f)
            .sum::<f64>();
    }
    let rise = robot.ground_truth().objects[0].pose.translation.z - start_z;
    (rise, held / steps as f64)
}

#[test]
fn enough_squeeze_lifts_300g_10cm_and_holds_it_2s_too_little_slips() {
    let (rise, held) = squeeze_lift(8.0);
    eprintln!("8 N squeeze: rose {rise} m, holding with {held} N");
    assert!(rise > 0.09, "with 8 N per hand the box rose only {rise} m");
    assert!(held > 4.0, "normal force while holding {held} N");
    let (rise, held) = squeeze_lift(0.8);
    eprintln!("0.8 N squeeze: rose {rise} m, holding with {held} N");
    assert!(
        rise < 0.03,
        "with 0.8 N per hand the box still rose {rise} m"
    );
}
