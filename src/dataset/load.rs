//! Reading a generated data set back: every `*.mcap` in a folder, windows
//! cut from each segment, grouped by split (the split is the recording's
//! seed range, stored in its labels).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use handsight_perception::{ContactConfig, Example, RepresentationConfig, WindowingConfig};
use rayon::prelude::*;

use super::{LoadedRecording, RecordingSource, SegmentKind, Split};

/// Where a window came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Origin {
    /// What made its recording.
    pub source: RecordingSource,
    /// The recording's seed.
    pub seed: u64,
    /// The segment's index in the recording.
    pub segment: usize,
    /// The segment's motion.
    pub kind: SegmentKind,
}

/// One recording's split and windows with their origins.
type RecordingWindows = (Split, RecordingSource, Vec<(Origin, Example)>);

/// One split's windows, with what each came from.
#[derive(Debug, Default)]
pub struct SplitExamples {
    /// The windows.
    pub examples: Vec<Example>,
    /// Per window: where it came from.
    pub origins: Vec<Origin>,
    /// Recordings read.
    pub recordings: usize,
    /// Of them, harvested from missions (`campaign --harvest`).
    pub mission_recordings: usize,
}

/// A data set read back.
#[derive(Debug, Default)]
pub struct LoadedSplit {
    /// Training windows.
    pub train: SplitExamples,
    /// Validation windows.
    pub validation: SplitExamples,
    /// Test windows.
    pub test: SplitExamples,
}

fn recordings_in(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    if !dir.is_dir() {
        bail!("data set folder {} does not exist", dir.display());
    }
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("listing {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "mcap"))
        .collect();
    paths.sort();
    if paths.is_empty() {
        bail!("data set folder {} holds no .mcap recording", dir.display());
    }
    Ok(paths)
}

/// Reads every recording under `dir` (in parallel) into windows (from each
/// segment's contact onset by `contact`); `keep` chooses the splits to read.
pub fn load_split(
    dir: &Path,
    representation: &RepresentationConfig,
    windowing: &WindowingConfig,
    contact: &ContactConfig,
    keep: &[Split],
) -> anyhow::Result<LoadedSplit> {
    let paths = recordings_in(dir)?;
    let read: Vec<Option<RecordingWindows>> = paths
        .par_iter()
        .map(|path| {
            let rec = LoadedRecording::read(path)?;
            if !keep.contains(&rec.labels.split) {
                return Ok(None);
            }
            let labels = &rec.labels;
            let examples = rec
                .examples(representation, windowing, contact, path)?
                .into_iter()
                .map(|(si, e)| {
                    let origin = Origin {
                        source: labels.source,
                        seed: labels.seed,
                        segment: si,
                        kind: labels.segments[si].kind,
                    };
                    (origin, e)
                })
                .collect();
            Ok(Some((labels.split, labels.source, examples)))
        })
        .collect::<anyhow::Result<_>>()?;
    let mut out = LoadedSplit::default();
    for (split, source, examples) in read.into_iter().flatten() {
        let target = match split {
            Split::Train => &mut out.train,
            Split::Validation => &mut out.validation,
            Split::Test => &mut out.test,
        };
        target.recordings += 1;
        if source == RecordingSource::Mission {
            target.mission_recordings += 1;
        }
        for (origin, e) in examples {
            target.origins.push(origin);
            target.examples.push(e);
        }
    }
    Ok(out)
}
