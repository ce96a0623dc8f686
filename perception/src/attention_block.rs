//! A pre-norm transformer encoder layer: multi-head self-attention with an
//! optional key mask, then a feed-forward layer, each with a residual.

use candle_core::{Module, Result, Tensor};
use candle_nn::{layer_norm, linear, LayerNorm, Linear, VarBuilder};

/// One transformer encoder layer of width `d` with `heads` heads.
#[derive(Clone, Debug)]
pub struct AttentionBlock {
    norm_attention: LayerNorm,
    qkv: Linear,
    projection: Linear,
    norm_feed_forward: LayerNorm,
    feed_forward_in: Linear,
    feed_forward_out: Linear,
    heads: usize,
}

impl AttentionBlock {
    /// A layer whose variables live under `vb`.
    pub fn new(d: usize, heads: usize, vb: VarBuilder) -> Result<Self> {
        Ok(Self {
            norm_attention: layer_norm(d, 1e-5, vb.pp("norm_attention"))?,
            qkv: linear(d, 3 * d, vb.pp("qkv"))?,
            projection: linear(d, d, vb.pp("projection"))?,
            norm_feed_forward: layer_norm(d, 1e-5, vb.pp("norm_feed_forward"))?,
            feed_forward_in: linear(d, 2 * d, vb.pp("feed_forward_in"))?,
            feed_forward_out: linear(2 * d, d, vb.pp("feed_forward_out"))?,
            heads,
        })
    }

    /// `x` is `(B, L, d)`; `key_bias`, when given, is `(B, L)` and is added
    /// to every attention score towards that key (0 to keep, a large
    /// negative number to mask).
    pub fn forward(&self, x: &Tensor, key_bias: Option<&Tensor>) -> Result<Tensor> {
        let (b, l, d) = x.dims3()?;
        let h = self.heads;
        let dh = d / h;
        let qkv = self
            .qkv
            .forward(&self.norm_attention.forward(x)?)?
            .reshape((b, l, 3, h, dh))?
            .permute((2, 0, 3, 1, 4))?;
        let q = qkv.get(0)?.contiguous()?;
        let k = qkv.get(1)?.contiguous()?;
        let v = qkv.get(2)?.contiguous()?;
        let mut scores = (q.matmul(&k.t()?.contiguous()?)? / (dh as f64).sqrt())?;
        if let Some(bias) = key_bias {
            scores = scores.broadcast_add(&bias.reshape((b, 1, 1, l))?)?;
        }
        let attention = candle_nn::ops::softmax_last_dim(&scores)?;
        let out = attention.matmul(&v)?.transpose(1, 2)?.reshape((b, l, d))?;
        let x = (x + self.projection.forward(&out)?)?;
        let ff = self.feed_forward_out.forward(
            &self
                .feed_forward_in
                .forward(&self.norm_feed_forward.forward(&x)?)?
                .gelu()?,
        )?;
        x + ff
    }
}
