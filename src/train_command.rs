//! `handsight train classifier CONFIG`: train the learned classifier on a
//! generated data set (MCAP recordings, split by seed), with progress,
//! per-epoch validation and early stopping; write the model, its
//! normalisation statistics, the report (accuracies, Table II weight
//! precision, confusion SVGs, Table I-style ablation) and the model card.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use handsight_perception::{
    train_with_checkpoints, AugmentationConfig, ClassPrior, Example, LearnedClassifier,
    PerceptionConfig, TrainingConfig,
};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};

use crate::dataset::{load_split, markdown, report, write_report, ClassifierReport, Split};

/// What `handsight train` can do.
#[derive(Subcommand)]
pub enum TrainCommand {
    /// Train the object/weight classifier on a generated data set.
    Classifier(TrainArgs),
    /// Write into a model the class frequencies of its training windows,
    /// which the fused evidence rule counts once (a model trained before
    /// `train classifier` saved them has none). Reads the training split of
    /// the config's data set; the weights are not touched.
    Prior(PriorArgs),
}

/// Arguments of `handsight train prior`.
#[derive(Args)]
pub struct PriorArgs {
    /// The training config the model was trained with (its data set and
    /// perception config).
    config: PathBuf,
    /// The model directory (default: the config's `model_dir`).
    #[arg(long)]
    model: Option<PathBuf>,
}

/// Arguments of `handsight train classifier`.
#[derive(Args)]
pub struct TrainArgs {
    /// The training config (TOML, e.g. configs/training.toml).
    config: PathBuf,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// `configs/training.toml`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainingFile {
    /// The generated data set (a folder of recordings).
    pub data_dir: PathBuf,
    /// Perception parameters: representation, windowing and the
    /// architecture (`[learned]`) the mission loads.
    pub perception: PathBuf,
    /// Where the model goes (weights, architecture, normalisation, report,
    /// card).
    pub model_dir: PathBuf,
    /// Modality subsets of the ablation (`M1` ... `M12345`).
    pub ablation: Vec<String>,
    /// Optimiser and schedule.
    pub training: TrainingConfig,
    /// Augmentations.
    pub augmentation: AugmentationConfig,
}

impl TrainingFile {
    /// Reads and checks a training config.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("reading training config {}", path.display()))?;
        let file: Self = toml::from_str(&text)
            .with_context(|| format!("parsing training config {}", path.display()))?;
        let ctx = || format!("checking training config {}", path.display());
        file.training.validate().with_context(ctx)?;
        file.augmentation.validate().with_context(ctx)?;
        for name in &file.ablation {
            handsight_perception::Availability::from_subset(name)
                .with_context(|| format!("{}: ablation entry `{name}`", path.display()))?;
        }
        Ok(file)
    }
}

/// Runs `handsight train ...`; exit code 2 on any error.
pub fn run(command: TrainCommand) -> ExitCode {
    let result = match command {
        TrainCommand::Classifier(args) => run_classifier(&args),
        TrainCommand::Prior(args) => run_prior(&args),
    };
    result.unwrap_or_else(|e| {
        eprintln!("error: {e:#}");
        ExitCode::from(2)
    })
}

/// The object class names, catalogue order (33 objects, then negative).
pub fn object_names() -> Vec<String> {
    let text = include_str!("../configs/objects.toml");
    text.lines()
        .filter_map(|l| l.strip_prefix("name = \""))
        .filter_map(|l| l.strip_suffix('"'))
        .map(str::to_string)
        .collect()
}

/// The training windows' class frequencies, or an error naming the data
/// set when it has none.
fn training_prior(examples: &[Example], data_dir: &Path) -> anyhow::Result<ClassPrior> {
    ClassPrior::of_labels(examples.iter().map(|e| &e.label))
        .with_context(|| format!("{}: no training windows", data_dir.display()))
}

fn run_prior(args: &PriorArgs) -> anyhow::Result<ExitCode> {
    let file = TrainingFile::load(&args.config)?;
    let perception = PerceptionConfig::load(&file.perception)?;
    let model_dir = args.model.clone().unwrap_or(file.model_dir.clone());
    let mut classifier = LearnedClassifier::load(&model_dir)
        .with_context(|| format!("loading the model {}", model_dir.display()))?;
    let data = load_split(
        &file.data_dir,
        &perception.representation,
        &perception.windowing,
        &perception.contact,
        &[Split::Train],
    )?;
    let prior = training_prior(&data.train.examples, &file.data_dir)?;
    classifier.set_training_prior(prior);
    classifier
        .save_architecture(&model_dir)
        .with_context(|| format!("saving the model to {}", model_dir.display()))?;
    println!(
        "training prior of {} windows ({} recordings) written to {}",
        data.train.examples.len(),
        data.train.recordings,
        model_dir
            .join(handsight_perception::ARCHITECTURE_FILE)
            .display()
    );
    Ok(ExitCode::SUCCESS)
}

