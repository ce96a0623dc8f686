//! `handsight dataset generate`: every seed of the three splits, in
//! parallel over seeds (rayon), one MCAP recording per seed, with a
//! progress bar. Each recording depends on its seed alone.

use std::collections::BTreeMap;
use std::time::Instant;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

use super::episode::run_episode;
use super::{Configs, Scenario, Split};

/// One object's segments and dropped motions.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct ObjectTally {
    /// Segments written.
    pub segments: usize,
    /// Motions dropped.
    pub dropped: usize,
}

/// What a generation run produced.
#[derive(Clone, Debug, Default, Serialize)]
pub struct GenerationSummary {
    /// Recordings written.
    pub recordings: usize,
    /// Segments written, per split (train, validation, test).
    pub segments: [usize; 3],
    /// Motions dropped (never touched the object).
    pub dropped: usize,
    /// Categories (object-weight variants plus negative).
    pub categories: usize,
    /// Segments written and motions dropped per object name, over all
    /// splits: an object the generator's motions rarely touch (a ball rolls
    /// off the palm) shows here before it shows as a class the model
    /// never learned.
    pub per_object: BTreeMap<String, ObjectTally>,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// The file name of a seed's recording.
pub fn recording_name(seed: u64) -> String {
    format!("seed_{seed:06}.mcap")
}

/// Generates every recording of `configs.dataset`; `progress` shows a bar.
pub fn generate(configs: &Configs, progress: bool) -> anyhow::Result<GenerationSummary> {
    let started = Instant::now();
    let out = &configs.dataset.output_dir;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let categories = configs.categories();
    let seeds = configs.dataset.seeds();
    let bar = if progress {
        ProgressBar::new(seeds.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} recordings {elapsed} (eta {eta})")
            .expect("a valid progress template"),
    );
    let results: Vec<(Split, String, super::RecordingSummary)> = seeds
        .par_iter()
        .map(|&(seed, split)| {
            let scenario = Scenario::new(configs, &categories, seed, split)?;
            let path = out.join(recording_name(seed));
            let summary = run_episode(&scenario, configs, &path)
                .with_context(|| format!("recording seed {seed} to {}", path.display()))?;
            bar.inc(1);
            Ok((split, scenario.category.name.clone(), summary))
        })
        .collect::<anyhow::Result<_>>()?;
    bar.finish_and_clear();
    let mut summary = GenerationSummary {
        recordings: results.len(),
        categories: categories.len(),
        ..Default::default()
    };
    for (split, object, r) in results {
        let tally = summary.per_object.entry(object).or_default();
        tally.segments += r.segments;
        tally.dropped += r.dropped;
        let k = match split {
            Split::Train => 0,
            Split::Validation => 1,
            Split::Test => 2,
        };
        summary.segments[k] += r.segments;
        summary.dropped += r.dropped;
    }
    summary.wall_time_s = started.elapsed().as_secs_f64();
    Ok(summary)
}
