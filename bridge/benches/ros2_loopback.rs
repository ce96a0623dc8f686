//! ROS 2 bridge latency and CPU cost on loopback, two processes: this
//! process is the mission side (`Ros2Robot`); it re-runs itself as the
//! robot side (`RobotNode` serving a `DummyRobot` at 100 Hz), so the
//! figures are the bridge's and DDS's, not the simulator's.
//!
//! Latencies are one-shot events, so this is a plain timing program
//! (`harness = false`) printing median and p99 rather than a criterion
//! bench. Run: `cargo bench -p handsight-bridge --bench ros2_loopback`.
//! Domain 59 (override with `ROS_DOMAIN_ID`).

use std::process::{Child, Command as Process, Stdio};
use std::time::{Duration, Instant};

use handsight_bridge::ros2::{RobotNode, Ros2Config, Ros2Robot};
use handsight_robot::{
    Command, DummyRobot, EePose, HandCommand, PerHand, Robot, SkinLayout, Twist,
};
use nalgebra::{UnitQuaternion, Vector3};

const NODE_ENV: &str = "HANDSIGHT_ROS2_BENCH_NODE";
const NODE_SECONDS: u64 = 120;

fn config() -> Ros2Config {
    let domain_id = std::env::var("ROS_DOMAIN_ID")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(59);
    let mut c = Ros2Config {
        domain_id: Some(domain_id),
        ..Ros2Config::default()
    };
    c.watchdog.startup_timeout_s = 30.0;
    c
}

/// The robot side: a dummy robot served at 100 Hz for at most NODE_SECONDS.
fn serve() {
    let start = PerHand::new(
        EePose::new(Vector3::new(0.1, 0.2, 0.1), UnitQuaternion::identity()),
        EePose::new(Vector3::new(0.1, -0.2, 0.1), UnitQuaternion::identity()),
    );
    let robot = DummyRobot::new(SkinLayout::tomm_hand(), start);
    let mut node = RobotNode::new(config(), robot).expect("node");
    let period = Duration::from_millis(10);
    let t0 = Instant::now();
    let mut next = t0 + period;
    while t0.elapsed() < Duration::from_secs(NODE_SECONDS) {
        let now = Instant::now();
        if next > now {
            std::thread::sleep(next - now);
        }
        node.cycle(0.01).expect("cycle");
        next += period;
    }
}

/// CPU seconds (user + system) of process `pid` so far, from /proc.
fn cpu_s(pid: &str) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    // Fields after the parenthesised command name; utime and stime are the
    // 14th and 15th fields of the line, in clock ticks (100 per second).
    let rest = stat.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

fn report(what: &str, mut v: Vec<f64>) {
    v.sort_by(f64::total_cmp);
    println!(
        "{what}: median {:.2} ms, p99 {:.2} ms, max {:.2} ms (n = {})",
        percentile(&v, 0.5),
        percentile(&v, 0.99),
        v[v.len() - 1],
        v.len()
    );
}

/// Publishes 200 twist commands 20 ms apart and returns, for each, the
/// time from its stamp to its arrival at a separate DDS participant.
fn command_transport_ms(robot: &mut Ros2Robot) -> Vec<f64> {
    use handsight_bridge::mcap::msgs::geometry_msgs::TwistStamped;
    use handsight_bridge::ros2::{command_qos, type_name, wall_stamp_ns};
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;

    let c = config();
    let done = Arc::new(AtomicBool::new(false));
    let (ready_tx, ready_rx) = std::sync::mpsc::channel();
    let flag = done.clone();
    let listener = std::thread::spawn(move || {
        let context = ros2_client::Context::with_options(
            ros2_client::ContextOptions::new().domain_id(c.domain_id.unwrap_or(0)),
        )
        .unwrap();
        let mut node = context
            .new_node(
                ros2_client::NodeName::new("/", "bench_listener").unwrap(),
                ros2_client::NodeOptions::new().enable_rosout(false),
            )
            .unwrap();
        let qos = command_qos(10);
        let topic = node
            .create_topic(
                &ros2_client::Name::parse(&c.hands.left.cmd_twist_topic).unwrap(),
                type_name::<TwistStamped>(),
                &qos,
            )
            .unwrap();
        let sub = node
            .create_subscription::<TwistStamped>(&topic, Some(qos))
            .unwrap();
        ready_tx.send(()).unwrap();
        let mut out = Vec::new();
        while !flag.load(Ordering::Relaxed) {
            while let Ok(Some((m, _))) = sub.take() {
                if m.twist.linear.z != 0.0 {
                    out.push((wall_stamp_ns() as f64 - m.header.stamp.as_nanos() as f64) / 1e6);
                }
            }
            std::thread::sleep(Duration::from_micros(100));
        }
        out
    });
    ready_rx.recv().unwrap();
    std::thread::sleep(Duration::from_secs(2)); // discovery
    let mut cmd = Command::hold();
    for _ in 0..200 {
        cmd.hands.left =
            HandCommand::Twist(Twist::new(Vector3::new(0.0, 0.0, 1e-6), Vector3::zeros()));
        robot.command(&cmd).unwrap();
        std::thread::sleep(Duration::from_millis(20));
    }
    robot.command(&Command::hold()).unwrap();
    std::thread::sleep(Duration::from_millis(100));
    done.store(true, Ordering::Relaxed);
    listener.join().unwrap()
}

