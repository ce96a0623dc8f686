//! Shared helpers of the simulator tests.
#![allow(dead_code)]

use std::path::PathBuf;

use handsight_robot::{Command, EePose, Hand, HandCommand, Robot};
use handsight_sim::{Catalogue, Scene, SimConfig, SimRobot};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

pub const DT_S: f64 = 0.01;

pub fn configs() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs")
}

pub fn catalogue() -> Catalogue {
    Catalogue::load(&configs().join("objects.toml")).unwrap()
}

pub fn scene_text(text: &str, config: &SimConfig) -> Scene {
    Scene::parse(text, "test.toml", &catalogue(), config.scene_area()).unwrap()
}

/// Hand orientation with fingers down and the palm facing `palm` (horizontal).
pub fn palm_facing(palm: Vector3<f64>) -> UnitQuaternion<f64> {
    let x = Vector3::new(0.0, 0.0, -1.0);
    let z = palm.normalize();
    let y = z.cross(&x);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(
        &[x, y, z],
    )))
}

pub fn go_to(
    robot: &mut SimRobot,
    targets: [(Vector3<f64>, UnitQuaternion<f64>); 2],
    seconds: f64,
) {
    let mut cmd = Command::hold();
    for (hand, (p, q)) in Hand::BOTH.into_iter().zip(targets) {
        cmd.hands[hand] = HandCommand::Pose(EePose::new(p, q));
    }
    run(robot, &cmd, seconds);
}

pub fn run(robot: &mut SimRobot, cmd: &Command, seconds: f64) {
    robot.command(cmd).unwrap();
    for _ in 0..(seconds / DT_S).round() as usize {
        robot.step(DT_S).unwrap();
    }
}
