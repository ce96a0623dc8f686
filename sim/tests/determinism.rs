//! One seed gives one run, bit for bit; another seed gives another.

mod common;

use common::*;
use handsight_robot::{Command, HandCommand, Robot, Twist};
use handsight_sim::{Scene, SimConfig, SimRobot};
use nalgebra::Vector3;

fn record(seed: u64) -> Vec<String> {
    let config = SimConfig::with_seed(seed);
    let scene = Scene::load(
        &configs().join("scenes/push_can.toml"),
        &catalogue(),
        config.scene_area(),
    )
    .unwrap();
    let mut robot = SimRobot::new(config, &scene).unwrap();
    let mut cmd = Command::hold();
    cmd.hands.left = HandCommand::Twist(Twist::new(Vector3::new(0.08, 0.0, 0.0), Vector3::zeros()));
    cmd.hands.right = HandCommand::Twist(Twist::new(
        Vector3::new(0.05, 0.02, 0.0),
        Vector3::new(0.0, 0.0, 0.3),
    ));
    robot.command(&cmd).unwrap();
    let mut frames = Vec::new();
    for _ in 0..250 {
        robot.step(DT_S).unwrap();
        let obs = robot.observe().unwrap();
        // Debug prints each f64 in its shortest round-trip form: equal text
        // is equal bits.
        frames.push(format!("{obs:?} {:?}", robot.ground_truth().objects));
    }
    frames
}

#[test]
fn the_same_seed_twice_gives_identical_frames() {
    let a = record(11);
    let b = record(11);
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!(x == y, "frame {i} differs");
    }
    let c = record(12);
    assert_ne!(a.last(), c.last(), "a different seed gave the same noise");
}
