//! `Ros2Robot` against a `RobotNode` serving a `DummyRobot`, over real DDS
//! on this machine (multicast discovery on loopback), in one process. Each
//! test has its own ROS domain id so they cannot hear one another, and
//! every wait has a deadline.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use handsight_bridge::ros2::{RobotNode, Ros2Config, Ros2Robot};
use handsight_robot::{
    Command, DummyRobot, EePose, HandCommand, PerHand, Robot, RobotError, SkinLayout, Twist,
};
use nalgebra::{UnitQuaternion, Vector3};

fn config(domain_id: u16) -> Ros2Config {
    let mut c = Ros2Config {
        domain_id: Some(domain_id),
        ..Ros2Config::default()
    };
    c.watchdog.startup_timeout_s = 20.0;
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

fn start_poses() -> PerHand<EePose> {
    PerHand::new(
        EePose::new(Vector3::new(0.1, 0.2, 0.1), UnitQuaternion::identity()),
        EePose::new(Vector3::new(0.1, -0.2, 0.1), UnitQuaternion::identity()),
    )
}

/// A node serving `robot` at 100 Hz on a thread until `stop` is set (or
/// 60 s pass), then returning the node's command counters.
struct ServedRobot {
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<(u64, u64)>>,
    latest_command: Arc<Mutex<Command>>,
}

impl ServedRobot {
    fn start(config: Ros2Config, robot: DummyRobot) -> Self {
        let stop = Arc::new(AtomicBool::new(false));
        let latest_command = Arc::new(Mutex::new(Command::hold()));
        let (s, l) = (stop.clone(), latest_command.clone());
        let handle = std::thread::spawn(move || {
            let mut node = RobotNode::new(config, robot).expect("node starts");
            let deadline = Instant::now() + Duration::from_secs(60);
            while !s.load(Ordering::Relaxed) && Instant::now() < deadline {
                node.cycle(0.01).expect("cycle");
                *l.lock().unwrap() = node.current_command();
                std::thread::sleep(Duration::from_millis(10));
            }
            (node.commands_taken(), node.rejections().rejected())
        });
        Self {
            stop,
            handle: Some(handle),
            latest_command,
        }
    }

    fn stop(&mut self) -> (u64, u64) {
        self.stop.store(true, Ordering::Relaxed);
        self.handle.take().unwrap().join().unwrap()
    }
}

impl Drop for ServedRobot {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

fn dummy() -> DummyRobot {
    DummyRobot::new(SkinLayout::tomm_hand(), start_poses())
}

#[test]
fn twist_commands_move_the_served_hand_and_stale_sensors_stop_the_mission() {
    let mut served = ServedRobot::start(config(41), dummy());
    let mut robot = Ros2Robot::connect(config(41)).expect("sensors arrive");
    let first = robot.observe().unwrap();
    first.validate(44).unwrap();
    assert!((first.hands.left.pose.position_m - start_poses().left.position_m).norm() < 1e-12);
    assert_eq!(first.hands.right.skin.cells.len(), 44);

    let mut cmd = Command::hold();
    cmd.hands.left = HandCommand::Twist(Twist::new(Vector3::new(0.2, 0.0, 0.0), Vector3::zeros()));
    let deadline = Instant::now() + Duration::from_secs(10);
    let moved = loop {
        robot.command(&cmd).unwrap();
        robot.step(0.01).unwrap();
        let obs = robot.observe().unwrap();
        let dx = obs.hands.left.pose.position_m.x - first.hands.left.pose.position_m.x;
        if dx > 0.02 || Instant::now() > deadline {
            break obs;
        }
    };
    assert!(
        moved.hands.left.pose.position_m.x - first.hands.left.pose.position_m.x > 0.02,
        "the left hand did not move: {:?}",
        moved.hands.left.pose
    );
    assert!((moved.hands.left.twist.linear.x - 0.2).abs() < 1e-12);
    assert_eq!(
        moved.hands.right.pose.position_m, first.hands.right.pose.position_m,
        "the right hand held"
    );
    assert_eq!(robot.rejections().rejected(), 0, "{:?}", robot.rejections());

    // The node goes away: within the watchdog age observing fails, naming
    // the stream, and the bridge has commanded a stop.
    let (taken, refused) = served.stop();
    assert!(taken > 10, "{taken} commands taken");
    assert_eq!(refused, 0);
    let deadline = Instant::now() + Duration::from_secs(5);
    let err = loop {
        match robot.observe() {
            Err(e) => break e,
            Ok(_) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(5)),
            Ok(_) => panic!("still fresh 5 s after the node stopped"),
        }
    };
    match &err {
        RobotError::Stale {
            what, max_age_ms, ..
        } => {
            assert!(
                what.starts_with("/left/") || what.starts_with("/right/"),
                "{err}"
            );
            assert_eq!(*max_age_ms, 500.0);
        }
        other => panic!("expected Stale, got {other}"),
    }
    assert!(robot.observe().is_err(), "stays stale");
}

#[test]
fn the_node_holds_a_hand_whose_commands_stop() {
    let mut served = ServedRobot::start(config(42), dummy());
    let mut robot = Ros2Robot::connect(config(42)).expect("sensors arrive");
    let mut cmd = Command::hold();
    let twist = Twist::new(Vector3::new(0.0, 0.1, 0.0), Vector3::zeros());
    cmd.hands.right = HandCommand::Twist(twist);
    let deadline = Instant::now() + Duration::from_secs(10);
    let right_of = |served: &ServedRobot| served.latest_command.lock().unwrap().hands.right;
    while right_of(&served) != cmd.hands.right && Instant::now() < deadline {
        robot.command(&cmd).unwrap();
        robot.step(0.01).unwrap();
    }
    assert_eq!(right_of(&served), HandCommand::Twist(twist));
    // A hold goes on the wire as a zero twist.
    assert_eq!(
        served.latest_command.lock().unwrap().hands.left,
        HandCommand::Twist(Twist::zero())
    );
    // No more commands: after command_max_age_ms (200) the node holds.
    let deadline = Instant::now() + Duration::from_secs(5);
    while *served.latest_command.lock().unwrap() != Command::hold() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(*served.latest_command.lock().unwrap(), Command::hold());
    drop(robot);
    served.stop();
}

#[test]
fn nan_wrong_frames_and_wrong_skin_sizes_are_refused_and_counted() {
    // The node's robot reads NaN on the left wrist, its skin layout has
    // one cell fewer than the declared one, and it names the right hand's
    // frame differently from what the mission expects.
    let mut layout = SkinLayout::tomm_hand();
    layout.cells.pop();
    let mut bad_robot = DummyRobot::new(layout, start_poses());
    bad_robot.sensors.hands.left.wrist_wrench.force.y = f64::NAN;
    let mut node_config = config(43);
    node_config.hands.right.hand_frame = "r_hand".into();
    let mut served = ServedRobot::start(node_config, bad_robot);

    let mut mission_config = config(43);
    mission_config.watchdog.startup_timeout_s = 4.0;
    let err = match Ros2Robot::connect(mission_config.clone()) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("connected to a robot whose sensors are all refused"),
    };
    for topic in [
        "/left/wrench",
        "/left/skin/raw",
        "/right/wrench",
        "/right/skin/raw",
    ] {
        assert!(err.contains(topic), "{topic} not named in: {err}");
    }
    assert!(!err.contains("/left/ee_pose"), "{err}");

    let mut robot = Ros2Robot::open(mission_config, SkinLayout::tomm_hand()).unwrap();
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        let _ = robot.observe();
        let r = robot.rejections();
        if (r.non_finite > 5 && r.wrong_size > 5 && r.wrong_frame > 5) || Instant::now() > deadline
        {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let r = robot.rejections().clone();
    assert!(r.non_finite > 5, "{r:?}");
    assert!(r.wrong_size > 5, "{r:?}");
    assert!(r.wrong_frame > 5, "{r:?}");
    assert!(r.accepted > 5, "poses and twists still pass: {r:?}");
    // The wrench stream is stale because its messages are refused: the
    // error says so.
    let e = robot.observe().unwrap_err();
    assert!(matches!(e, RobotError::Stale { .. }), "{e}");
    let e = e.to_string();
    assert!(
        e.contains("/left/wrench") && e.contains("refused") && e.contains("NaN"),
        "{e}"
    );
    served.stop();
}
