//! `handsight replay FILE --rerun-perception`: feeds a recording's
//! observations back through perception and the learned classifier and
//! checks that every recorded belief comes out again.
//!
//! For each belief (an `object` and a `weight` message on
//! `/perception/beliefs`) the frames of its hands logged in its time span
//! `[start, end]` are turned into features (`frame_features`, with the
//! representation recorded in the mission's metadata), cut into windows
//! (the recorded windowing), classified and voted (`classify_push`), as
//! the mission did. The learned classifier is deterministic, so the
//! decisions (object and weight class) and the window count must match
//! exactly, and the vote confidences to [`CONFIDENCE_TOLERANCE`] (they are
//! recorded as `float32`, and a batch of another size may round the last
//! bits differently).
//!
//! Frames are kept for [`FRAME_HORIZON_S`] before the newest one, so
//! memory stays bounded however long the recording; a belief whose span
//! starts earlier is reported as not checkable.

use std::collections::VecDeque;
use std::fmt;
use std::io::Read;
use std::path::Path;

use anyhow::{bail, Context};
use handsight_bridge::mcap::msgs::handsight_msgs::ClassifierBelief;
use handsight_bridge::mcap::topics::BELIEFS;
use handsight_bridge::mcap::{ns_to_time_s, ObservationAssembler, ReadStop, RecordingReader};
use handsight_perception::{
    classify_push, frame_features, Availability, ClassifierKind, LearnedClassifier, VoteOutcome,
    WeightClass,
};
use handsight_robot::{Hand, Observation, PerHand};

use super::belief_messages::{recorded_belief, RecordedBelief};
use super::metadata::RecordingMetadata;

/// Largest accepted difference of a vote confidence (a probability).
pub const CONFIDENCE_TOLERANCE: f32 = 1e-4;
/// How far back (s, robot time) frames are kept for the beliefs to come.
pub const FRAME_HORIZON_S: f64 = 120.0;

/// One belief's re-run.
#[derive(Clone, Debug, PartialEq)]
pub struct BeliefCheck {
    /// The recorded belief.
    pub belief: RecordedBelief,
    /// Frames found in its span.
    pub frames: usize,
    /// Every difference found, in words; empty when reproduced.
    pub differences: Vec<String>,
}

impl fmt::Display for BeliefCheck {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let b = &self.belief;
        let hands: Vec<&str> = b.hands.iter().map(|h| h.name()).collect();
        write!(
            f,
            "t = {:.3} s, contact {} push {} ({}, {}, frames {:.3}-{:.3} s): ",
            ns_to_time_s(b.log_time_ns),
            b.contact_id,
            b.push_index,
            b.stage,
            hands.join("+"),
            ns_to_time_s(b.start_ns),
            ns_to_time_s(b.end_ns),
        )?;
        if self.differences.is_empty() {
            write!(f, "reproduced ({} windows)", b.windows)
        } else {
            write!(f, "DIFFERENT: {}", self.differences.join("; "))
        }
    }
}

/// The whole re-run.
#[derive(Debug)]
pub struct RerunReport {
    /// Each belief, in recording order.
    pub checks: Vec<BeliefCheck>,
    /// Frames rebuilt from the recording.
    pub frames: u64,
    /// Where reading stopped early, for a damaged file.
    pub stop: Option<ReadStop>,
}

impl RerunReport {
    /// Beliefs that were not reproduced.
    pub fn differing(&self) -> usize {
        self.checks
            .iter()
            .filter(|c| !c.differences.is_empty())
            .count()
    }
}

/// The classifier for a recording: `model_dir` if given, else the model
/// its result metadata names (`learned:<dir>`). A calibrated-classifier
/// recording cannot be re-run: it sampled from the simulator's ground
/// truth, which the recording does not hold.
pub fn classifier_for(
    metadata: &RecordingMetadata,
    model_dir: Option<&Path>,
    file: &str,
) -> anyhow::Result<LearnedClassifier> {
    let named = metadata.classifier.as_deref();
    if named == Some("calibrated")
        || metadata.mission_classifier_kind.as_deref() == Some("calibrated")
        || (metadata.perception.classifier == ClassifierKind::Calibrated && model_dir.is_none())
    {
        bail!(
            "{file}: the mission used the calibrated classifier, which samples its beliefs from \
             the simulator's ground truth; they cannot be recomputed from the recorded frames \
             (only a learned-classifier recording can be re-run)"
        );
    }
    let dir = match (model_dir, named) {
        (Some(dir), _) => dir.to_path_buf(),
        (None, Some(name)) => match name.strip_prefix("learned:") {
            Some(dir) => dir.into(),
            None => bail!("{file}: classifier {name:?} is not `learned:<dir>`; give --model DIR"),
        },
        (None, None) => bail!(
            "{file}: the recording does not name its classifier (no result metadata: the run did \
             not finish); give --model DIR"
        ),
    };
    LearnedClassifier::load(&dir).with_context(|| format!("loading the model {}", dir.display()))
}

