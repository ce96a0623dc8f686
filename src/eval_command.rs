//! `handsight eval classifier MODEL DATA`: the report of a saved model on a
//! generated data set's test split (or another), the same figures
//! `handsight train classifier` writes.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use handsight_perception::{LearnedClassifier, PerceptionConfig};

use crate::dataset::{load_split, markdown, report, write_report, Split};
use crate::train_command::object_names;

/// What `handsight eval` can do.
#[derive(Subcommand)]
pub enum EvalCommand {
    /// Evaluate a saved classifier on a data set.
    Classifier(EvalArgs),
}

/// Arguments of `handsight eval classifier`.
#[derive(Args)]
pub struct EvalArgs {
    /// The model directory (classifier.safetensors, classifier.json,
    /// normalisation.json).
    model: PathBuf,
    /// The data-set folder of MCAP recordings.
    data: PathBuf,
    /// The split to score.
    #[arg(long, value_enum, default_value = "test")]
    split: Split,
    /// Perception parameters (representation, windowing).
    #[arg(long, default_value = "configs/perception.toml")]
    perception: PathBuf,
    /// Modality subsets of the ablation.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "M1,M2,M3,M12,M123,M12345"
    )]
    ablation: Vec<String>,
    /// Also write report.json and the confusion SVGs here.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Runs `handsight eval ...`; exit code 2 on any error.
pub fn run(command: EvalCommand) -> ExitCode {
    let result = match command {
        EvalCommand::Classifier(args) => run_classifier(&args),
    };
    result.unwrap_or_else(|e| {
        eprintln!("error: {e:#}");
        ExitCode::from(2)
    })
}

fn run_classifier(args: &EvalArgs) -> anyhow::Result<ExitCode> {
    if !args.model.is_dir() {
        bail!("model directory {} does not exist", args.model.display());
    }
    let model = LearnedClassifier::load(&args.model)
        .with_context(|| format!("loading the model in {}", args.model.display()))?;
    let mut perception = PerceptionConfig::load(&args.perception)?;
    // Windows are built the way the model was trained (its classifier.json).
    perception.representation = model.representation().clone();
    let split = args.split;
    let data = load_split(
        &args.data,
        &perception.representation,
        &perception.windowing,
        &perception.contact,
        &[split],
    )?;
    let set = match split {
        Split::Train => &data.train,
        Split::Validation => &data.validation,
        Split::Test => &data.test,
    };
    if set.examples.is_empty() {
        bail!(
            "{}: no {} windows (recordings of that split: {})",
            args.data.display(),
            split.name(),
            set.recordings
        );
    }
    let rep = report(&model, &set.examples, &set.origins, &args.ablation)?;
    if let Some(out) = &args.out {
        write_report(out, &rep, &object_names())?;
    }
    println!("{}", markdown(&rep));
    println!(
        "{} windows of {} {} recordings",
        set.examples.len(),
        set.recordings,
        split.name()
    );
    Ok(ExitCode::SUCCESS)
}
