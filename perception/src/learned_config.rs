//! Sizes of the learned dual-head network, scaled to train on 2 CPU cores.

use serde::{Deserialize, Serialize};

use crate::error::bad_config;
use crate::PerceptionError;

/// The architecture of [`DualHeadNetwork`](crate::DualHeadNetwork). Saved
/// with the weights; a model loads only into the architecture it was saved
/// from.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearnedConfig {
    /// Embedding width `d` of every encoder and the fusion (the paper's
    /// 128; 32 trained in 2 CPU cores' time but underfitted).
    pub d_model: usize,
    /// Attention heads in every self-attention layer; divides `d_model`.
    pub heads: usize,
    /// Transformer layers of the fusion, `L`.
    pub fusion_layers: usize,
    /// Self-attention layers after each stream's convolution.
    pub stream_layers: usize,
    /// Kernel of each stream's Conv1D, frames (odd).
    pub conv_kernel_frames: usize,
    /// Stride of each stream's Conv1D, frames: with 8, 100 frames become 13
    /// steps.
    pub conv_stride_frames: usize,
    /// The point-cloud encoder reads every n-th frame of the window.
    pub point_cloud_frame_stride: usize,
    /// Frames per window the network is built for, `T`.
    pub window_frames: usize,
}

impl Default for LearnedConfig {
    fn default() -> Self {
        Self {
            d_model: 128,
            heads: 4,
            fusion_layers: 1,
            stream_layers: 1,
            conv_kernel_frames: 9,
            conv_stride_frames: 8,
            point_cloud_frame_stride: 20,
            window_frames: 100,
        }
    }
}

impl LearnedConfig {
    /// Checks every size, naming the bad field.
    pub fn validate(&self) -> Result<(), PerceptionError> {
        let check = |field: &str, v: usize, lo: usize, hi: usize| {
            if (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(bad_config(field, v, &format!("[{lo}, {hi}]")))
            }
        };
        check("learned.d_model", self.d_model, 4, 1024)?;
        check("learned.heads", self.heads, 1, 64)?;
        if !self.d_model.is_multiple_of(self.heads) {
            return Err(bad_config(
                "learned.heads",
                self.heads,
                "a divisor of learned.d_model",
            ));
        }
        check("learned.fusion_layers", self.fusion_layers, 1, 12)?;
        check("learned.stream_layers", self.stream_layers, 1, 12)?;
        check("learned.conv_kernel_frames", self.conv_kernel_frames, 1, 31)?;
        if self.conv_kernel_frames.is_multiple_of(2) {
            return Err(bad_config(
                "learned.conv_kernel_frames",
                self.conv_kernel_frames,
                "odd",
            ));
        }
        check("learned.window_frames", self.window_frames, 1, 10_000)?;
        check(
            "learned.conv_stride_frames",
            self.conv_stride_frames,
            1,
            self.window_frames,
        )?;
        check(
            "learned.point_cloud_frame_stride",
            self.point_cloud_frame_stride,
            1,
            self.window_frames,
        )?;
        Ok(())
    }
}
