//! The paper's modality-aware augmentations (Sec. III-C f), applied to a
//! normalised window during training: point clouds get XYZ jitter, point
//! dropout and RGB noise; wrenches get Gaussian noise, a per-window offset
//! and occasional channel dropout; raw skin gets noise, patch masking and a
//! small temporal shift; poses get a small translation and rotation, and
//! the quaternion is renormalised. Magnitudes are in normalised units
//! (after [`NormalisationStats::apply`](crate::NormalisationStats::apply)),
//! except the rotation, in radians.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::bad_config;
use crate::normalisation::normalise_quaternion;
use crate::{
    PerceptionError, Window, CELLS, POINT_FEATURES, POSE_FEATURES, RAW_SKIN_FEATURES,
    SKIN_WRENCH_FEATURES, WRIST_WRENCH_FEATURES,
};

/// Augmentation strengths; all zero turns augmentation off.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AugmentationConfig {
    /// Standard deviation of the XYZ jitter of each active point.
    pub point_xyz_jitter: f64,
    /// Probability that a point is dropped (zeroed) in a frame.
    pub point_dropout_probability: f64,
    /// Standard deviation of the RGB noise.
    pub point_rgb_noise: f64,
    /// Standard deviation of the per-sample wrench noise.
    pub wrench_noise: f64,
    /// Standard deviation of the per-window, per-channel wrench offset.
    pub wrench_offset: f64,
    /// Probability that a wrench channel is zeroed for the whole window.
    pub wrench_channel_dropout_probability: f64,
    /// Standard deviation of the raw skin noise (relative to the signal's
    /// scale, which the network's LayerNorm removes).
    pub skin_noise: f64,
    /// Probability that a patch of cells is masked for the whole window.
    pub skin_patch_probability: f64,
    /// Cells in a masked patch.
    pub skin_patch_cells: usize,
    /// Largest temporal shift of the raw skin stream, frames.
    pub skin_max_shift_frames: usize,
    /// Standard deviation of the per-window pose translation offset.
    pub pose_translation: f64,
    /// Standard deviation of the per-window pose rotation, rad.
    pub pose_rotation_rad: f64,
    /// Probability that a training window keeps only a random non-empty
    /// subset of its modalities (availability mask), so that the model
    /// also classifies with modalities missing (0: off).
    #[serde(default)]
    pub modality_dropout_probability: f64,
}

impl Default for AugmentationConfig {
    fn default() -> Self {
        Self {
            point_xyz_jitter: 0.01,
            point_dropout_probability: 0.05,
            point_rgb_noise: 0.02,
            wrench_noise: 0.05,
            wrench_offset: 0.05,
            wrench_channel_dropout_probability: 0.05,
            skin_noise: 0.02,
            skin_patch_probability: 0.2,
            skin_patch_cells: 8,
            skin_max_shift_frames: 2,
            pose_translation: 0.01,
            pose_rotation_rad: 0.02,
            modality_dropout_probability: 0.0,
        }
    }
}

impl AugmentationConfig {
    /// No augmentation.
    pub fn none() -> Self {
        Self {
            point_xyz_jitter: 0.0,
            point_dropout_probability: 0.0,
            point_rgb_noise: 0.0,
            wrench_noise: 0.0,
            wrench_offset: 0.0,
            wrench_channel_dropout_probability: 0.0,
            skin_noise: 0.0,
            skin_patch_probability: 0.0,
            skin_patch_cells: 0,
            skin_max_shift_frames: 0,
            pose_translation: 0.0,
            pose_rotation_rad: 0.0,
            modality_dropout_probability: 0.0,
        }
    }

