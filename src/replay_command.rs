//! `handsight replay FILE.mcap`: summarise a recording (topics, counts,
//! duration, mission outcome) and, for a damaged file, say where reading
//! stopped. `--write-sample OUT.mcap` writes a synthetic recording of every
//! topic type instead, for checking readers.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use handsight_bridge::mcap::sample::write_sample_mission;
use handsight_bridge::mcap::{summarize, Recorder, RecorderOptions};

/// Arguments of `handsight replay`.
#[derive(Args)]
pub struct ReplayArgs {
    /// The recording to summarise (or to write, with --write-sample).
    file: PathBuf,
    /// Write a synthetic recording of every topic type to FILE instead of
    /// reading it.
    #[arg(long)]
    write_sample: bool,
    /// With --write-sample: control cycles at 100 Hz.
    #[arg(long, default_value_t = 300)]
    cycles: u64,
}

/// Prints the summary. Exit status 0 for a whole recording, 2 for one read
/// up to damage (the summary is still printed), 1 when it cannot be opened.
pub fn run(args: ReplayArgs) -> ExitCode {
    if args.write_sample {
        return match write_sample(&args) {
            Ok(count) => {
                println!("wrote {count} messages to {}", args.file.display());
                ExitCode::SUCCESS
            }
            Err(error) => {
                eprintln!("error: {error:#}");
                ExitCode::FAILURE
            }
        };
    }
    match summarize(&args.file) {
        Ok(summary) => {
            print!("{}: {summary}", args.file.display());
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

fn write_sample(args: &ReplayArgs) -> anyhow::Result<u64> {
    let mut recorder = Recorder::create(&args.file, RecorderOptions::default())?;
    let count = write_sample_mission(&mut recorder, args.cycles)
        .with_context(|| format!("writing {}", args.file.display()))?;
    recorder.finish()?;
    Ok(count)
}
