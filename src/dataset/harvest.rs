//! Classifier data from simulated missions (`handsight campaign
//! --harvest DIR`): every push, re-push and verification squeeze a mission
//! classified, written as a data-set recording with its true label, so the
//! classifier can be trained and judged on what missions really show it
//! (clutter, objects pushed into each other, contacts met at any point of
//! the hand), not only on the generator's scripted single-object scenes.
//!
//! Each cycle the harvest keeps the mission's baseline-corrected
//! observation (what the classifier read) and which objects each hand
//! touched by the simulator's truth. When a classification finishes, the
//! frames of its span are written and the segment is labelled with the
//! object every active hand touched in the most frames; a span in which no
//! object was touched by all its hands for [`MIN_TOUCH_FRAMES`] frames is
//! dropped (its windows would be empty space under an object's label), as
//! the generator drops its misses.

use std::collections::{BTreeMap, VecDeque};
use std::path::{Path, PathBuf};

use anyhow::Context;
use handsight_behaviors::mission::{BeliefEvent, BeliefStage, Mission};
use handsight_perception::Label;
use handsight_robot::{Hand, Observation, PerHand};
use handsight_sim::SimRobot;

use super::episode::MIN_TOUCH_FRAMES;
use super::recording::{
    segment_time_ns, RecordingSource, RecordingSummary, RecordingWriter, Segment, SegmentKind,
};
use super::Split;
use crate::truth_source::SimTruth;

/// How long frames are kept for a classification still to come, s of
/// robot time (a push lasts 2-5 s, a verification squeeze under 10 s).
pub const HARVEST_HORIZON_S: f64 = 30.0;

/// One kept cycle.
struct Kept {
    observation: Observation,
    /// Per hand, the scene indices of the objects it touched.
    touched: PerHand<Vec<usize>>,
}

/// One mission's harvest into one recording.
pub struct MissionHarvest {
    path: PathBuf,
    writer: RecordingWriter,
    seed: u64,
    split: Split,
    truth: SimTruth,
    /// The true label of each scene object, scene order.
    labels: Vec<Label>,
    kept: VecDeque<Kept>,
    /// Last frame written per hand, ns.
    written_ns: PerHand<Option<u64>>,
    segments: Vec<Segment>,
    dropped: usize,
}

impl MissionHarvest {
    /// A harvest of the mission with `seed` over `robot` (before its first
    /// step) into the recording `path`, labelled as split `split`.
    pub fn create(
        path: &Path,
        seed: u64,
        split: Split,
        truth: SimTruth,
        robot: &SimRobot,
    ) -> anyhow::Result<Self> {
        let start = robot.ground_truth();
        let labels = (0..start.objects.len())
            .map(|i| truth.label_of(&start, i))
            .collect();
        Ok(Self {
            path: path.to_path_buf(),
            writer: RecordingWriter::create(path)?,
            seed,
            split,
            truth,
            labels,
            kept: VecDeque::new(),
            written_ns: PerHand::new(None, None),
            segments: Vec::new(),
            dropped: 0,
        })
    }

    /// Takes the cycle `mission` has just run: keeps its frame and writes
    /// every classification it finished.
    pub fn observe(&mut self, mission: &Mission<SimRobot>) -> anyhow::Result<()> {
        let truth = mission.robot().ground_truth();
        let observation = mission.corrected_observation().clone();
        let horizon = observation.time_s - HARVEST_HORIZON_S;
        while self
            .kept
            .front()
            .is_some_and(|k| k.observation.time_s < horizon)
        {
            self.kept.pop_front();
        }
        let touched = PerHand::from_fn(|h: Hand| {
            truth.hand_contacts_n[h]
                .iter()
                .map(|(i, _)| *i)
                .collect::<Vec<_>>()
        });
        self.kept.push_back(Kept {
            observation,
            touched,
        });
        for belief in &mission.cycle().beliefs {
            self.take(belief)
                .with_context(|| format!("harvesting into {}", self.path.display()))?;
        }
        Ok(())
    }

    fn take(&mut self, belief: &BeliefEvent) -> anyhow::Result<()> {
        let kind = match (belief.stage, belief.push_index) {
            (BeliefStage::Verification, _) => SegmentKind::Squeeze,
            (BeliefStage::SingleHand, 1) => SegmentKind::Push,
            (BeliefStage::SingleHand, _) => SegmentKind::Repush,
        };
        let (start_ns, end_ns) = (
            segment_time_ns(belief.start_time_s),
            segment_time_ns(belief.end_time_s),
        );
        let in_span =
            |k: &&Kept| (start_ns..=end_ns).contains(&segment_time_ns(k.observation.time_s));
        let starts_late = self
            .kept
            .front()
            .is_none_or(|k| segment_time_ns(k.observation.time_s) > start_ns);
        if starts_late {
            self.dropped += 1;
            return Ok(());
        }
        // Frames in which every hand of the classification touched each object.
        let mut touch_frames: BTreeMap<usize, usize> = BTreeMap::new();
        for k in self.kept.iter().filter(in_span) {
            let first = &k.touched[belief.hands[0]];
            for &i in first {
                if belief.hands.iter().all(|h| k.touched[*h].contains(&i)) {
                    *touch_frames.entry(i).or_default() += 1;
                }
            }
        }
        let best = touch_frames
            .iter()
            .max_by_key(|(i, n)| (**n, std::cmp::Reverse(**i)))
            .map(|(i, n)| (*i, *n));
        let Some((object, _)) = best.filter(|(_, n)| *n >= MIN_TOUCH_FRAMES) else {
            self.dropped += 1;
            return Ok(());
        };
        let Some(&label) = self.labels.get(object) else {
            self.dropped += 1;
            return Ok(());
        };
        for k in self.kept.iter().filter(in_span) {
            let ns = segment_time_ns(k.observation.time_s);
            for &hand in &belief.hands {
                if self.written_ns[hand].is_none_or(|w| ns > w) {
                    self.writer.write_hand(
                        k.observation.time_s,
                        hand,
                        &k.observation.hands[hand],
                    )?;
                    self.written_ns[hand] = Some(ns);
                }
            }
        }
        self.segments.push(Segment {
            start_ns,
            end_ns,
            hands: belief.hands.iter().map(|h| h.name().to_string()).collect(),
            kind,
            object_class: label.object,
            object_name: self.truth.object_name(label.object).to_string(),
            weight_class: label.weight,
        });
        Ok(())
    }

    /// Writes the labels and closes the recording. Its `dropped` counts
    /// the classifications no object was touched in long enough by all
    /// their hands, or whose span began before the horizon.
    pub fn finish(self) -> anyhow::Result<RecordingSummary> {
        self.writer
            .finish_segments(
                self.seed,
                self.split,
                RecordingSource::Mission,
                self.segments,
                self.dropped,
            )
            .with_context(|| format!("finishing {}", self.path.display()))
    }
}