fn run_classifier(args: &TrainArgs) -> anyhow::Result<ExitCode> {
    let started = Instant::now();
    let file = TrainingFile::load(&args.config)?;
    let perception = PerceptionConfig::load(&file.perception)?;
    let data = load_split(
        &file.data_dir,
        &perception.representation,
        &perception.windowing,
        &perception.contact,
        &[Split::Train, Split::Validation, Split::Test],
    )?;
    if data.train.examples.is_empty() || data.validation.examples.is_empty() {
        bail!(
            "{}: {} training and {} validation windows; both splits need windows",
            file.data_dir.display(),
            data.train.examples.len(),
            data.validation.examples.len()
        );
    }
    let load_s = started.elapsed().as_secs_f64();
    eprintln!(
        "read {} / {} / {} recordings: {} training, {} validation, {} test windows ({load_s:.0} s)",
        data.train.recordings,
        data.validation.recordings,
        data.test.recordings,
        data.train.examples.len(),
        data.validation.examples.len(),
        data.test.examples.len()
    );
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(file.training.max_epochs as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} epoch {pos}/{len} {elapsed} {msg}")
            .expect("a valid progress template"),
    );
    let checkpoint = file.model_dir.join("checkpoint");
    let mut best = f64::INFINITY;
    let mut checkpoint_error = None;
    let train_started = Instant::now();
    let train_windows = data.train.examples.len();
    let prior = training_prior(&data.train.examples, &file.data_dir)?;
    let outcome = train_with_checkpoints(
        &perception.learned,
        &file.augmentation,
        &file.training,
        data.train.examples,
        &data.validation.examples,
        |epoch, classifier| {
            bar.set_position(epoch.epoch as u64);
            let v = &epoch.validation;
            let line = format!(
                "epoch {} train loss {:.3} | validation loss {:.3} object {:.1} % weight {:.1} % joint {:.1} %",
                epoch.epoch,
                epoch.train_loss,
                v.loss,
                100.0 * v.object_accuracy,
                100.0 * v.weight_accuracy,
                100.0 * v.joint_accuracy
            );
            bar.set_message(line.clone());
            // indicatif draws nothing when stderr is not a terminal (a
            // training in the background): the line goes out plain.
            if args.quiet || !std::io::stderr().is_terminal() {
                eprintln!("{line}");
            } else {
                bar.println(line);
            }
            if v.loss < best {
                best = v.loss;
                if let Err(e) = classifier.save(&checkpoint) {
                    checkpoint_error.get_or_insert(e);
                }
            }
        },
    )?;
    bar.finish_and_clear();
    if let Some(e) = checkpoint_error {
        return Err(e).context("saving a checkpoint");
    }
    let train_s = train_started.elapsed().as_secs_f64();
    let mut classifier = outcome.classifier;
    classifier.set_representation(perception.representation.clone());
    let names = object_names();
    let top_class = prior
        .object
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, &p)| (names.get(i).cloned().unwrap_or_else(|| i.to_string()), p))
        .unwrap_or_default();
    classifier.set_training_prior(prior);
    classifier
        .save(&file.model_dir)
        .with_context(|| format!("saving the model to {}", file.model_dir.display()))?;
    let _ = std::fs::remove_dir_all(&checkpoint);
    let test = if data.test.examples.is_empty() {
        &data.validation
    } else {
        &data.test
    };
    let rep = report(&classifier, &test.examples, &test.origins, &file.ablation)?;
    write_report(&file.model_dir, &rep, &names)?;
    let history = file.model_dir.join("training_history.json");
    std::fs::write(&history, serde_json::to_string_pretty(&outcome.epochs)?)
        .with_context(|| format!("writing {}", history.display()))?;
    let card = model_card(&CardFacts {
        config: &args.config,
        file: &file,
        report: &rep,
        best_epoch: outcome.best_epoch,
        epochs_run: outcome.epochs.len(),
        windows: [
            train_windows,
            data.validation.examples.len(),
            test.examples.len(),
        ],
        recordings: [
            data.train.recordings,
            data.validation.recordings,
            test.recordings,
        ],
        mission_recordings: [
            data.train.mission_recordings,
            data.validation.mission_recordings,
            test.mission_recordings,
        ],
        train_s,
        load_s,
        top_class,
    });
    let card_path = file.model_dir.join("MODEL_CARD.md");
    std::fs::write(&card_path, card).with_context(|| format!("writing {}", card_path.display()))?;
    println!("{}", markdown(&rep));
    println!(
        "model, report and card in {} (best epoch {} of {}, training {:.0} s)",
        file.model_dir.display(),
        outcome.best_epoch,
        outcome.epochs.len(),
        train_s
    );
    Ok(ExitCode::SUCCESS)
}

