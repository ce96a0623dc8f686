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
    Scene::parse(&text, "bench", catalogue, config.world.workspace_bounds_m()).unwrap()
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

fn bench(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs");
    let catalogue = Catalogue::load(&dir.join("objects.toml")).unwrap();
    let config = SimConfig::load(&dir.join("sim.toml")).unwrap();
    let mut group = c.benchmark_group("sim_2s_two_hands_sweeping");
    group.sample_size(10);
    for count in [0, 5, 10, 20] {
        let s = scene(count, &catalogue, &config);
        group.bench_function(format!("{count}_objects"), |b| {
            b.iter_batched(
                || {
                    // A mission starts from a settled scene: objects at rest
                    // sleep until a hand touches them.
                    let mut robot = SimRobot::new(config.clone(), &s).unwrap();
                    for _ in 0..SETTLE_FRAMES {
                        robot.step(DT_S).unwrap();
                    }
                    robot
                },
                |mut robot| black_box(sweep(&mut robot)),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
