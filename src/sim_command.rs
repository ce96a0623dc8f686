//! `handsight sim show SCENE.toml`: a top-down SVG of a simulated scene.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Subcommand};
use handsight_robot::{Command, Hand, HandCommand, PerHand, Robot, Twist};
use handsight_sim::{top_view_svg, Catalogue, Scene, SimConfig, SimRobot};
use nalgebra::Vector3;

/// What `handsight sim` can do.
#[derive(Subcommand)]
pub enum SimCommand {
    /// Write a top-down SVG of a scene: workspace, objects, hands, skin cells.
    Show(ShowArgs),
}

/// Arguments of `handsight sim show`.
#[derive(Args)]
pub struct ShowArgs {
    /// The scene file (TOML).
    scene: PathBuf,
    /// Where to write the SVG (default: the scene's name with `.svg`).
    #[arg(long, short)]
    out: Option<PathBuf>,
    /// The object catalogue.
    #[arg(long, default_value = "configs/objects.toml")]
    catalogue: PathBuf,
    /// The simulator's parameters (default: built-in defaults).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Simulate this long first, both hands sweeping forward, and draw their
    /// trails (s, 0 = the scene as placed).
    #[arg(long, default_value_t = 0.0)]
    trajectory_s: f64,
    /// Forward speed of the sweep, m/s.
    #[arg(long, default_value_t = 0.1)]
    sweep_speed_m_per_s: f64,
}

/// Runs `handsight sim ...`; exit code 2 on any error.
pub fn run(command: SimCommand) -> ExitCode {
    let result = match command {
        SimCommand::Show(args) => show(&args),
    };
    result.unwrap_or_else(|e| {
        eprintln!("error: {e:#}");
        ExitCode::from(2)
    })
}

fn show(args: &ShowArgs) -> anyhow::Result<ExitCode> {
    if !(args.trajectory_s.is_finite() && (0.0..=60.0).contains(&args.trajectory_s)) {
        anyhow::bail!("--trajectory-s is {}, allowed [0, 60] s", args.trajectory_s);
    }
    if !(args.sweep_speed_m_per_s.is_finite() && (0.0..=0.25).contains(&args.sweep_speed_m_per_s)) {
        anyhow::bail!(
            "--sweep-speed-m-per-s is {}, allowed [0, 0.25] m/s",
            args.sweep_speed_m_per_s
        );
    }
    let config = match &args.config {
        Some(p) => SimConfig::load(p)?,
        None => SimConfig::default(),
    };
    let catalogue = Catalogue::load(&args.catalogue)?;
    let scene = Scene::load(&args.scene, &catalogue, config.scene_area())?;
    let mut robot = SimRobot::new(config, &scene)?;
    let mut trails: PerHand<Vec<[f64; 2]>> = PerHand::default();
    let frame_s = 0.01;
    let frames = (args.trajectory_s / frame_s).round() as usize;
    if frames > 0 {
        let mut cmd = Command::hold();
        let sweep = Twist::new(
            Vector3::new(args.sweep_speed_m_per_s, 0.0, 0.0),
            Vector3::zeros(),
        );
        cmd.hands.left = HandCommand::Twist(sweep);
        cmd.hands.right = HandCommand::Twist(sweep);
        robot.command(&cmd)?;
    }
    for _ in 0..frames {
        for hand in Hand::BOTH {
            let p = robot.hand_pose(hand).translation.vector;
            trails[hand].push([p.x, p.y]);
        }
        robot.step(frame_s)?;
    }
    let svg = top_view_svg(&robot, &trails);
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.scene.with_extension("svg"));
    std::fs::write(&out, svg).with_context(|| format!("writing {}", out.display()))?;
    println!(
        "wrote {} ({} objects, {:.2} s simulated)",
        out.display(),
        robot.object_count(),
        robot.time_s()
    );
    Ok(ExitCode::SUCCESS)
}
