//! `handsight run MISSION.toml`: one tactile retrieval mission on the
//! simulated robot (default) or a ROS 2 robot, with a live status line, and
//! `report.json`, `recording.mcap` and `summary.svg` in the run directory.
//!
//! Exit codes: 0 retrieved; 1 not found or wrong object; 2 an error (bad
//! mission file, IO) or an aborted mission (a safety limit, the time limit,
//! stale sensors, Ctrl-C).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{anyhow, bail, Context};
use clap::{Args, ValueEnum};
use handsight_behaviors::mission::{
    CycleRecord, GraspStart, Mission, MissionClassifier, MissionOutcome, MissionReport,
};
use handsight_bridge::ros2::Ros2Robot;
use handsight_perception::{CalibratedClassifier, LearnedClassifier};
use handsight_planning::MapSnapshot;
use handsight_robot::{Hand, Robot};
use handsight_sim::{GroundTruth, Scene, SimRobot};

use crate::dataset::{MissionHarvest, RecordingSummary, Split};
use crate::interrupt;
use crate::mission_file::{ClassifierChoice, LoadedMission};
use crate::recording::MissionRecording;
use crate::status_line::StatusLine;
use crate::summary_svg::{summary_svg, TrueObject};
use crate::truth_source::SimTruth;

/// Longest the caller steps the robot after the mission ended for the
/// hands to come to rest, s.
const SETTLE_LIMIT_S: f64 = 2.0;
/// Hand speed counted as at rest, m/s.
const SETTLED_M_PER_S: f64 = 0.001;

/// Seed streams of the calibrated classifier's two stages.
const SINGLE_HAND_STREAM: u64 = 0x5111;
const VERIFICATION_STREAM: u64 = 0x7E21;

/// Which robot a mission drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RobotKind {
    /// The embedded rapier3d simulator (the default).
    Sim,
    /// A real (or remote simulated) robot over ROS 2.
    Ros2,
}

/// Arguments of `handsight run`.
#[derive(Args)]
pub struct RunArgs {
    /// The mission file (TOML).
    pub mission: PathBuf,
    /// The robot to drive.
    #[arg(long, value_enum, default_value = "sim")]
    pub robot: RobotKind,
    /// The run directory (default: the mission file's `output_dir`).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Override the mission file's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Show the live status line even when stderr is not a terminal.
    #[arg(long)]
    pub progress: bool,
    /// Act as if Ctrl-C came at this simulated time, s (for tests and
    /// demonstrations of the safe stop).
    #[arg(long)]
    pub interrupt_at_s: Option<f64>,
}

/// What a mission leaves behind.
pub struct RunOutput {
    /// The scored report.
    pub report: MissionReport,
    /// The final voxel map.
    pub map: MapSnapshot,
    /// The true objects at the end, for the summary figure (simulator only).
    pub truth: Vec<TrueObject>,
    /// What the mission's harvest wrote, if it was harvested.
    pub harvest: Option<RecordingSummary>,
}

/// Hooks into the cycle loop: the status line, the interrupt flag and a
/// per-cycle sink (the recording).
#[derive(Default)]
pub struct RunHooks<'a> {
    /// Redrawn every cycle.
    pub status: Option<&'a mut StatusLine>,
    /// Set from the Ctrl-C handler.
    pub interrupt: Option<&'a AtomicBool>,
    /// Interrupt once the simulated time reaches this, s.
    pub interrupt_at_s: Option<f64>,
    /// Called with every cycle's record.
    #[allow(clippy::type_complexity)]
    pub on_cycle: Option<&'a mut dyn FnMut(&CycleRecord) -> anyhow::Result<()>>,
}

