//! `handsight dataset generate CONFIG`: simulate and record the classifier's
//! training data (see `src/dataset/`).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand};

use crate::dataset::{generate, Configs, DatasetConfig};

/// What `handsight dataset` can do.
#[derive(Subcommand)]
pub enum DatasetCommand {
    /// Simulate pushes, re-pushes, squeezes and negatives over the
    /// catalogue; one MCAP recording per seed.
    Generate(GenerateArgs),
}

/// Arguments of `handsight dataset generate`.
#[derive(Args)]
pub struct GenerateArgs {
    /// The data-set config (TOML, e.g. configs/dataset.toml).
    config: PathBuf,
    /// Write the recordings here instead of the config's `output_dir`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// Runs `handsight dataset ...`; exit code 2 on any error.
pub fn run(command: DatasetCommand) -> ExitCode {
    let result = match command {
        DatasetCommand::Generate(args) => run_generate(&args),
    };
    result.unwrap_or_else(|e| {
        eprintln!("error: {e:#}");
        ExitCode::from(2)
    })
}

fn run_generate(args: &GenerateArgs) -> anyhow::Result<ExitCode> {
    let mut config = DatasetConfig::load(&args.config)?;
    if let Some(out) = &args.out {
        config.output_dir = out.clone();
    }
    let configs = Configs::load(config)?;
    let summary = generate(&configs, !args.quiet)?;
    let out = &configs.dataset.output_dir;
    std::fs::write(
        out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?,
    )?;
    println!(
        "{} recordings ({} categories) in {}: segments train {} / validation {} / test {}, {} motions dropped, {:.1} s",
        summary.recordings,
        summary.categories,
        out.display(),
        summary.segments[0],
        summary.segments[1],
        summary.segments[2],
        summary.dropped,
        summary.wall_time_s
    );
    Ok(ExitCode::SUCCESS)
}