    /// Checks each field: deviations in `[0, 1]`, probabilities in `[0, 1)`,
    /// patch at most 88 cells, shift at most 10 frames.
    pub fn validate(&self) -> Result<(), PerceptionError> {
        for (field, v) in [
            ("augmentation.point_xyz_jitter", self.point_xyz_jitter),
            ("augmentation.point_rgb_noise", self.point_rgb_noise),
            ("augmentation.wrench_noise", self.wrench_noise),
            ("augmentation.wrench_offset", self.wrench_offset),
            ("augmentation.skin_noise", self.skin_noise),
            ("augmentation.pose_translation", self.pose_translation),
            ("augmentation.pose_rotation_rad", self.pose_rotation_rad),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(bad_config(field, v, "[0, 1]"));
            }
        }
        for (field, v) in [
            (
                "augmentation.point_dropout_probability",
                self.point_dropout_probability,
            ),
            (
                "augmentation.wrench_channel_dropout_probability",
                self.wrench_channel_dropout_probability,
            ),
            (
                "augmentation.skin_patch_probability",
                self.skin_patch_probability,
            ),
            (
                "augmentation.modality_dropout_probability",
                self.modality_dropout_probability,
            ),
        ] {
            if !(0.0..1.0).contains(&v) {
                return Err(bad_config(field, v, "[0, 1)"));
            }
        }
        if self.skin_patch_cells > CELLS {
            return Err(bad_config(
                "augmentation.skin_patch_cells",
                self.skin_patch_cells,
                "[0, 88]",
            ));
        }
        if self.skin_max_shift_frames > 10 {
            return Err(bad_config(
                "augmentation.skin_max_shift_frames",
                self.skin_max_shift_frames,
                "[0, 10]",
            ));
        }
        Ok(())
    }

    /// Augments a normalised `window` in place, drawing from `rng`.
    pub fn apply(&self, window: &mut Window, rng: &mut ChaCha8Rng) {
        let mask = window.hand_mask;
        for frame in window.point_cloud.chunks_exact_mut(CELLS * POINT_FEATURES) {
            for (cell, p) in frame.chunks_exact_mut(POINT_FEATURES).enumerate() {
                if !mask[cell] {
                    continue;
                }
                if rng.random::<f64>() < self.point_dropout_probability {
                    p.fill(0.0);
                    continue;
                }
                for v in &mut p[..3] {
                    *v += (self.point_xyz_jitter * gaussian(rng)) as f32;
                }
                for v in &mut p[3..] {
                    *v += (self.point_rgb_noise * gaussian(rng)) as f32;
                }
            }
        }
        for (data, k) in [
            (&mut window.skin_wrenches, SKIN_WRENCH_FEATURES),
            (&mut window.wrist_wrench, WRIST_WRENCH_FEATURES),
        ] {
            for c in 0..k {
                let drop = rng.random::<f64>() < self.wrench_channel_dropout_probability;
                let offset = self.wrench_offset * gaussian(rng);
                for frame in data.chunks_exact_mut(k) {
                    frame[c] = if drop {
                        0.0
                    } else {
                        frame[c] + (offset + self.wrench_noise * gaussian(rng)) as f32
                    };
                }
            }
        }
        self.augment_skin(window, rng);
        let offset: [f64; 3] = std::array::from_fn(|_| self.pose_translation * gaussian(rng));
        let axis_angle: [f64; 3] = std::array::from_fn(|_| self.pose_rotation_rad * gaussian(rng));
        let dq = small_rotation(axis_angle);
        for pose in window.pose.chunks_exact_mut(POSE_FEATURES) {
            for c in 0..3 {
                pose[c] += offset[c] as f32;
            }
            let q = [pose[3], pose[4], pose[5], pose[6]];
            let r = quaternion_product(dq, q);
            pose[3..7].copy_from_slice(&r);
            // A perturbed unit quaternion is never near zero.
            let _ = normalise_quaternion(&mut pose[3..7]);
        }
        // Drawn only when enabled, so that configs without it keep their
        // random streams.
        if self.modality_dropout_probability > 0.0
            && rng.random::<f64>() < self.modality_dropout_probability
        {
            let subset = rng.random_range(1u32..32);
            let mut kept = window.availability;
            for (k, a) in kept.0.iter_mut().enumerate() {
                *a &= subset & (1 << k) != 0;
            }
            if kept.0.iter().any(|&a| a) {
                window.availability = kept;
            }
        }
    }

    fn augment_skin(&self, window: &mut Window, rng: &mut ChaCha8Rng) {
        let t = window.frames;
        let skin = &mut window.raw_skin;
        if self.skin_max_shift_frames > 0 && t > 1 {
            let m = self.skin_max_shift_frames as i64;
            let shift = rng.random_range(-m..=m);
            if shift != 0 {
                let original = skin.clone();
                for dst in 0..t {
                    let src = (dst as i64 - shift).clamp(0, t as i64 - 1) as usize;
                    skin[dst * RAW_SKIN_FEATURES..(dst + 1) * RAW_SKIN_FEATURES].copy_from_slice(
                        &original[src * RAW_SKIN_FEATURES..(src + 1) * RAW_SKIN_FEATURES],
                    );
                }
            }
        }
        let patch =
            if self.skin_patch_cells > 0 && rng.random::<f64>() < self.skin_patch_probability {
                let start = rng.random_range(0..=CELLS - self.skin_patch_cells);
                Some(start..start + self.skin_patch_cells)
            } else {
                None
            };
        for frame in skin.chunks_exact_mut(RAW_SKIN_FEATURES) {
            for (i, v) in frame.iter_mut().enumerate() {
                let cell = i % CELLS;
                if patch.as_ref().is_some_and(|p| p.contains(&cell)) {
                    *v = 0.0;
                } else if self.skin_noise > 0.0 {
                    *v += (self.skin_noise * gaussian(rng)) as f32;
                }
            }
        }
    }
}

