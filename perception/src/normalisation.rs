//! Normalisation statistics fitted on training windows (Sec. III-C e):
//! point clouds per-channel min-max; skin and wrist wrenches mean-std; pose
//! translation min-max with the quaternion renormalised to unit norm. The
//! raw skin signals are LayerNorm-ed per frame inside the network; before
//! that each of their three channels (proximity, force in N, distance in m)
//! is standardised over the active hands' cells, so that the LayerNorm sees
//! comparable units: unscaled, a 2 N force would set a frame's spread and
//! squash the distance channel (a few cm, the shape cue) to nothing, and a
//! frame without contact would have its noise blown up. Saved as JSON next
//! to the model.

// Channels are indexed in step across data and statistics arrays.
#![allow(clippy::needless_range_loop)]

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::{
    PerceptionError, Window, CELLS, POINT_FEATURES, POSE_FEATURES, RAW_SKIN_FEATURES,
    SKIN_WRENCH_FEATURES, WRIST_WRENCH_FEATURES,
};

/// Channels of the raw skin signals (proximity, force, distance).
const RAW_SKIN_CHANNELS: usize = RAW_SKIN_FEATURES / CELLS;

/// A range or a standard deviation below this is taken as 1 (a channel that
/// never changed in training is passed through shifted, not blown up).
const MIN_SPREAD: f64 = 1e-9;

/// The fitted statistics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormalisationStats {
    /// Per-channel minimum of the active points (`x, y, z, r, g, b`).
    pub point_min: [f64; POINT_FEATURES],
    /// Per-channel maximum of the active points.
    pub point_max: [f64; POINT_FEATURES],
    /// Mean of each raw skin channel (proximity, force N, distance m) over
    /// the active hands' cells.
    pub raw_skin_mean: [f64; RAW_SKIN_CHANNELS],
    /// Standard deviation of each raw skin channel.
    pub raw_skin_std: [f64; RAW_SKIN_CHANNELS],
    /// Mean of each skin wrench channel.
    pub skin_wrench_mean: [f64; SKIN_WRENCH_FEATURES],
    /// Standard deviation of each skin wrench channel.
    pub skin_wrench_std: [f64; SKIN_WRENCH_FEATURES],
    /// Mean of each wrist wrench channel.
    pub wrist_wrench_mean: [f64; WRIST_WRENCH_FEATURES],
    /// Standard deviation of each wrist wrench channel.
    pub wrist_wrench_std: [f64; WRIST_WRENCH_FEATURES],
    /// Minimum of the pose translation, m.
    pub translation_min_m: [f64; 3],
    /// Maximum of the pose translation, m.
    pub translation_max_m: [f64; 3],
}

