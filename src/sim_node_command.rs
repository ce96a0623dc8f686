//! `handsight sim-node SCENE.toml`: the simulator served as a ROS 2 robot
//! node in wall-clock time. It publishes both hands' sensors at the given
//! rate (100 Hz by default) and obeys the command topics of the `[ros2]`
//! table (defaults when none is given), so a mission in another process or
//! on another machine drives it with `handsight run MISSION.toml --robot
//! ros2`. The domain is `ROS_DOMAIN_ID` unless `--domain-id` or the table
//! names one.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use clap::Args;
use handsight_bridge::ros2::{RobotNode, Ros2Config};
use handsight_sim::{Catalogue, Scene, SimConfig, SimRobot};

/// The most wall time one cycle simulates, s: the rest of a stall is
/// dropped, not simulated in one jump.
const MAX_STEP_S: f64 = 0.05;

/// Arguments of `handsight sim-node`.
#[derive(Args)]
pub struct SimNodeArgs {
    /// The scene file (TOML).
    scene: PathBuf,
    /// The object catalogue.
    #[arg(long, default_value = "configs/objects.toml")]
    catalogue: PathBuf,
    /// The simulator's parameters (default: built-in defaults).
    #[arg(long)]
    config: Option<PathBuf>,
    /// A TOML file whose `[ros2]` table sets topics, frames, QoS and the
    /// watchdog (e.g. the mission file); default: the built-in defaults.
    #[arg(long)]
    ros2: Option<PathBuf>,
    /// The DDS domain, overriding the table and `ROS_DOMAIN_ID`.
    #[arg(long)]
    domain_id: Option<u16>,
    /// Publishing and stepping rate, Hz, in [10, 1000]; a cycle that owes
    /// less than one physics step (2 ms by default) is skipped.
    #[arg(long, default_value_t = 100.0)]
    rate_hz: f64,
    /// Stop after this much wall time, s (default: run until killed).
    #[arg(long)]
    duration_s: Option<f64>,
}

/// Runs `handsight sim-node`; exit code 2 on any error.
pub fn run(args: SimNodeArgs) -> ExitCode {
    serve(&args).unwrap_or_else(|e| {
        eprintln!("error: {e:#}");
        ExitCode::from(2)
    })
}

/// The `[ros2]` table of `path` (any TOML file; other tables are ignored),
/// or the defaults when the file has none.
pub fn load_ros2_table(path: &std::path::Path) -> anyhow::Result<Ros2Config> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut doc: toml::Table = text
        .parse()
        .with_context(|| format!("parsing {}", path.display()))?;
    let config = match doc.remove("ros2") {
        Some(table) => table
            .try_into::<Ros2Config>()
            .with_context(|| format!("{}: [ros2]", path.display()))?,
        None => Ros2Config::default(),
    };
    config
        .validate()
        .with_context(|| format!("{}", path.display()))?;
    Ok(config)
}

fn serve(args: &SimNodeArgs) -> anyhow::Result<ExitCode> {
    if !(args.rate_hz.is_finite() && (10.0..=1000.0).contains(&args.rate_hz)) {
        bail!("--rate-hz is {}, allowed [10, 1000] Hz", args.rate_hz);
    }
    if let Some(d) = args.duration_s {
        if !(d.is_finite() && d > 0.0 && d <= 86_400.0) {
            bail!("--duration-s is {d}, allowed (0, 86400] s");
        }
    }
    let mut ros2 = match &args.ros2 {
        Some(p) => load_ros2_table(p)?,
        None => Ros2Config::default(),
    };
    if let Some(id) = args.domain_id {
        ros2.domain_id = Some(id);
    }
    ros2.validate()?;
    let domain_id = ros2.resolve_domain_id()?;
    let config = match &args.config {
        Some(p) => SimConfig::load(p)?,
        None => SimConfig::default(),
    };
    let catalogue = Catalogue::load(&args.catalogue)?;
    let scene = Scene::load(&args.scene, &catalogue, config.scene_area())?;
    let physics_dt_s = config.world.physics_dt_s;
    let robot = SimRobot::new(config, &scene)?;
    let objects = robot.object_count();
    let mut node = RobotNode::new(ros2, robot)?;
    node.publish_sensors()?;

    let period = Duration::from_secs_f64(1.0 / args.rate_hz);
    let start = Instant::now();
    let stop_at = args.duration_s.map(|d| start + Duration::from_secs_f64(d));
    println!(
        "sim-node: serving {} ({objects} objects) on ROS domain {domain_id} at {} Hz",
        args.scene.display(),
        args.rate_hz
    );
    std::io::stdout().flush().ok();

    // The simulator integrates whole physics steps, so each cycle simulates
    // the whole steps that fit in the wall time elapsed and carries the
    // remainder to the next cycle: simulated time keeps to the wall clock.
    let mut last = start;
    let mut owed_s = 0.0;
    let mut next = start + period;
    let mut cycles: u64 = 0;
    let mut late: u64 = 0;
    loop {
        let now = Instant::now();
        if next > now {
            std::thread::sleep(next - now);
        }
        let now = Instant::now();
        if stop_at.is_some_and(|t| now >= t) {
            break;
        }
        owed_s = (owed_s + now.duration_since(last).as_secs_f64()).min(MAX_STEP_S);
        last = now;
        next += period;
        let steps = (owed_s / physics_dt_s + 1e-9).floor();
        if steps < 1.0 {
            continue;
        }
        let dt_s = steps * physics_dt_s;
        owed_s -= dt_s;
        node.cycle(dt_s)?;
        cycles += 1;
        if next + period < Instant::now() {
            // More than a period behind: resume the schedule from now.
            late += 1;
            next = Instant::now() + period;
        }
    }
    let r = node.rejections();
    println!(
        "sim-node: {cycles} cycles in {:.1} s ({late} late), {} commands taken, {} refused{}",
        start.elapsed().as_secs_f64(),
        node.commands_taken(),
        r.rejected(),
        r.last
            .as_ref()
            .map(|l| format!(" (last: {l})"))
            .unwrap_or_default()
    );
    Ok(ExitCode::SUCCESS)
}