struct Node(Child);

impl Drop for Node {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn main() {
    if std::env::var_os(NODE_ENV).is_some() {
        serve();
        return;
    }
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let exe = std::env::current_exe().expect("own path");
    let node = Node(
        Process::new(exe)
            .env(NODE_ENV, "1")
            .stdout(Stdio::null())
            .spawn()
            .expect("robot side starts"),
    );
    let node_pid = node.0.id().to_string();
    let mut robot = Ros2Robot::connect(config()).expect("sensors arrive");

    // 1. Sensor to observation: polling every 1 ms, the time from a
    //    sample's stamp (the robot side's clock, the same machine) to its
    //    acceptance by observe.
    robot.record_sensor_latencies();
    let until = Instant::now() + Duration::from_secs(5);
    while Instant::now() < until {
        robot.observe().expect("fresh");
        std::thread::sleep(Duration::from_millis(1));
    }
    report(
        "sensor -> observation (1 ms polling)",
        robot.take_sensor_latencies_ms(),
    );

    // 2. Command to observed motion: hands at rest, publish a twist, poll
    //    observe every 0.2 ms until the pose moves. Includes waiting for
    //    the robot's next 100 Hz cycle (up to 10 ms), as on a real robot.
    let mut latencies = Vec::new();
    for trial in 0..200 {
        robot.command(&Command::hold()).unwrap();
        // Each trial starts right after motion was seen, i.e. just after
        // the robot's cycle: a trial-dependent wait sweeps the phase of the
        // command against the robot's 10 ms cycle over the whole period,
        // as an unsynchronised mission meets it.
        let phase_us = (trial as u64 * 3_700) % 10_000;
        std::thread::sleep(Duration::from_millis(40) + Duration::from_micros(phase_us));
        let p0 = robot.observe().unwrap().hands.left.pose.position_m;
        let sign = if trial % 2 == 0 { 1.0 } else { -1.0 };
        let mut cmd = Command::hold();
        cmd.hands.left = HandCommand::Twist(Twist::new(
            Vector3::new(sign * 0.1, 0.0, 0.0),
            Vector3::zeros(),
        ));
        let t0 = Instant::now();
        robot.command(&cmd).unwrap();
        loop {
            let p = robot.observe().unwrap().hands.left.pose.position_m;
            if (p - p0).norm() > 1e-9 {
                latencies.push(t0.elapsed().as_secs_f64() * 1e3);
                break;
            }
            if t0.elapsed() > Duration::from_secs(2) {
                panic!("no motion 2 s after a command");
            }
            std::thread::sleep(Duration::from_micros(200));
        }
    }
    robot.command(&Command::hold()).unwrap();
    report("command -> observed motion", latencies);

    // 2b. Command transport alone: a second participant in this process
    //     takes the reliable twist commands, polling every 0.1 ms.
    let transport = command_transport_ms(&mut robot);
    report("command publish -> taken by another participant", transport);

    // 3. CPU at 100 Hz, both hands: observe, command both hands, step.
    //    What queued while nobody observed is taken first, unrecorded.
    robot.observe().expect("fresh");
    robot.record_sensor_latencies();
    let seconds = 20.0;
    let (mine0, node0) = (cpu_s("self"), cpu_s(&node_pid));
    let t0 = Instant::now();
    let mut cmd = Command::hold();
    let mut k = 0u64;
    while t0.elapsed().as_secs_f64() < seconds {
        robot.observe().expect("fresh");
        let s = if (k / 50).is_multiple_of(2) {
            0.02
        } else {
            -0.02
        };
        let t = Twist::new(Vector3::new(s, 0.0, 0.0), Vector3::zeros());
        cmd.hands.left = HandCommand::Twist(t);
        cmd.hands.right = HandCommand::Twist(t);
        robot.command(&cmd).unwrap();
        robot.step(0.01).unwrap();
        k += 1;
    }
    let wall = t0.elapsed().as_secs_f64();
    let (mine, theirs) = (cpu_s("self") - mine0, cpu_s(&node_pid) - node0);
    report(
        "sensor age at observation (100 Hz mission cycle)",
        robot.take_sensor_latencies_ms(),
    );
    println!(
        "CPU at 100 Hz, both hands, {k} cycles in {wall:.1} s: mission side (Ros2Robot) {:.1} % of one core, robot side (RobotNode + DummyRobot) {:.1} %",
        100.0 * mine / wall,
        100.0 * theirs / wall
    );
    let r = robot.rejections();
    println!("messages accepted {}, refused {}", r.accepted, r.rejected());
}