impl NormalisationStats {
    /// Fits the statistics on `windows` (all of them valid, at least one).
    pub fn fit<'a>(windows: impl IntoIterator<Item = &'a Window>) -> Result<Self, PerceptionError> {
        let mut point_min = [f64::INFINITY; POINT_FEATURES];
        let mut point_max = [f64::NEG_INFINITY; POINT_FEATURES];
        let mut raw_skin = Moments::<RAW_SKIN_CHANNELS>::default();
        let mut skin = Moments::<SKIN_WRENCH_FEATURES>::default();
        let mut wrist = Moments::<WRIST_WRENCH_FEATURES>::default();
        let mut translation_min_m = [f64::INFINITY; 3];
        let mut translation_max_m = [f64::NEG_INFINITY; 3];
        let mut count = 0;
        for w in windows {
            w.validate()?;
            count += 1;
            for frame in w.point_cloud.chunks_exact(CELLS * POINT_FEATURES) {
                for (cell, point) in frame.chunks_exact(POINT_FEATURES).enumerate() {
                    if !w.hand_mask[cell] {
                        continue;
                    }
                    for c in 0..POINT_FEATURES {
                        point_min[c] = point_min[c].min(point[c] as f64);
                        point_max[c] = point_max[c].max(point[c] as f64);
                    }
                }
            }
            for frame in w.raw_skin.chunks_exact(RAW_SKIN_FEATURES) {
                for cell in (0..CELLS).filter(|&c| w.hand_mask[c]) {
                    raw_skin.add(&std::array::from_fn::<f32, RAW_SKIN_CHANNELS, _>(|k| {
                        frame[k * CELLS + cell]
                    }));
                }
            }
            skin.add(&w.skin_wrenches);
            wrist.add(&w.wrist_wrench);
            for pose in w.pose.chunks_exact(POSE_FEATURES) {
                for c in 0..3 {
                    translation_min_m[c] = translation_min_m[c].min(pose[c] as f64);
                    translation_max_m[c] = translation_max_m[c].max(pose[c] as f64);
                }
            }
        }
        if count == 0 {
            return Err(PerceptionError::BadInput {
                what: "normalisation fit".into(),
                reason: "no training window".into(),
            });
        }
        if point_min[0].is_infinite() {
            point_min = [0.0; POINT_FEATURES];
            point_max = [1.0; POINT_FEATURES];
        }
        // An axis the training data barely varies (the hand's height on a
        // sweep) is widened round its centre: min-max over a few mm would
        // turn a pose 2 cm off that height into tens of normalised units.
        for c in 0..3 {
            let (lo, hi) = (translation_min_m[c], translation_max_m[c]);
            if hi - lo < MIN_TRANSLATION_RANGE_M {
                let centre = 0.5 * (lo + hi);
                translation_min_m[c] = centre - 0.5 * MIN_TRANSLATION_RANGE_M;
                translation_max_m[c] = centre + 0.5 * MIN_TRANSLATION_RANGE_M;
            }
        }
        let (raw_skin_mean, raw_skin_std) = raw_skin.mean_std();
        let (skin_wrench_mean, skin_wrench_std) = skin.mean_std();
        let (wrist_wrench_mean, wrist_wrench_std) = wrist.mean_std();
        Ok(Self {
            point_min,
            point_max,
            raw_skin_mean,
            raw_skin_std,
            skin_wrench_mean,
            skin_wrench_std,
            wrist_wrench_mean,
            wrist_wrench_std,
            translation_min_m,
            translation_max_m,
        })
    }

    /// A normalised copy of `window`. Inactive points and the inactive
    /// hand's raw skin entries are set to zero.
    pub fn apply(&self, window: &Window) -> Result<Window, PerceptionError> {
        window.validate()?;
        let mut w = window.clone();
        for frame in w.point_cloud.chunks_exact_mut(CELLS * POINT_FEATURES) {
            for (cell, point) in frame.chunks_exact_mut(POINT_FEATURES).enumerate() {
                for c in 0..POINT_FEATURES {
                    point[c] = if window.hand_mask[cell] {
                        min_max(point[c], self.point_min[c], self.point_max[c])
                    } else {
                        0.0
                    };
                }
            }
        }
        for frame in w.raw_skin.chunks_exact_mut(RAW_SKIN_FEATURES) {
            for k in 0..RAW_SKIN_CHANNELS {
                for cell in 0..CELLS {
                    let v = &mut frame[k * CELLS + cell];
                    *v = if window.hand_mask[cell] {
                        ((*v as f64 - self.raw_skin_mean[k]) / spread(self.raw_skin_std[k])) as f32
                    } else {
                        0.0
                    };
                }
            }
        }
        for frame in w.skin_wrenches.chunks_exact_mut(SKIN_WRENCH_FEATURES) {
            for c in 0..SKIN_WRENCH_FEATURES {
                frame[c] = ((frame[c] as f64 - self.skin_wrench_mean[c])
                    / spread(self.skin_wrench_std[c])) as f32;
            }
        }
        for frame in w.wrist_wrench.chunks_exact_mut(WRIST_WRENCH_FEATURES) {
            for c in 0..WRIST_WRENCH_FEATURES {
                frame[c] = ((frame[c] as f64 - self.wrist_wrench_mean[c])
                    / spread(self.wrist_wrench_std[c])) as f32;
            }
        }
        for (t, pose) in w.pose.chunks_exact_mut(POSE_FEATURES).enumerate() {
            for c in 0..3 {
                pose[c] = min_max(
                    pose[c],
                    self.translation_min_m[c],
                    self.translation_max_m[c],
                );
            }
            normalise_quaternion(&mut pose[3..7]).map_err(|norm| PerceptionError::BadInput {
                what: format!("window.pose[{t}] quaternion"),
                reason: format!("norm {norm} cannot be normalised"),
            })?;
        }
        Ok(w)
    }

    /// Writes the statistics as JSON to `path`.
    pub fn save(&self, path: &Path) -> Result<(), PerceptionError> {
        let text = serde_json::to_string_pretty(self).map_err(|e| PerceptionError::BadFile {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        std::fs::write(path, text).map_err(|source| PerceptionError::Io {
            path: path.display().to_string(),
            source,
        })
    }

    /// Reads statistics written by [`save`](Self::save); a missing file is an
    /// [`PerceptionError::Io`] naming it.
    pub fn load(path: &Path) -> Result<Self, PerceptionError> {
        let text = std::fs::read_to_string(path).map_err(|source| PerceptionError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let stats: Self = serde_json::from_str(&text).map_err(|e| PerceptionError::BadFile {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        let all = stats
            .point_min
            .iter()
            .chain(&stats.point_max)
            .chain(&stats.raw_skin_mean)
            .chain(&stats.raw_skin_std)
            .chain(&stats.skin_wrench_mean)
            .chain(&stats.skin_wrench_std)
            .chain(&stats.wrist_wrench_mean)
            .chain(&stats.wrist_wrench_std)
            .chain(&stats.translation_min_m)
            .chain(&stats.translation_max_m);
        if all.clone().any(|v| !v.is_finite()) {
            return Err(PerceptionError::BadFile {
                path: path.display().to_string(),
                reason: "a statistic is not finite".into(),
            });
        }
        Ok(stats)
    }
}

fn spread(s: f64) -> f64 {
    if s < MIN_SPREAD {
        1.0
    } else {
        s
    }
}

/// The narrowest min-max range of a pose translation axis, m.
pub const MIN_TRANSLATION_RANGE_M: f64 = 0.2;

fn min_max(v: f32, lo: f64, hi: f64) -> f32 {
    ((v as f64 - lo) / spread(hi - lo)) as f32
}

/// Normalises `q` (4 entries) in place; the norm when it is too small.
pub(crate) fn normalise_quaternion(q: &mut [f32]) -> Result<(), f32> {
    let norm = q.iter().map(|v| v * v).sum::<f32>().sqrt();
    if norm.is_nan() || norm <= 1e-6 {
        return Err(norm);
    }
    q.iter_mut().for_each(|v| *v /= norm);
    Ok(())
}

#[derive(Clone, Copy)]
struct Moments<const K: usize> {
    n: f64,
    sum: [f64; K],
    sum_sq: [f64; K],
}

impl<const K: usize> Default for Moments<K> {
    fn default() -> Self {
        Self {
            n: 0.0,
            sum: [0.0; K],
            sum_sq: [0.0; K],
        }
    }
}

impl<const K: usize> Moments<K> {
    fn add(&mut self, data: &[f32]) {
        for frame in data.chunks_exact(K) {
            self.n += 1.0;
            for c in 0..K {
                let v = frame[c] as f64;
                self.sum[c] += v;
                self.sum_sq[c] += v * v;
            }
        }
    }

    fn mean_std(&self) -> ([f64; K], [f64; K]) {
        let mut mean = [0.0; K];
        let mut std = [1.0; K];
        if self.n > 0.0 {
            for c in 0..K {
                mean[c] = self.sum[c] / self.n;
                std[c] = (self.sum_sq[c] / self.n - mean[c] * mean[c])
                    .max(0.0)
                    .sqrt();
            }
        }
        (mean, std)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Availability, FrameFeatures};

    #[test]
    fn fitted_statistics_normalise_the_training_data() {
        let mut frames = vec![FrameFeatures::default(); 2];
        frames[0].point_cloud[0] = [0.1, 0.2, 0.3, 0.0, 0.5, 0.0];
        frames[1].point_cloud[0] = [0.3, 0.2, 0.5, 1.0, 0.5, 0.5];
        frames[0].raw_skin[CELLS] = 2.0; // cell 0's force
        frames[0].raw_skin[CELLS + 50] = 9.0; // an inactive cell: ignored, then zero
        frames[0].skin_wrenches[0] = 1.0;
        frames[1].skin_wrenches[0] = 3.0;
        frames[0].pose = [0.0, 1.0, 2.0, 0.0, 0.0, 0.0, 2.0];
        frames[1].pose = [1.0, 1.0, 4.0, 0.0, 0.0, 0.0, 1.0];
        let mut mask = [false; CELLS];
        mask[0] = true;
        mask[1] = true;
        let w = Window::from_frames(&frames, mask, Availability::all()).unwrap();
        let s = NormalisationStats::fit([&w]).unwrap();
        assert_eq!(s.point_min[0], 0.0, "cell 1's zeros count: it is active");
        assert!((s.point_max[0] - 0.3).abs() < 1e-7);
        assert!((s.skin_wrench_mean[0] - 2.0).abs() < 1e-12);
        assert!((s.skin_wrench_std[0] - 1.0).abs() < 1e-12);
        // Force channel over the active cells 0 and 1 of both frames:
        // 2, 0, 0, 0: mean 0.5, std sqrt(0.75).
        assert!((s.raw_skin_mean[1] - 0.5).abs() < 1e-12);
        assert!((s.raw_skin_std[1] - 0.75f64.sqrt()).abs() < 1e-12);
        assert_eq!((s.raw_skin_mean[0], s.raw_skin_std[0]), (0.0, 0.0));
        let n = s.apply(&w).unwrap();
        let force_sd = 0.75f32.sqrt();
        assert!((n.raw_skin[CELLS] - 1.5 / force_sd).abs() < 1e-6);
        assert!((n.raw_skin[CELLS + 1] + 0.5 / force_sd).abs() < 1e-6);
        assert_eq!(n.raw_skin[CELLS + 50], 0.0, "the inactive cell is zero");
        assert!((n.point_cloud[0] - 0.1 / 0.3).abs() < 1e-6);
        assert_eq!(n.point_cloud[2 * 6], 0.0, "inactive points are zero");
        assert!((n.skin_wrenches[0] + 1.0).abs() < 1e-6);
        assert!((n.skin_wrenches[12] - 1.0).abs() < 1e-6);
        // x spans 1 m and z 2 m: min-max. y never varies (1.0 in both
        // frames): widened to MIN_TRANSLATION_RANGE_M round it, so it
        // normalises to the middle, 0.5.
        assert_eq!(s.translation_min_m[1], 1.0 - 0.5 * MIN_TRANSLATION_RANGE_M);
        assert_eq!(s.translation_max_m[1], 1.0 + 0.5 * MIN_TRANSLATION_RANGE_M);
        assert_eq!(&n.pose[..7], &[0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 1.0]);
        assert_eq!(n.pose[9], 1.0);
        assert_eq!(n.pose[8], 0.5);
        let dir = std::env::temp_dir().join(format!("hs-norm-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("normalisation.json");
        s.save(&path).unwrap();
        assert_eq!(NormalisationStats::load(&path).unwrap(), s);
        let missing = NormalisationStats::load(&dir.join("nope.json")).unwrap_err();
        assert!(
            matches!(missing, PerceptionError::Io { .. })
                && missing.to_string().contains("nope.json")
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