struct CardFacts<'a> {
    config: &'a Path,
    file: &'a TrainingFile,
    report: &'a ClassifierReport,
    best_epoch: usize,
    epochs_run: usize,
    windows: [usize; 3],
    recordings: [usize; 3],
    mission_recordings: [usize; 3],
    train_s: f64,
    load_s: f64,
    /// The most frequent object class of the training windows, its share.
    top_class: (String, f64),
}

fn model_card(f: &CardFacts<'_>) -> String {
    let t = &f.file.training;
    format!(
        "# Model card: handsight learned object/weight classifier\n\n\
         Generated by `handsight train classifier {config}` on {date} \
         (UTC). Hand-written notes, if any, follow the generated part.\n\n\
         ## Data\n\n\
         Simulated recordings in `{data}` (MCAP): one per seed made by \
         `handsight dataset generate configs/dataset.toml` (see that file \
         for the seed ranges), and one per mission harvested by \
         `handsight campaign ... --harvest {data} --harvest-split SPLIT` \
         ({m0} / {m1} / {m2} of the recordings below). Split by recording \
         seed: {r0} training, {r1} validation and {r2} test recordings; \
         {w0} / {w1} / {w2} windows (T = 100, S = 40). The test \
         recordings' seeds were never used in training or early \
         stopping. The training windows' class frequencies are saved in \
         `classifier.json` (`training_prior`; the most frequent object \
         class {top_class} at {top_share:.1} %, uniform would be \
         {uniform:.1} %): the missions' `fused` rule counts them once.\n\n\
         ## Training\n\n\
         Architecture: `[learned]` of `{perception}`. Seed {seed}; AdamW lr \
         {lr}{schedule}, weight decay {wd}, batch {batch}, at most {max_epochs} epochs, \
         patience {patience}; loss {lo} CE_obj + {lw} CE_w. Best epoch \
         {best} of {run} run. Reading the data took {load:.0} s, training \
         {train:.0} s wall time on the shared 2-core machine.\n\n\
         ## Held-out figures (test split)\n\n{tables}\n\
         Confusion matrices: `confusion_object.svg`, `confusion_weight.svg`; \
         all figures in `report.json`; per-epoch figures in \
         `training_history.json`.\n",
        config = f.config.display(),
        date = utc_now(),
        top_class = f.top_class.0,
        top_share = 100.0 * f.top_class.1,
        uniform = 100.0 / handsight_perception::OBJECT_CLASSES as f64,
        data = f.file.data_dir.display(),
        r0 = f.recordings[0],
        r1 = f.recordings[1],
        r2 = f.recordings[2],
        m0 = f.mission_recordings[0],
        m1 = f.mission_recordings[1],
        m2 = f.mission_recordings[2],
        w0 = f.windows[0],
        w1 = f.windows[1],
        w2 = f.windows[2],
        perception = f.file.perception.display(),
        seed = t.seed,
        lr = t.learning_rate,
        schedule = t
            .final_learning_rate
            .map(|end| format!(" falling along a cosine to {end} at the last epoch"))
            .unwrap_or_default(),
        wd = t.weight_decay,
        batch = t.batch_size,
        max_epochs = t.max_epochs,
        patience = t.patience_epochs,
        lo = t.object_loss_weight,
        lw = t.weight_loss_weight,
        best = f.best_epoch,
        run = f.epochs_run,
        load = f.load_s,
        train = f.train_s,
        tables = markdown(f.report),
    )
}

/// The current UTC date and time, `YYYY-MM-DD HH:MM`.
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let days = secs.div_euclid(86_400);
    let rem = secs.rem_euclid(86_400);
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}",
        rem / 3600,
        (rem % 3600) / 60
    )
}
