//! The encoder of a time-series modality (eq. 11): Conv1D over time, then
//! multi-head self-attention, then the mean over time.

use candle_core::{Module, Result, Tensor};
use candle_nn::{conv1d, layer_norm, Conv1d, Conv1dConfig, LayerNorm, VarBuilder};

use crate::{AttentionBlock, LearnedConfig};

/// One stream's encoder, `(B, T, D)` to `(B, d)`.
#[derive(Clone, Debug)]
pub struct StreamEncoder {
    input_norm: Option<LayerNorm>,
    conv: Conv1d,
    blocks: Vec<AttentionBlock>,
}

impl StreamEncoder {
    /// An encoder of `features`-wide frames. With `layer_norm_input` each
    /// frame is LayerNorm-ed first (the raw skin signals, Sec. III-C e).
    pub fn new(
        features: usize,
        layer_norm_input: bool,
        config: &LearnedConfig,
        vb: VarBuilder,
    ) -> Result<Self> {
        let d = config.d_model;
        let input_norm = if layer_norm_input {
            Some(layer_norm(features, 1e-5, vb.pp("input_norm"))?)
        } else {
            None
        };
        let conv_config = Conv1dConfig {
            padding: config.conv_kernel_frames / 2,
            stride: config.conv_stride_frames,
            ..Conv1dConfig::default()
        };
        let conv = conv1d(
            features,
            d,
            config.conv_kernel_frames,
            conv_config,
            vb.pp("conv"),
        )?;
        let blocks = (0..config.stream_layers)
            .map(|i| AttentionBlock::new(d, config.heads, vb.pp(format!("attention{i}"))))
            .collect::<Result<_>>()?;
        Ok(Self {
            input_norm,
            conv,
            blocks,
        })
    }

    /// `x` is `(B, T, D)`; the result is `(B, d)`.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let x = match &self.input_norm {
            Some(n) => n.forward(x)?,
            None => x.clone(),
        };
        let mut h = self
            .conv
            .forward(&x.transpose(1, 2)?.contiguous()?)?
            .gelu()?
            .transpose(1, 2)?
            .contiguous()?;
        for b in &self.blocks {
            h = b.forward(&h, None)?;
        }
        h.mean(1)
    }
}