/// Re-runs every belief of the recording read by `reader` with
/// `classifier` and the perception configuration `perception`. Each
/// rebuilt frame, in order, goes through `correct` first: the mission
/// classifies the skin after its per-cell force baseline is subtracted,
/// and that baseline follows every frame from the start (pass the
/// identity for a recording without one).
pub fn rerun_beliefs<R: Read>(
    reader: &mut RecordingReader<R>,
    metadata: &RecordingMetadata,
    classifier: &mut LearnedClassifier,
    correct: &mut dyn FnMut(Observation) -> Observation,
) -> anyhow::Result<RerunReport> {
    classifier
        .check_representation(&metadata.perception.representation)
        .context("the recorded mission's perception config against the model")?;
    let mut assembler = ObservationAssembler::new();
    let mut frames: VecDeque<Observation> = VecDeque::new();
    let mut pending_object: Option<(ClassifierBelief, u64)> = None;
    let mut checks = Vec::new();
    for message in reader.by_ref() {
        if let Some(obs) = assembler.push(&message)? {
            let horizon = obs.time_s - FRAME_HORIZON_S;
            while frames.front().is_some_and(|f| f.time_s < horizon) {
                frames.pop_front();
            }
            frames.push_back(correct(obs));
            continue;
        }
        if &*message.topic != BELIEFS {
            continue;
        }
        let belief: ClassifierBelief = message.decode()?;
        let at = ns_to_time_s(message.log_time_ns);
        match pending_object.take() {
            None => pending_object = Some((belief, message.log_time_ns)),
            Some((object, log_time_ns)) => {
                let recorded = recorded_belief(&object, &belief, log_time_ns)
                    .with_context(|| format!("{BELIEFS} at {at:.3} s"))?;
                checks.push(check_belief(recorded, &frames, metadata, classifier)?);
            }
        }
    }
    assembler.finish();
    Ok(RerunReport {
        checks,
        frames: assembler.frames(),
        stop: reader.stop().cloned(),
    })
}

fn check_belief(
    belief: RecordedBelief,
    frames: &VecDeque<Observation>,
    metadata: &RecordingMetadata,
    classifier: &mut LearnedClassifier,
) -> anyhow::Result<BeliefCheck> {
    let perception = &metadata.perception;
    let object_name = |i: usize| metadata.class_names.get(i).map_or("?", |n| n.as_str());
    let weight_name = |i: usize| WeightClass::from_index(i).map_or("?", |w| w.name());
    let mut differences = Vec::new();
    let start_s = ns_to_time_s(belief.start_ns);
    let end_s = ns_to_time_s(belief.end_ns);
    if frames.front().is_some_and(|f| f.time_s > start_s) {
        differences.push(format!(
            "not checkable: its frames start at {start_s:.3} s, before the {FRAME_HORIZON_S} s \
             of frames kept (or before the recording's first frame)"
        ));
    }
    let active = PerHand::from_fn(|h: Hand| belief.hands.contains(&h));
    let mut features = Vec::new();
    let mut mask = None;
    for obs in frames
        .iter()
        .filter(|f| (start_s..=end_s).contains(&f.time_s))
    {
        let hands = PerHand::from_fn(|h| active[h].then(|| &obs.hands[h]));
        let (f, m) = frame_features(hands, &perception.representation)
            .with_context(|| format!("frame at {:.3} s", obs.time_s))?;
        features.push(f);
        mask = Some(m);
    }
    let frame_count = features.len();
    let Some(mask) = mask else {
        differences.push(format!("no recorded frames in {start_s:.3}-{end_s:.3} s"));
        return Ok(BeliefCheck {
            belief,
            frames: 0,
            differences,
        });
    };
    let result = classify_push(
        classifier,
        &features,
        mask,
        Availability::all(),
        &perception.windowing,
        &perception.contact,
    )?;
    if result.posteriors.len() != belief.windows as usize {
        differences.push(format!(
            "{} windows recorded, {} recomputed from {frame_count} frames",
            belief.windows,
            result.posteriors.len()
        ));
    }
    match result.vote {
        VoteOutcome::NoWindows => differences.push("recomputed: no window to vote on".into()),
        VoteOutcome::Decided(vote) => {
            let heads = [
                (
                    "object",
                    belief.object,
                    belief.object_confidence,
                    vote.object,
                ),
                (
                    "weight",
                    belief.weight,
                    belief.weight_confidence,
                    vote.weight,
                ),
            ];
            for (head, class, confidence, recomputed) in heads {
                if recomputed.class != class {
                    let name = |i| match head {
                        "object" => object_name(i),
                        _ => weight_name(i),
                    };
                    differences.push(format!(
                        "{head} class {class} ({}) recorded, {} ({}) recomputed",
                        name(class),
                        recomputed.class,
                        name(recomputed.class)
                    ));
                }
                let delta = (recomputed.confidence as f32 - confidence).abs();
                if delta.is_nan() || delta > CONFIDENCE_TOLERANCE {
                    differences.push(format!(
                        "{head} confidence {confidence:.6} recorded, {:.6} recomputed \
                         (tolerance {CONFIDENCE_TOLERANCE})",
                        recomputed.confidence
                    ));
                }
            }
        }
    }
    Ok(BeliefCheck {
        belief,
        frames: frame_count,
        differences,
    })
}
