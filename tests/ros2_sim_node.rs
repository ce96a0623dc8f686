//! `handsight sim-node` in its own process, driven by `Ros2Robot` in this
//! one over DDS on loopback: the simulated hand follows a twist command,
//! the skin and wrist sensors arrive in the declared layout, bad arguments
//! are refused, and killing the node makes the robot report stale sensors.
//! Own ROS domain ids (44, 45), every wait bounded.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command as Process, Stdio};
use std::time::{Duration, Instant};

use handsight_bridge::ros2::{Ros2Config, Ros2Robot};
use handsight_robot::{Command, HandCommand, Robot, RobotError, Twist};
use nalgebra::Vector3;

/// The node process, killed when dropped so a failing test leaves nothing.
struct SimNode(Child);

impl SimNode {
    fn start(domain_id: u16, scene: &str) -> Self {
        let mut child = Process::new(env!("CARGO_BIN_EXE_handsight"))
            .args(["sim-node", scene, "--duration-s", "60"])
            .args(["--domain-id", &domain_id.to_string()])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start sim-node");
        let mut first = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut first)
            .unwrap();
        assert!(
            first.starts_with("sim-node: serving")
                && first.contains(&format!("domain {domain_id}")),
            "{first}"
        );
        Self(child)
    }
}

impl Drop for SimNode {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn config(domain_id: u16) -> Ros2Config {
    let mut c = Ros2Config {
        domain_id: Some(domain_id),
        ..Ros2Config::default()
    };
    c.watchdog.startup_timeout_s = 30.0;
    // Generous ages: a loaded CI machine may stall a process for a while;
    // staleness is still caught within a second.
    for age in [
        &mut c.watchdog.wrench_max_age_ms,
        &mut c.watchdog.pose_max_age_ms,
        &mut c.watchdog.twist_max_age_ms,
        &mut c.watchdog.skin_max_age_ms,
    ] {
        *age = 500.0;
    }
    c
}

#[test]
fn the_simulated_hand_follows_a_twist_over_dds_and_a_killed_node_goes_stale() {
    let mut node = SimNode::start(44, "configs/scenes/push_can.toml");
    let mut robot = Ros2Robot::connect(config(44)).expect("the sim-node's sensors arrive");
    let first = robot.observe().unwrap();
    first.validate(44).unwrap();
    // The simulated hands' start poses and their weight on the wrist.
    assert!((first.hands.left.pose.position_m.y - 0.2).abs() < 0.01);
    assert!(first.hands.left.wrist_wrench.force.norm() > 1.0);

    let mut cmd = Command::hold();
    cmd.hands.left = HandCommand::Twist(Twist::new(Vector3::new(0.0, 0.05, 0.0), Vector3::zeros()));
    let deadline = Instant::now() + Duration::from_secs(15);
    let mut last = first.clone();
    while Instant::now() < deadline {
        robot.command(&cmd).unwrap();
        robot.step(0.01).unwrap();
        last = robot.observe().unwrap();
        if last.hands.left.pose.position_m.y - first.hands.left.pose.position_m.y > 0.015 {
            break;
        }
    }
    let moved = last.hands.left.pose.position_m.y - first.hands.left.pose.position_m.y;
    assert!(moved > 0.015, "left hand moved {moved} m");
    let right = (last.hands.right.pose.position_m - first.hands.right.pose.position_m).norm();
    assert!(right < 0.005, "the held right hand moved {right} m");
    assert!(
        last.hands.left.twist.linear.y > 0.01,
        "{:?}",
        last.hands.left.twist
    );
    assert_eq!(robot.rejections().rejected(), 0, "{:?}", robot.rejections());

    node.0.kill().unwrap();
    node.0.wait().unwrap();
    let deadline = Instant::now() + Duration::from_secs(5);
    let err = loop {
        match robot.observe() {
            Err(e) => break e,
            Ok(_) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(5)),
            Ok(_) => panic!("sensors still fresh 5 s after the node was killed"),
        }
    };
    assert!(matches!(err, RobotError::Stale { .. }), "{err}");
    assert!(err.to_string().contains("stale"), "{err}");
}

#[test]
fn sim_node_refuses_bad_arguments_and_connecting_to_nothing_times_out() {
    let out = Process::new(env!("CARGO_BIN_EXE_handsight"))
        .args(["sim-node", "configs/scenes/push_can.toml", "--rate-hz", "5"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--rate-hz") && err.contains("[10, 1000]"),
        "{err}"
    );

    let dir = std::env::temp_dir().join(format!("handsight-ros2-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad_ros2.toml");
    std::fs::write(&bad, "[ros2]\nsensor_depth = 0\n").unwrap();
    let out = Process::new(env!("CARGO_BIN_EXE_handsight"))
        .args(["sim-node", "configs/scenes/push_can.toml", "--ros2"])
        .arg(&bad)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("ros2.sensor_depth") && err.contains("[1, 1000]"),
        "{err}"
    );

    // Nobody serves domain 45: connecting gives up at its deadline, naming
    // every sensor stream.
    let mut c = config(45);
    c.watchdog.startup_timeout_s = 1.5;
    let t0 = Instant::now();
    let err = match Ros2Robot::connect(c) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("connected to nobody"),
    };
    assert!(t0.elapsed() < Duration::from_secs(10));
    assert!(
        err.contains("/left/wrench") && err.contains("/right/skin/raw"),
        "{err}"
    );
}
