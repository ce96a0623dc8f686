//! The simulator refuses bad input through the `Robot` trait with clear
//! errors, and its frames pass the boundary's validation.

mod common;

use common::*;
use handsight_robot::{Command, EePose, Hand, HandCommand, Robot, RobotError};
use handsight_sim::{Scene, SimConfig, SimRobot};
use nalgebra::{UnitQuaternion, Vector3};

#[test]
fn bad_steps_and_commands_are_refused_and_frames_validate() {
    let config = SimConfig::with_seed(4);
    let scene = Scene::load(
        &configs().join("scenes/retrieval_demo.toml"),
        &catalogue(),
        config.scene_area(),
    )
    .unwrap();
    let mut robot = SimRobot::new(config, &scene).unwrap();
    for dt in [0.0, -0.01, f64::NAN, 2.0] {
        let e = robot.step(dt).unwrap_err();
        assert!(
            matches!(e, RobotError::OutOfRange { .. }) && e.to_string().contains("(0, 1] s"),
            "{e}"
        );
    }
    let mut cmd = Command::hold();
    cmd.hands.right = HandCommand::Pose(EePose::new(
        Vector3::new(0.1, f64::NAN, 0.1),
        UnitQuaternion::identity(),
    ));
    let e = robot.command(&cmd).unwrap_err().to_string();
    assert!(e.contains("command.right.pose.y"), "{e}");
    assert!(robot
        .set_cell_dead(Hand::Left, 44, true)
        .unwrap_err()
        .to_string()
        .contains("[0, 43]"));
    // A set-point far outside the workspace is clamped, not an error.
    cmd.hands.right = HandCommand::Pose(EePose::new(
        Vector3::new(5.0, -5.0, -1.0),
        UnitQuaternion::identity(),
    ));
    robot.command(&cmd).unwrap();
    for _ in 0..300 {
        robot.step(DT_S).unwrap();
        robot.observe().unwrap().validate(44).unwrap();
    }
    let p = robot.hand_pose(Hand::Right).translation.vector;
    let margin = robot.config().hands.workspace_margin_m;
    assert!(
        p.x < 0.6 + margin + 0.01 && p.y > -0.4 - margin - 0.01 && p.z > -0.01,
        "hand at {p:?}"
    );
    let t = robot.time_s();
    assert!((t - 3.0).abs() < 1e-9, "{t}");
}
