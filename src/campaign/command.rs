//! The `handsight campaign` command line: run a (sharded) campaign, or
//! merge shards.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use handsight_perception::FusionRule;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use super::{
    merge, plan_missions, write_figures, CampaignFile, CampaignRun, Journal, JournalHeader,
    MissionPlan, Shard, JOURNAL_FILE,
};
use crate::dataset::{RecordingSummary, Split, MIN_TOUCH_FRAMES};
use crate::mission_file::{LoadedMission, TargetPresence};
use crate::random_scene::random_scene;
use crate::run_command::{run_sim, write_outputs, HarvestTarget, RunHooks};

/// Arguments of `handsight campaign`.
#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct CampaignArgs {
    #[command(subcommand)]
    command: Option<CampaignCommand>,
    #[command(flatten)]
    run: RunCampaignArgs,
}

#[derive(Subcommand)]
enum CampaignCommand {
    /// Merge campaign shards (directories holding campaign.json) into one.
    Merge(MergeArgs),
}

#[derive(Args)]
struct MergeArgs {
    /// The shards' directories (or campaign.json files).
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Where to write the merged campaign.json and figures.
    #[arg(long, short)]
    out: PathBuf,
}

#[derive(Args)]
struct RunCampaignArgs {
    /// The mission file; its scene is replaced by random scenes drawn as its
    /// `[campaign]` table says.
    mission: Option<PathBuf>,
    /// Missions in the whole campaign.
    #[arg(long, default_value_t = 200)]
    runs: usize,
    /// The campaign seed: every mission's seed and scene follow from it.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Missions run at once (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only shard k of n (missions whose index is k-1 modulo n).
    #[arg(long)]
    shard: Option<Shard>,
    /// Override the mission file's evidence policy.
    #[arg(long, value_parser = parse_policy)]
    evidence_policy: Option<FusionRule>,
    /// Output directory (default: the mission file's `output_dir`).
    #[arg(long, short)]
    out: Option<PathBuf>,
    /// Keep the missions an earlier run of this same campaign finished (its
    /// `missions.jsonl` in the output directory) and run only the rest.
    #[arg(long)]
    resume: bool,
    /// Also write each mission's `report.json` and `summary.svg` (its map)
    /// into `OUT/missions/NNN/`, NNN the mission index, to look into one.
    #[arg(long)]
    summaries: bool,
    /// Also write each mission's pushes, re-pushes and verification
    /// squeezes as a labelled classifier data-set recording (simulator
    /// truth) into this folder, `mission_<seed>.mcap` per mission.
    #[arg(long)]
    harvest: Option<PathBuf>,
    /// The split the harvested recordings are labelled with.
    #[arg(long, value_enum, default_value = "train")]
    harvest_split: Split,
}

/// Where a campaign's missions are harvested to.
#[derive(Clone, Copy)]
pub struct Harvest<'a> {
    /// The folder.
    pub dir: &'a Path,
    /// The split their recordings are labelled with.
    pub split: Split,
}

/// Segments and dropped classifications harvested so far.
#[derive(Default)]
struct HarvestCount {
    segments: AtomicUsize,
    dropped: AtomicUsize,
}

fn policy_name(p: FusionRule) -> &'static str {
    match p {
        FusionRule::MaxConfidence => "max_confidence",
        FusionRule::Fused => "fused",
    }
}

fn parse_policy(s: &str) -> Result<FusionRule, String> {
    match s {
        "max_confidence" => Ok(FusionRule::MaxConfidence),
        "fused" => Ok(FusionRule::Fused),
        _ => Err(format!("`{s}`: allowed max_confidence, fused")),
    }
}

