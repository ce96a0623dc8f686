//! `handsight replay FILE.mcap`: summarise a recording (topics, counts,
//! duration, mission outcome) and, for a damaged file, say where reading
//! stopped. `--rerun-perception` feeds the recorded observations back
//! through perception and the learned classifier and checks the recorded
//! beliefs are reproduced. `--write-sample OUT.mcap` writes a synthetic
//! recording of every topic type instead, for checking readers.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use handsight_behaviors::mission::{BaselineSettings, SensorBaseline, WristTare};
use handsight_bridge::mcap::sample::{write_sample_mission, write_sample_robot_boundary};
use handsight_bridge::mcap::{summarize, Recorder, RecorderOptions, RecordingReader};
use handsight_control::ToolGravity;
use handsight_robot::Observation;

use crate::recording::rerun_perception::{
    classifier_for, rerun_beliefs, RerunReport, CONFIDENCE_TOLERANCE,
};
use crate::recording::RecordingMetadata;

/// `print!` that ignores a closed stdout (`handsight replay FILE | head`)
/// instead of panicking.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($arg)*);
    }};
}

/// `println!` that ignores a closed stdout.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// Arguments of `handsight replay`.
#[derive(Args)]
pub struct ReplayArgs {
    /// The recording to summarise (or to write, with --write-sample).
    file: PathBuf,
    /// Recompute every recorded belief from the recorded frames with the
    /// learned classifier and report each difference (exit status 1 if any).
    #[arg(long)]
    rerun_perception: bool,
    /// With --rerun-perception: the model directory to use instead of the
    /// one the recording names.
    #[arg(long, value_name = "DIR")]
    model: Option<PathBuf>,
    /// With --rerun-perception: the time constant of the skin force
    /// baseline the mission subtracted, s, when the recording's runtime
    /// configuration does not name it (`skin_baseline_tau_s`).
    #[arg(long, value_name = "S")]
    skin_baseline_tau_s: Option<f64>,
    /// Write a synthetic recording of every topic type to FILE instead of
    /// reading it.
    #[arg(long)]
    write_sample: bool,
    /// With --write-sample: control cycles at 100 Hz.
    #[arg(long, default_value_t = 300)]
    cycles: u64,
    /// With --write-sample: write the robot boundary's topics instead
    /// (ObservationWriter frames with a gripper and pose commands).
    #[arg(long)]
    robot_boundary: bool,
}

/// Prints the summary. Exit status 0 for a whole recording, 2 for one read
/// up to damage (the summary is still printed), 1 when it cannot be opened
/// or, with `--rerun-perception`, when a belief is not reproduced or
/// cannot be recomputed.
pub fn run(args: ReplayArgs) -> ExitCode {
    if args.write_sample {
        return match write_sample(&args) {
            Ok(count) => {
                outln!("wrote {count} messages to {}", args.file.display());
                ExitCode::SUCCESS
            }
            Err(error) => {
                eprintln!("error: {error:#}");
                ExitCode::FAILURE
            }
        };
    }
    if args.rerun_perception {
        return match rerun(&args) {
            Ok(report) => rerun_exit(&args, &report),
            Err(error) => {
                eprintln!("error: {error:#}");
                ExitCode::FAILURE
            }
        };
    }
    match summarize(&args.file) {
        Ok(summary) => {
            out!("{}: {summary}", args.file.display());
            if summary.stop.is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            }
        }
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::FAILURE
        }
    }
}

fn rerun(args: &ReplayArgs) -> anyhow::Result<RerunReport> {
    let file = args.file.display().to_string();
    // The configuration record is at the start, the result record (which
    // names the classifier) at the end: a first pass reads the records,
    // streaming, without decoding a message.
    let mut probe = RecordingReader::open(&args.file)?;
    for _ in probe.by_ref() {}
    let metadata =
        RecordingMetadata::from_records(probe.metadata(), &file).map_err(|e| {
            match probe.stop() {
                Some(stop) => e.context(format!("{file}: {stop}")),
                None => e,
            }
        })?;
    let mut classifier = classifier_for(&metadata, args.model.as_deref(), &file)?;
    outln!(
        "{file}: mission {}, re-running its beliefs with {}",
        metadata.mission,
        match &args.model {
            Some(dir) => format!("learned:{}", dir.display()),
            None => metadata.classifier.clone().unwrap_or_default(),
        }
    );
    let mut baseline = recorded_baseline(&metadata, args.skin_baseline_tau_s, &file)?;
    let mut correct = |obs: Observation| match baseline.as_mut() {
        Some((filter, dt_s)) => {
            let mut out = Observation::default();
            filter.correct(&obs, *dt_s, &mut out);
            out
        }
        None => obs,
    };
    let mut reader = RecordingReader::open(&args.file)?;
    rerun_beliefs(&mut reader, &metadata, &mut classifier, &mut correct)
        .with_context(|| format!("re-running the perception of {file}"))
}

