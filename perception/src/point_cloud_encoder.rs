//! The tactile point-cloud encoder (eq. 12-13): intensity features modulate
//! geometry features (FiLM), then masked max and mean pooling over the
//! window's active points.

use candle_core::{Module, Result, Tensor, D};
use candle_nn::{linear, Linear, VarBuilder};

use crate::LearnedConfig;

/// `(B, Tp, 88, 6)` points and a `(B, 88)` mask to `(B, d)`.
#[derive(Clone, Debug)]
pub struct PointCloudEncoder {
    geometry_in: Linear,
    geometry_out: Linear,
    intensity: Linear,
    film: Linear,
    output: Linear,
    d: usize,
}

impl PointCloudEncoder {
    /// An encoder whose variables live under `vb`.
    pub fn new(config: &LearnedConfig, vb: VarBuilder) -> Result<Self> {
        let d = config.d_model;
        Ok(Self {
            geometry_in: linear(3, d, vb.pp("geometry_in"))?,
            geometry_out: linear(d, d, vb.pp("geometry_out"))?,
            intensity: linear(3, d, vb.pp("intensity"))?,
            film: linear(d, 2 * d, vb.pp("film"))?,
            output: linear(2 * d, d, vb.pp("output"))?,
            d,
        })
    }

    /// `points` is `(B, Tp, N, 6)` (`x, y, z, r, g, b`, normalised), `mask`
    /// is `(B, N)` with 1 for active points; every row of `mask` must have
    /// an active point.
    pub fn forward(&self, points: &Tensor, mask: &Tensor) -> Result<Tensor> {
        let (points, mask) = drop_points_inactive_in_every_row(points, mask)?;
        let (b, tp, n, f) = points.dims4()?;
        let points = points.reshape((b, tp * n, f))?;
        let xyz = points.narrow(2, 0, 3)?;
        let rgb = points.narrow(2, 3, 3)?;
        let geometry = self
            .geometry_out
            .forward(&self.geometry_in.forward(&xyz)?.relu()?)?;
        let intensity = self.intensity.forward(&rgb)?.relu()?;
        let film = self.film.forward(&intensity)?;
        // gamma = 1 + film[..d]: the modulation starts near identity.
        let gamma = (film.narrow(2, 0, self.d)? + 1.0)?;
        let beta = film.narrow(2, self.d, self.d)?;
        let modulated = (gamma * geometry)?.add(&beta)?.relu()?;
        let mask = mask
            .reshape((b, 1, n))?
            .broadcast_as((b, tp, n))?
            .reshape((b, tp * n, 1))?;
        let masked = modulated.broadcast_mul(&mask)?;
        // After the ReLU every feature is >= 0, so zeroing the inactive
        // points leaves the maximum over the active ones unchanged.
        let max = masked.max(1)?;
        let count = mask.sum(1)?;
        let mean = masked.sum(1)?.broadcast_div(&count)?;
        self.output.forward(&Tensor::cat(&[max, mean], D::Minus1)?)
    }
}

/// Leaves out the points that are inactive in every row of the batch (the
/// idle hand's 44 points of a single-hand window): masked points add zero to
/// the sum and, every feature being >= 0 after the ReLU, nothing to the
/// maximum, so the output is the same without their work.
fn drop_points_inactive_in_every_row(points: &Tensor, mask: &Tensor) -> Result<(Tensor, Tensor)> {
    let active_in_any_row = mask.max(0)?.to_vec1::<f32>()?;
    let keep: Vec<u32> = (0u32..)
        .zip(&active_in_any_row)
        .filter(|(_, active)| **active > 0.0)
        .map(|(i, _)| i)
        .collect();
    if keep.is_empty() || keep.len() == active_in_any_row.len() {
        return Ok((points.clone(), mask.clone()));
    }
    let keep = Tensor::new(keep.as_slice(), points.device())?;
    Ok((points.index_select(&keep, 2)?, mask.index_select(&keep, 1)?))
}
