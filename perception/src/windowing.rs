//! Sliding windows over a push trajectory (paper Sec. III-C a): windows of
//! `T = 100` frames every `S = 40` frames.
//!
//! A trajectory of `n` frames gives windows starting at `0, S, 2S, ...` for
//! as long as a whole window fits: `floor((n - T) / S) + 1` windows when
//! `n >= T`, none when `n < T`. Frames after the last whole window are not
//! classified (at most `S - 1` of them); a trajectory shorter than `T` gives
//! no window at all, which is an outcome ([`crate::VoteOutcome::NoWindows`]),
//! not an error: the mission pushes again.
//!
//! A trajectory is windowed from its contact onset ([`contact_onset`]): a
//! re-push starts a few centimetres off the object, and the frames before
//! the skin first feels it carry nothing about the object (a fifth of the
//! re-push windows of the simulated data set had under 10 frames of
//! contact). Data set and mission cut the same way.

use serde::{Deserialize, Serialize};

use crate::error::bad_config;
use crate::{ContactConfig, FrameFeatures, PerceptionError, CELLS};

/// Window length and stride, in frames (100 Hz frames on the paper's robot).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindowingConfig {
    /// Frames per window, `T` (paper: 100).
    pub length_frames: usize,
    /// Frames between window starts, `S` (paper: 40).
    pub stride_frames: usize,
}

impl Default for WindowingConfig {
    fn default() -> Self {
        Self {
            length_frames: 100,
            stride_frames: 40,
        }
    }
}

impl WindowingConfig {
    /// Checks `length_frames` in `[1, 10000]` and `stride_frames` in `[1, length_frames]`.
    pub fn validate(&self) -> Result<(), PerceptionError> {
        if !(1..=10_000).contains(&self.length_frames) {
            return Err(bad_config(
                "windowing.length_frames",
                self.length_frames,
                "[1, 10000]",
            ));
        }
        if !(1..=self.length_frames).contains(&self.stride_frames) {
            return Err(bad_config(
                "windowing.stride_frames",
                self.stride_frames,
                "[1, windowing.length_frames]",
            ));
        }
        Ok(())
    }

    /// The first frame of every window over a trajectory of `frames` frames.
    pub fn starts(&self, frames: usize) -> impl Iterator<Item = usize> {
        let count = self.count(frames);
        let stride = self.stride_frames;
        (0..count).map(move |i| i * stride)
    }

    /// How many windows a trajectory of `frames` frames gives.
    pub fn count(&self, frames: usize) -> usize {
        if frames < self.length_frames || self.stride_frames == 0 {
            0
        } else {
            (frames - self.length_frames) / self.stride_frames + 1
        }
    }

    /// The windows of `trajectory`, each a slice of `length_frames` frames.
    pub fn windows<'a, F>(&self, trajectory: &'a [F]) -> impl Iterator<Item = &'a [F]> + 'a {
        let t = self.length_frames;
        self.starts(trajectory.len())
            .map(move |s| &trajectory[s..s + t])
    }
}

/// The first frame in which a cell of an active hand is in contact (force
/// above `contact.force_threshold_n` or raw proximity above
/// `contact.proximity_threshold`, as [`crate::detect_contacts`] decides);
/// 0 when no frame is, so that a push into empty space (a negative) keeps
/// all its frames.
pub fn contact_onset(frames: &[FrameFeatures], contact: &ContactConfig) -> usize {
    let in_contact = |f: &FrameFeatures| {
        (0..CELLS).any(|i| {
            f.raw_skin[i] as f64 > contact.proximity_threshold
                || f.raw_skin[CELLS + i] as f64 > contact.force_threshold_n
        })
    };
    frames.iter().position(in_contact).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_contact_onset_is_the_first_frame_a_cell_feels_the_object() {
        let c = ContactConfig::default();
        let mut frames = vec![FrameFeatures::default(); 6];
        assert_eq!(contact_onset(&frames, &c), 0, "no contact: every frame");
        frames[4].raw_skin[CELLS + 50] = (c.force_threshold_n + 0.01) as f32;
        assert_eq!(contact_onset(&frames, &c), 4, "a force");
        frames[2].raw_skin[3] = (c.proximity_threshold - 0.01) as f32;
        assert_eq!(
            contact_onset(&frames, &c),
            4,
            "below the threshold: not yet"
        );
        frames[3].raw_skin[3] = (c.proximity_threshold + 0.01) as f32;
        assert_eq!(contact_onset(&frames, &c), 3, "a proximity");
        assert_eq!(contact_onset(&[], &c), 0);
    }

    #[test]
    fn window_counts_at_the_edges() {
        let w = WindowingConfig::default();
        assert_eq!(w.count(0), 0);
        assert_eq!(w.count(99), 0, "shorter than T: no window");
        assert_eq!(w.starts(100).collect::<Vec<_>>(), vec![0], "exactly T: one");
        assert_eq!(w.count(139), 1);
        assert_eq!(w.starts(140).collect::<Vec<_>>(), vec![0, 40]);
        // A 2 s push at 100 Hz: windows at 0, 40, 80 (the paper's ~3).
        assert_eq!(w.starts(200).collect::<Vec<_>>(), vec![0, 40, 80]);
        let traj: Vec<usize> = (0..200).collect();
        let windows: Vec<&[usize]> = w.windows(&traj).collect();
        assert_eq!(windows.len(), 3);
        assert_eq!(windows[2][0], 80);
        assert_eq!(windows[2].len(), 100);
        assert_eq!(*windows[2].last().unwrap(), 179);
    }

    #[test]
    fn bad_configs_name_the_field() {
        let e = WindowingConfig {
            length_frames: 100,
            stride_frames: 0,
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("windowing.stride_frames"), "{e}");
        let e = WindowingConfig {
            length_frames: 10,
            stride_frames: 11,
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("stride_frames"), "{e}");
        WindowingConfig::default().validate().unwrap();
    }
}
