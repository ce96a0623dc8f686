//! The dual-head multimodal network (Sec. III-D, Fig. 3): one encoder per
//! modality, learned modality embeddings, a transformer fusion with an
//! availability mask, masked mean pooling and LayerNorm (eq. 14-15), a
//! shared MLP and two linear heads (eq. 16).

use candle_core::{DType, Device, Module, Result, Tensor, D};
use candle_nn::{layer_norm, linear, LayerNorm, Linear, VarBuilder, VarMap};

use crate::{
    AttentionBlock, Batch, LearnedConfig, Modality, PointCloudEncoder, StreamEncoder,
    OBJECT_CLASSES, WEIGHT_CLASSES,
};

/// The network's weights and structure. Its variables live in a [`VarMap`]
/// (named as in the safetensors file).
#[derive(Clone, Debug)]
pub struct DualHeadNetwork {
    point_cloud: PointCloudEncoder,
    streams: Vec<StreamEncoder>,
    modality_embedding: Tensor,
    fusion: Vec<AttentionBlock>,
    fusion_norm: LayerNorm,
    shared: Linear,
    object_head: Linear,
    weight_head: Linear,
}

/// The two heads' logits for a batch.
#[derive(Clone, Debug)]
pub struct Logits {
    /// `(B, 34)`.
    pub object: Tensor,
    /// `(B, 4)`.
    pub weight: Tensor,
}

impl DualHeadNetwork {
    /// Builds the network, creating its variables in `varmap`.
    pub fn new(config: &LearnedConfig, varmap: &VarMap, device: &Device) -> Result<Self> {
        let vb = VarBuilder::from_varmap(varmap, DType::F32, device);
        let d = config.d_model;
        let point_cloud = PointCloudEncoder::new(config, vb.pp("point_cloud"))?;
        let streams = Modality::ALL[1..]
            .iter()
            .map(|m| {
                let name = crate::modality_name(*m);
                StreamEncoder::new(m.features(), *m == Modality::RawSkin, config, vb.pp(name))
            })
            .collect::<Result<_>>()?;
        let modality_embedding = vb.get_with_hints(
            (Modality::ALL.len(), d),
            "modality_embedding",
            candle_nn::Init::Randn {
                mean: 0.0,
                stdev: 0.02,
            },
        )?;
        let fusion = (0..config.fusion_layers)
            .map(|i| AttentionBlock::new(d, config.heads, vb.pp(format!("fusion{i}"))))
            .collect::<Result<_>>()?;
        Ok(Self {
            point_cloud,
            streams,
            modality_embedding,
            fusion,
            fusion_norm: layer_norm(d, 1e-5, vb.pp("fusion_norm"))?,
            shared: linear(d, d, vb.pp("shared"))?,
            object_head: linear(d, OBJECT_CLASSES, vb.pp("object_head"))?,
            weight_head: linear(d, WEIGHT_CLASSES, vb.pp("weight_head"))?,
        })
    }

    /// Both heads' logits for `batch`.
    pub fn forward(&self, batch: &Batch) -> Result<Logits> {
        let mut tokens = vec![self
            .point_cloud
            .forward(&batch.point_cloud, &batch.hand_mask)?];
        for (encoder, input) in self.streams.iter().zip(&batch.streams) {
            tokens.push(encoder.forward(input)?);
        }
        let z = Tensor::stack(&tokens, 1)?.broadcast_add(&self.modality_embedding)?;
        // Unavailable modalities: -1e9 on every score towards their token.
        let key_bias = ((&batch.availability - 1.0)? * 1e9)?;
        let mut z = z;
        for block in &self.fusion {
            z = block.forward(&z, Some(&key_bias))?;
        }
        let s = batch.availability.unsqueeze(D::Minus1)?;
        let pooled = z.broadcast_mul(&s)?.sum(1)?.broadcast_div(&s.sum(1)?)?;
        let f = self.fusion_norm.forward(&pooled)?;
        let g = self.shared.forward(&f)?.gelu()?;
        Ok(Logits {
            object: self.object_head.forward(&g)?,
            weight: self.weight_head.forward(&g)?,
        })
    }
}
