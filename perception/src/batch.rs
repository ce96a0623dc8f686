//! Normalised windows stacked into the network's input tensors.

use candle_core::{Device, Tensor};

use crate::{LearnedConfig, Modality, PerceptionError, Window, CELLS, POINT_FEATURES};

/// A batch of `B` windows as tensors (f32, CPU).
#[derive(Clone, Debug)]
pub struct Batch {
    /// `(B, Tp, 88, 6)`: every `point_cloud_frame_stride`-th frame's points.
    pub point_cloud: Tensor,
    /// `(B, 88)`: 1 for an active point.
    pub hand_mask: Tensor,
    /// The four streams M2 to M5, each `(B, T, D_m)`.
    pub streams: Vec<Tensor>,
    /// `(B, 5)`: 1 for an available modality.
    pub availability: Tensor,
}

impl Batch {
    /// Stacks already normalised `windows` (each with `config.window_frames`
    /// frames). The data of an unavailable modality are replaced by zeros,
    /// and an unavailable point cloud gets an all-active mask, so that
    /// nothing undefined enters the network even where it is masked out.
    pub fn new(
        windows: &[&Window],
        config: &LearnedConfig,
        device: &Device,
    ) -> Result<Self, PerceptionError> {
        config.validate()?;
        let b = windows.len();
        if b == 0 {
            return Err(PerceptionError::BadInput {
                what: "batch".into(),
                reason: "no window".into(),
            });
        }
        let t = config.window_frames;
        for (i, w) in windows.iter().enumerate() {
            w.validate()?;
            if w.frames != t {
                return Err(PerceptionError::WrongShape {
                    what: format!("window {i} frames"),
                    expected: t,
                    actual: w.frames,
                });
            }
        }
        let frame_stride = config.point_cloud_frame_stride;
        let tp = t.div_ceil(frame_stride);
        let per_frame = CELLS * POINT_FEATURES;
        let mut points = Vec::with_capacity(b * tp * per_frame);
        let mut mask = Vec::with_capacity(b * CELLS);
        let mut availability = Vec::with_capacity(b * 5);
        for w in windows {
            let has_points = w.availability.has(Modality::PointCloud);
            for frame in w.point_cloud.chunks_exact(per_frame).step_by(frame_stride) {
                if has_points {
                    points.extend_from_slice(frame);
                } else {
                    points.extend(std::iter::repeat_n(0.0, per_frame));
                }
            }
            mask.extend(
                w.hand_mask
                    .iter()
                    .map(|&m| if m || !has_points { 1.0f32 } else { 0.0 }),
            );
            availability.extend(w.availability.0.iter().map(|&a| a as u8 as f32));
        }
        let point_cloud = Tensor::from_vec(points, (b, tp, CELLS, POINT_FEATURES), device)?;
        let hand_mask = Tensor::from_vec(mask, (b, CELLS), device)?;
        let availability = Tensor::from_vec(availability, (b, 5), device)?;
        let mut streams = Vec::with_capacity(4);
        for m in &Modality::ALL[1..] {
            let d = m.features();
            let mut data = Vec::with_capacity(b * t * d);
            for w in windows {
                if w.availability.has(*m) {
                    data.extend_from_slice(w.modality(*m));
                } else {
                    data.extend(std::iter::repeat_n(0.0, t * d));
                }
            }
            streams.push(Tensor::from_vec(data, (b, t, d), device)?);
        }
        Ok(Self {
            point_cloud,
            hand_mask,
            streams,
            availability,
        })
    }
}