/// A standard normal draw (Box-Muller).
pub(crate) fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// The unit quaternion `[x, y, z, w]` of the rotation vector `v` (rad).
fn small_rotation(v: [f64; 3]) -> [f32; 4] {
    let angle = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if angle < 1e-12 {
        return [0.0, 0.0, 0.0, 1.0];
    }
    let s = (angle / 2.0).sin() / angle;
    [
        (v[0] * s) as f32,
        (v[1] * s) as f32,
        (v[2] * s) as f32,
        (angle / 2.0).cos() as f32,
    ]
}

/// `a * b` for quaternions stored `[x, y, z, w]`.
fn quaternion_product(a: [f32; 4], b: [f32; 4]) -> [f32; 4] {
    let [ax, ay, az, aw] = a;
    let [bx, by, bz, bw] = b;
    [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Availability, FrameFeatures};
    use rand::SeedableRng;

    #[test]
    fn augmentation_is_seeded_keeps_unit_quaternions_and_off_means_off() {
        let frames = vec![FrameFeatures::default(); 10];
        let w = Window::from_frames(&frames, [true; CELLS], Availability::all()).unwrap();
        let config = AugmentationConfig::default();
        config.validate().unwrap();
        let run = |seed| {
            let mut x = w.clone();
            config.apply(&mut x, &mut ChaCha8Rng::seed_from_u64(seed));
            x
        };
        assert_eq!(run(3), run(3));
        assert_ne!(run(3), run(4));
        let a = run(3);
        assert_ne!(a, w);
        a.validate().unwrap();
        for pose in a.pose.chunks_exact(7) {
            let n: f32 = pose[3..].iter().map(|v| v * v).sum::<f32>().sqrt();
            assert!((n - 1.0).abs() < 1e-5);
        }
        let mut b = w.clone();
        AugmentationConfig::none().apply(&mut b, &mut ChaCha8Rng::seed_from_u64(3));
        assert_eq!(b, w);
        let bad = AugmentationConfig {
            skin_patch_probability: 1.5,
            ..AugmentationConfig::default()
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("skin_patch_probability"));
    }

    #[test]
    fn modality_dropout_keeps_a_non_empty_subset() {
        let frames = vec![FrameFeatures::default(); 10];
        let w = Window::from_frames(&frames, [true; CELLS], Availability::all()).unwrap();
        let config = AugmentationConfig {
            modality_dropout_probability: 0.5,
            ..AugmentationConfig::none()
        };
        config.validate().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut changed = 0;
        for _ in 0..200 {
            let mut x = w.clone();
            config.apply(&mut x, &mut rng);
            assert!(x.availability.0.iter().any(|&a| a));
            changed += (x.availability != w.availability) as usize;
        }
        // p = 0.5 and 30 of the 31 subsets differ from all five.
        assert!((70..=125).contains(&changed), "{changed} of 200 changed");
        let bad = AugmentationConfig {
            modality_dropout_probability: 1.0,
            ..AugmentationConfig::default()
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("modality_dropout_probability"), "{e}");
    }
}
