//! The simulator's speed: 2 s of simulated time (200 frames at 100 Hz) with
//! two hands sweeping the table, for 0 to 20 scattered objects. Real-time
//! factor = 2 s / the time per iteration. Each iteration starts from the
//! scene settled for 3 s (not timed).

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use handsight_robot::{Command, HandCommand, Robot, Twist};
use handsight_sim::{Catalogue, Scene, SimConfig, SimRobot};
use nalgebra::Vector3;

const FRAMES: usize = 200;
const DT_S: f64 = 0.01;
const SETTLE_FRAMES: usize = 300;

fn scene(count: usize, catalogue: &Catalogue, config: &SimConfig) -> Scene {
    let text = format!("[scatter]\nseed = 7\ncount = {count}\nmin_gap_m = 0.03\n");
    Scene::parse(&text, "bench", catalogue, config.scene_area()).unwrap()
}

/// Both hands sweep forward and back across the table (0.15 m/s, turning
/// every second) and drift sideways, so they meet objects.
fn sweep(robot: &mut SimRobot) -> f64 {
    let mut checksum = 0.0;
    for i in 0..FRAMES {
        if i % 100 == 0 {
            let forward = if (i / 100) % 2 == 0 { 0.15 } else { -0.15 };
            let mut cmd = Command::hold();
            cmd.hands.left = HandCommand::Twist(Twist::new(
                Vector3::new(forward, -0.03, 0.0),
                Vector3::zeros(),
            ));
            cmd.hands.right = HandCommand::Twist(Twist::new(
                Vector3::new(forward, 0.03, 0.0),
                Vector3::zeros(),
            ));
            robot.command(&cmd).unwrap();
        }
        robot.step(DT_S).unwrap();
        let obs = robot.observe().unwrap();
        checksum += obs.hands.left.skin.cells[0].proximity_raw;
    }
    checksum
}

/// A mission starts from a settled scene: objects at rest sleep until a
/// hand touches them.
fn settled(config: &SimConfig, scene: &Scene) -> SimRobot {
    let mut robot = SimRobot::new(config.clone(), scene).unwrap();
    for _ in 0..SETTLE_FRAMES {
        robot.step(DT_S).unwrap();
    }
    robot
}

fn bench(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs");
    let catalogue = Catalogue::load(&dir.join("objects.toml")).unwrap();
    let config = SimConfig::load(&dir.join("sim.toml")).unwrap();
    // The machine is shared, so wall time includes waiting for a core; the
    // thread's scheduler statistics give the CPU time actually spent.
    let on_cpu_ns = || {
        std::fs::read_to_string("/proc/thread-self/schedstat")
            .ok()
            .and_then(|s| s.split_whitespace().next()?.parse::<u64>().ok())
    };
    let runs = 5;
    for count in [0, 5, 10, 20] {
        let s = scene(count, &catalogue, &config);
        let mut cpu_ns = 0u64;
        let mut wall_s = 0.0;
        for _ in 0..runs {
            let mut robot = settled(&config, &s);
            let (cpu0, wall0) = (on_cpu_ns(), std::time::Instant::now());
            black_box(sweep(&mut robot));
            wall_s += wall0.elapsed().as_secs_f64();
            if let (Some(a), Some(b)) = (cpu0, on_cpu_ns()) {
                cpu_ns += b - a;
            }
        }
        let simulated_s = runs as f64 * FRAMES as f64 * DT_S;
        eprintln!(
            "{count:2} objects: real-time factor {:.1}x on-CPU ({:.2} ms CPU per 2 s), {:.1}x wall",
            simulated_s / (cpu_ns as f64 * 1e-9),
            cpu_ns as f64 * 1e-6 / runs as f64,
            simulated_s / wall_s
        );
    }

    let mut group = c.benchmark_group("sim_2s_two_hands_sweeping");
    group.sample_size(10);
    for count in [0, 5, 10, 20] {
        let s = scene(count, &catalogue, &config);
        group.bench_function(format!("{count}_objects"), |b| {
            b.iter_batched(
                || settled(&config, &s),
                |mut robot| black_box(sweep(&mut robot)),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