/// Runs `handsight campaign ...`; exit code 2 on an error.
pub fn run(args: CampaignArgs) -> ExitCode {
    let result = match args.command {
        Some(CampaignCommand::Merge(m)) => merge_command(&m),
        None => run_campaign(&args.run),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn merge_command(args: &MergeArgs) -> anyhow::Result<()> {
    let mut parts = Vec::new();
    for d in &args.dirs {
        parts.push((d.display().to_string(), CampaignFile::load(d)?));
    }
    let merged = merge(parts)?;
    let path = merged.save(&args.out)?;
    write_figures(&merged.summary, &args.out)?;
    let missing = merged.runs - merged.missions.len();
    println!(
        "merged {} shards: {} of {} missions{}; wrote {}",
        merged.shards.len(),
        merged.missions.len(),
        merged.runs,
        if missing > 0 {
            format!(" ({missing} missing)")
        } else {
            String::new()
        },
        path.display()
    );
    Ok(())
}

/// Runs one planned mission; an error becomes the run's `error`. With
/// `summaries`, its report and map figure go into `summaries/NNN/`.
pub fn run_planned(
    loaded: &LoadedMission,
    plan: MissionPlan,
    summaries: Option<&Path>,
    harvest: Option<Harvest<'_>>,
) -> (CampaignRun, Option<RecordingSummary>) {
    let attempt = || -> anyhow::Result<_> {
        let mut mission = loaded.clone();
        mission.spec.seed = plan.seed;
        mission.sim.seed = plan.seed;
        let scene = random_scene(
            &mission.catalogue,
            &mission.sim.scene_area(),
            mission.spec.target,
            plan.objects,
            plan.presence,
            plan.seed,
        )?;
        let target = harvest.map(|h| HarvestTarget {
            path: h.dir.join(format!("mission_{:016x}.mcap", plan.seed)),
            split: h.split,
        });
        let run = run_sim(&mission, &scene, RunHooks::default(), target.as_ref())?;
        if let Some(dir) = summaries {
            let dir = dir.join(format!("{:03}", plan.index));
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            write_outputs(&dir, &run)?;
        }
        Ok((run.report, run.harvest))
    };
    let (report, harvested, error) = match attempt() {
        Ok((r, h)) => (Some(r), h, None),
        Err(e) => (None, None, Some(format!("{e:#}"))),
    };
    let run = CampaignRun {
        index: plan.index,
        seed: plan.seed,
        objects: plan.objects,
        target_present: plan.presence == TargetPresence::Present,
        report,
        error,
    };
    (run, harvested)
}

fn run_campaign(args: &RunCampaignArgs) -> anyhow::Result<()> {
    let Some(mission_path) = &args.mission else {
        bail!("campaign: give a mission file (or `campaign merge DIR... --out DIR`)");
    };
    if !(1..=100_000).contains(&args.runs) {
        bail!("--runs {}: allowed 1..=100000", args.runs);
    }
    let mut loaded = LoadedMission::load(mission_path)?;
    if let Some(p) = args.evidence_policy {
        loaded.spec.evidence_policy = p;
        loaded.spec.perception.fusion.rule = p;
    }
    let shard = args.shard.unwrap_or_default();
    let plans = plan_missions(args.seed, args.runs, &loaded.campaign, shard);
    let jobs = match args.jobs {
        Some(0) => bail!("--jobs 0: allowed >= 1"),
        Some(j) => j,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| loaded.output_dir.clone());
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let header = JournalHeader {
        mission: loaded.spec.name.clone(),
        seed: args.seed,
        runs: args.runs,
        shard: [shard.index, shard.count],
        evidence_policy: policy_name(loaded.spec.evidence_policy).to_string(),
    };
    let (journal, done) = if args.resume {
        Journal::resume(&out, &header, &plans)?
    } else {
        (Journal::create(&out, &header)?, Default::default())
    };
    if args.resume {
        eprintln!(
            "campaign: resuming: {} of {} missions already finished in {}",
            done.len(),
            plans.len(),
            out.join(JOURNAL_FILE).display()
        );
    }
    let todo: Vec<MissionPlan> = plans
        .iter()
        .filter(|p| !done.contains_key(&p.index))
        .copied()
        .collect();
    let summaries = args.summaries.then(|| out.join("missions"));
    if let Some(dir) = &args.harvest {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let harvest = args.harvest.as_deref().map(|dir| Harvest {
        dir,
        split: args.harvest_split,
    });
    let harvested = HarvestCount::default();
    let bar = ProgressBar::new(todo.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} missions, eta {eta} {msg}",
        )
        .context("progress bar template")?
        .progress_chars("=> "),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .context("building the worker pool")?;
    // The bar draws only on a terminal; a campaign run in the background
    // (stderr to a file) logs a line per finished mission instead.
    let log_each = !std::io::stderr().is_terminal();
    let finished = AtomicUsize::new(0);
    let ran: Vec<anyhow::Result<CampaignRun>> = pool.install(|| {
        todo.par_iter()
            .map(|plan| {
                let (run, h) = run_planned(&loaded, *plan, summaries.as_deref(), harvest);
                if let Some(h) = h {
                    harvested.segments.fetch_add(h.segments, Ordering::Relaxed);
                    harvested.dropped.fetch_add(h.dropped, Ordering::Relaxed);
                }
                journal.append(&run)?;
                bar.inc(1);
                if log_each {
                    let k = finished.fetch_add(1, Ordering::Relaxed) + 1 + done.len();
                    eprintln!("campaign: {k}/{}: {}", plans.len(), finished_line(&run));
                }
                Ok(run)
            })
            .collect()
    });
    let mut missions: Vec<CampaignRun> = done.into_values().collect();
    for run in ran {
        missions.push(run?);
    }
    missions.sort_by_key(|m| m.index);
    bar.finish_and_clear();
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    let mut file = CampaignFile {
        mission: loaded.spec.name.clone(),
        seed: args.seed,
        runs: args.runs,
        shards: vec![[shard.index, shard.count]],
        command,
        missions,
        summary: Default::default(),
    };
    file.summarise();
    let path = file.save(&out)?;
    let figures = write_figures(&file.summary, &out)?;
    let s = &file.summary;
    let pct = |v: Option<f64>| v.map_or("n/a".to_string(), |v| format!("{:.1} %", v * 100.0));
    println!(
        "{} missions ({} errors): success {} (present {}, absent {}), wrong objects {}, \
         wrote {} and {} figures",
        s.runs + s.errors,
        s.errors,
        pct(s.success_rate),
        pct(s.success_rate_present),
        pct(s.success_rate_absent),
        s.wrong_objects_lifted,
        path.display(),
        figures.len()
    );
    if let Some(h) = harvest {
        println!(
            "harvested {} segments ({} classifications dropped: no object touched {} frames) \
             into {} as split {}",
            harvested.segments.load(Ordering::Relaxed),
            harvested.dropped.load(Ordering::Relaxed),
            MIN_TOUCH_FRAMES,
            h.dir.display(),
            h.split.name()
        );
    }
    for m in file.missions.iter().filter(|m| m.error.is_some()) {
        eprintln!(
            "mission {} (seed {}): {}",
            m.index,
            m.seed,
            m.error.as_deref().unwrap_or("")
        );
    }
    Ok(())
}

/// One finished mission for the background log: which one and how it ended.
fn finished_line(run: &CampaignRun) -> String {
    let which = format!(
        "mission {} (seed {}, {} objects, target {})",
        run.index,
        run.seed,
        run.objects,
        if run.target_present {
            "present"
        } else {
            "absent"
        }
    );
    match (&run.report, &run.error) {
        (Some(r), _) => format!(
            "{which}: {} after {:.1} s simulated",
            r.outcome, r.sim_time_s
        ),
        (None, Some(e)) => format!("{which}: error: {e}"),
        (None, None) => format!("{which}: no report"),
    }
}