/// splitmix64 of `seed` and `stream`.
pub fn derive_seed(seed: u64, stream: u64) -> u64 {
    let mut z = seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Refuses a model trained on another representation than the mission's
/// perception config gives (its windows would be built differently).
fn check_model_representation(
    loaded: &LoadedMission,
    model_dir: &std::path::Path,
    classifier: &LearnedClassifier,
) -> anyhow::Result<()> {
    classifier
        .check_representation(&loaded.spec.perception.representation)
        .map_err(|e| {
            anyhow!(
                "{}: classifier.model = {}: {e} (configs.perception must match the model's \
                 classifier.json)",
                loaded.path.display(),
                model_dir.display()
            )
        })
}

/// The classifier the mission file names, over the simulator.
fn sim_classifier(
    loaded: &LoadedMission,
    truth: &SimTruth,
) -> anyhow::Result<MissionClassifier<SimRobot>> {
    Ok(match &loaded.classifier {
        ClassifierChoice::Learned { model_dir } => {
            let classifier = LearnedClassifier::load(model_dir).map_err(|e| {
                anyhow!(
                    "{}: classifier.model = {}: {e} (train one with `handsight train`, or set \
                     [classifier] kind = \"calibrated\" for a simulated error model)",
                    loaded.path.display(),
                    model_dir.display()
                )
            })?;
            check_model_representation(loaded, model_dir, &classifier)?;
            MissionClassifier::Learned {
                classifier,
                model: loaded.classifier.report_name(),
            }
        }
        ClassifierChoice::Calibrated {
            single_hand,
            verification,
        } => MissionClassifier::Calibrated {
            single_hand: CalibratedClassifier::new(
                single_hand.clone(),
                derive_seed(loaded.spec.seed, SINGLE_HAND_STREAM),
            )
            .map_err(|e| anyhow!("{}: classifier.single_hand: {e}", loaded.path.display()))?,
            verification: CalibratedClassifier::new(
                verification.clone(),
                derive_seed(loaded.spec.seed, VERIFICATION_STREAM),
            )
            .map_err(|e| anyhow!("{}: classifier.verification: {e}", loaded.path.display()))?,
            truth: Box::new(truth.clone()),
        },
    })
}

/// Steps `mission` to its end: the interrupt, the status line and the
/// per-cycle sink each cycle. Returns the wall time taken, s.
/// `watch` sees the mission after every cycle.
fn drive<R: Robot>(
    mission: &mut Mission<R>,
    hooks: RunHooks<'_>,
    mut watch: impl FnMut(&Mission<R>) -> anyhow::Result<()>,
) -> anyhow::Result<f64> {
    let RunHooks {
        mut status,
        interrupt,
        interrupt_at_s,
        mut on_cycle,
    } = hooks;
    let class_names = mission.spec().class_names.clone();
    let wall = Instant::now();
    let mut interrupted = false;
    loop {
        let due = interrupt_at_s.is_some_and(|t| mission.robot().time_s() >= t);
        if !interrupted && (due || interrupt.is_some_and(|f| f.load(Ordering::SeqCst))) {
            mission.interrupt("interrupted (Ctrl-C)");
            interrupted = true;
        }
        let outcome = mission.step().map_err(|e| anyhow!("mission step: {e}"))?;
        if let Some(s) = status.as_deref_mut() {
            s.update(mission.cycle(), &class_names);
        }
        if let Some(sink) = on_cycle.as_deref_mut() {
            sink(mission.cycle())?;
        }
        watch(mission)?;
        if outcome.is_some() {
            break;
        }
    }
    if let Some(s) = status {
        s.finish();
    }
    Ok(wall.elapsed().as_secs_f64())
}

/// After the mission ended (it commanded the safe stop), steps the robot on
/// until both hands are at rest or [`SETTLE_LIMIT_S`] passed: the runtime
/// stops stepping the robot at its last cycle, with the hands still
/// decelerating. Returns the time stepped, s.
fn settle<R: Robot>(mission: &mut Mission<R>) -> anyhow::Result<f64> {
    let dt_s = 1.0 / mission.spec().runtime.rate_hz;
    let mut waited_s = 0.0;
    while waited_s < SETTLE_LIMIT_S {
        let obs = mission
            .robot_mut()
            .observe()
            .context("observing the stop")?;
        let still = Hand::BOTH
            .iter()
            .all(|&h| obs.hands[h].twist.linear.norm() < SETTLED_M_PER_S);
        if still {
            break;
        }
        mission
            .robot_mut()
            .step(dt_s)
            .context("stepping the stop")?;
        waited_s += dt_s;
    }
    Ok(waited_s)
}

/// Where a simulated mission's classifications go as labelled classifier
/// data ([`MissionHarvest`]).
#[derive(Clone, Debug)]
pub struct HarvestTarget {
    /// The recording to write.
    pub path: PathBuf,
    /// Its split.
    pub split: Split,
}

/// Runs `loaded` on the simulator over `scene` to its end, then scores it
/// against the simulator's ground truth; with `harvest`, also writes the
/// mission's classifications as a labelled data-set recording.
pub fn run_sim(
    loaded: &LoadedMission,
    scene: &Scene,
    hooks: RunHooks<'_>,
    harvest: Option<&HarvestTarget>,
) -> anyhow::Result<RunOutput> {
    let robot = SimRobot::new(loaded.sim.clone(), scene).context("building the simulator")?;
    let truth = SimTruth::new(&loaded.catalogue, &robot);
    let start = robot.ground_truth();
    let mut harvest = harvest
        .map(|h| MissionHarvest::create(&h.path, loaded.spec.seed, h.split, truth.clone(), &robot))
        .transpose()?;
    let classifier = sim_classifier(loaded, &truth)?;
    let mut mission = Mission::new(loaded.spec.clone(), robot, classifier)
        .map_err(|e| anyhow!("{}: {e}", loaded.path.display()))?;
    // The world when each contact was first classified: the calibrated
    // classifier drew its truth then, and pushes move objects.
    let mut contact_worlds: BTreeMap<u32, GroundTruth> = BTreeMap::new();
    // The world as each verification grasp was planned, to score where
    // the grasp put the object.
    let mut grasp_worlds: Vec<(GraspStart, GroundTruth)> = Vec::new();
    let wall_s = drive(&mut mission, hooks, |m| {
        for b in &m.cycle().beliefs {
            contact_worlds
                .entry(b.contact_id)
                .or_insert_with(|| m.robot().ground_truth());
        }
        for g in &m.cycle().grasps_started {
            grasp_worlds.push((*g, m.robot().ground_truth()));
        }
        match harvest.as_mut() {
            Some(h) => h.observe(m),
            None => Ok(()),
        }
    })?;
    let harvested = harvest.map(MissionHarvest::finish).transpose()?;
    let mut report = mission.report(wall_s);
    // Scored as the mission ended (the object still held), then the hands
    // are let come to rest.
    let end = mission.robot().ground_truth();
    truth.score(
        &mut report,
        &start,
        &end,
        &contact_worlds,
        &grasp_worlds,
        loaded.spec.target,
    );
    settle(&mut mission)?;
    let truth_objects = mission
        .robot()
        .placements()
        .zip(&end.objects)
        .map(|(p, o)| {
            let mut moved = p.clone();
            let t = o.pose.translation.vector;
            moved.position_m = [t.x, t.y];
            moved.yaw_rad = o.pose.rotation.euler_angles().2;
            TrueObject {
                label: format!("{} {}", p.weight.name(), p.name),
                footprint_m: moved.footprint_m(),
            }
        })
        .collect();
    Ok(RunOutput {
        report,
        map: mission.map_snapshot(),
        truth: truth_objects,
        harvest: harvested,
    })
}

/// Runs `loaded` on a ROS 2 robot (learned classifier only; no ground
/// truth to score against).
fn run_ros2(loaded: &LoadedMission, hooks: RunHooks<'_>) -> anyhow::Result<RunOutput> {
    let ClassifierChoice::Learned { model_dir } = &loaded.classifier else {
        bail!(
            "{}: classifier.kind = \"calibrated\" with --robot ros2: the calibrated classifier \
             reads simulator ground truth; use kind = \"learned\"",
            loaded.path.display()
        );
    };
    let config = loaded.ros2.clone().unwrap_or_default();
    let classifier = LearnedClassifier::load(model_dir).map_err(|e| {
        anyhow!(
            "{}: classifier.model = {}: {e}",
            loaded.path.display(),
            model_dir.display()
        )
    })?;
    check_model_representation(loaded, model_dir, &classifier)?;
    let robot = Ros2Robot::connect(config).context("connecting to the ROS 2 robot")?;
    let mut mission = Mission::new(
        loaded.spec.clone(),
        robot,
        MissionClassifier::Learned {
            classifier,
            model: loaded.classifier.report_name(),
        },
    )
    .map_err(|e| anyhow!("{}: {e}", loaded.path.display()))?;
    let wall_s = drive(&mut mission, hooks, |_| Ok(()))?;
    let report = mission.report(wall_s);
    // The robot may be the reason the mission ended (stale sensors, a node
    // that went away): the safe stop has been commanded, and the report is
    // kept whether or not the hands can still be watched coming to rest.
    if let Err(e) = settle(&mut mission) {
        eprintln!("warning: the hands could not be watched coming to rest: {e:#}");
    }
    Ok(RunOutput {
        report,
        map: mission.map_snapshot(),
        truth: Vec::new(),
        harvest: None,
    })
}

/// The exit code of an outcome.
pub fn exit_code(outcome: MissionOutcome) -> ExitCode {
    match outcome {
        MissionOutcome::Retrieved => ExitCode::SUCCESS,
        MissionOutcome::NotFound | MissionOutcome::WrongObject => ExitCode::from(1),
        MissionOutcome::Aborted => ExitCode::from(2),
    }
}

/// Writes `report.json` and `summary.svg` into `dir`.
pub fn write_outputs(dir: &Path, run: &RunOutput) -> anyhow::Result<()> {
    let report_path = dir.join("report.json");
    std::fs::write(&report_path, serde_json::to_string_pretty(&run.report)?)
        .with_context(|| format!("writing {}", report_path.display()))?;
    let svg_path = dir.join("summary.svg");
    std::fs::write(&svg_path, summary_svg(&run.report, &run.map, &run.truth))
        .with_context(|| format!("writing {}", svg_path.display()))?;
    Ok(())
}

/// Runs `handsight run`.
pub fn run(args: RunArgs) -> ExitCode {
    match run_checked(&args) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn run_checked(args: &RunArgs) -> anyhow::Result<ExitCode> {
    let mut loaded = LoadedMission::load(&args.mission)?;
    if let Some(seed) = args.seed {
        loaded.spec.seed = seed;
        loaded.sim.seed = seed;
    }
    if args.robot == RobotKind::Ros2 {
        if matches!(loaded.classifier, ClassifierChoice::Calibrated { .. }) {
            bail!(
                "{}: classifier.kind = \"calibrated\" with --robot ros2: the calibrated \
                 classifier reads simulator ground truth; use kind = \"learned\"",
                args.mission.display()
            );
        }
        if args.interrupt_at_s.is_some() {
            bail!("--interrupt-at-s is for the simulator (simulated time)");
        }
    }
    if let Some(t) = args.interrupt_at_s {
        if !(t.is_finite() && t >= 0.0) {
            bail!("--interrupt-at-s {t}: allowed a finite time >= 0 s");
        }
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| loaded.output_dir.clone());
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let scene = match args.robot {
        RobotKind::Sim => Some(loaded.build_scene()?),
        RobotKind::Ros2 => None,
    };
    let flag = interrupt::install();
    let mut status = StatusLine::new(args.progress);
    let recording_path = out.join("recording.mcap");
    let mut recording = MissionRecording::create(&recording_path, &loaded.text, &loaded.spec)
        .with_context(|| format!("creating {}", recording_path.display()))?;
    let mut record = |cycle: &CycleRecord| recording.write_cycle(cycle);
    let hooks = RunHooks {
        status: Some(&mut status),
        interrupt: flag,
        interrupt_at_s: args.interrupt_at_s,
        on_cycle: Some(&mut record),
    };
    let result = match &scene {
        Some(scene) => run_sim(&loaded, scene, hooks, None),
        None => run_ros2(&loaded, hooks),
    };
    let run = match result {
        Ok(run) => run,
        Err(e) => {
            // No mission ran (a bad tree, a missing model) or it failed on
            // a bug: leave no half-written recording behind.
            drop(recording);
            let _ = std::fs::remove_file(&recording_path);
            return Err(e);
        }
    };
    write_outputs(&out, &run)?;
    recording
        .finish(&run.report)
        .with_context(|| format!("finishing {}", recording_path.display()))?;
    let r = &run.report;
    println!(
        "{}: {} ({}) in {:.1} s simulated, {:.1} s wall; coverage {:.1} %; {} contacts; wrote {}",
        r.mission,
        r.outcome,
        r.reason,
        r.sim_time_s,
        r.wall_time_s,
        r.coverage_total * 100.0,
        r.contacts.len(),
        out.display()
    );
    Ok(exit_code(r.outcome))
}