fn rerun_exit(args: &ReplayArgs, report: &RerunReport) -> ExitCode {
    let file = args.file.display();
    for check in &report.checks {
        outln!("{file}: {check}");
    }
    if let Some(stop) = &report.stop {
        outln!("{file}: {stop}; the beliefs before it were checked");
    }
    let differing = report.differing();
    outln!(
        "{file}: {} of {} beliefs reproduced from {} recorded frames (decisions and window \
         counts exact, confidences within {CONFIDENCE_TOLERANCE})",
        report.checks.len() - differing,
        report.checks.len(),
        report.frames
    );
    if differing > 0 {
        ExitCode::FAILURE
    } else if report.stop.is_some() {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    }
}

fn write_sample(args: &ReplayArgs) -> anyhow::Result<u64> {
    let mut recorder = Recorder::create(&args.file, RecorderOptions::default())?;
    let count = if args.robot_boundary {
        write_sample_robot_boundary(&mut recorder, args.cycles)
    } else {
        write_sample_mission(&mut recorder, args.cycles)
    }
    .with_context(|| format!("writing {}", args.file.display()))?;
    recorder.finish()?;
    Ok(count)
}

/// The sensor baselines the recorded mission corrected its frames with
/// (skin forces, wrist tare), read from its runtime configuration, and its
/// control period; `None` when the recording names no skin baseline time
/// constant and `tau_override_s` gives none. A recording made before a
/// setting existed gets the behaviour it was made with: no free distance
/// (a cell is free only when it sees nothing) and no wrist tare.
fn recorded_baseline(
    metadata: &RecordingMetadata,
    tau_override_s: Option<f64>,
    file: &str,
) -> anyhow::Result<Option<(SensorBaseline, f64)>> {
    let tau_s = tau_override_s.or_else(|| metadata.runtime_number("skin_baseline_tau_s"));
    let rate_hz = metadata.runtime_number("rate_hz");
    let (Some(tau_s), Some(rate_hz)) = (tau_s, rate_hz) else {
        outln!(
            "{file}: no sensor baselines (the recording names no skin_baseline_tau_s and \
             --skin-baseline-tau-s is not given): frames are classified as recorded"
        );
        return Ok(None);
    };
    if !(tau_s.is_finite() && tau_s > 0.0 && rate_hz.is_finite() && rate_hz > 0.0) {
        anyhow::bail!(
            "{file}: skin baseline tau {tau_s} s at {rate_hz} Hz: both must be finite and > 0"
        );
    }
    let free_distance_m = metadata
        .runtime_number("skin_free_distance_m")
        .unwrap_or(f64::INFINITY);
    let tare = metadata
        .runtime
        .get("wrist_tare")
        .and_then(toml::Value::as_bool);
    let wrist_tare = match tare {
        Some(true) => {
            let outlier_n = metadata
                .runtime_number("wrist_tare_outlier_n")
                .with_context(|| {
                    format!("{file}: runtime.wrist_tare without wrist_tare_outlier_n")
                })?;
            let tool_gravity: ToolGravity = metadata
                .runtime
                .get("tool_gravity")
                .cloned()
                .with_context(|| format!("{file}: runtime.wrist_tare without tool_gravity"))?
                .try_into()
                .with_context(|| format!("{file}: runtime.tool_gravity"))?;
            // Recordings from before the re-seat rule name no relock time:
            // their missions never re-seated a bias.
            Some(WristTare {
                outlier_n,
                relock_s: metadata
                    .runtime_number("wrist_tare_relock_s")
                    .unwrap_or(f64::INFINITY),
                relock_travel_m: metadata
                    .runtime_number("wrist_tare_relock_travel_m")
                    .unwrap_or(f64::INFINITY),
                tool_gravity,
            })
        }
        _ => None,
    };
    outln!(
        "{file}: skin force baseline tau {tau_s} s at {rate_hz} Hz, free beyond {free_distance_m} m, \
         wrist tare {}, as the mission",
        if wrist_tare.is_some() { "on" } else { "off" }
    );
    let settings = BaselineSettings {
        tau_s,
        free_distance_m,
        wrist_tare,
    };
    Ok(Some((SensorBaseline::new(settings), 1.0 / rate_hz)))
}
