//! Seeded initialisation of a network's variables. candle's CPU generator
//! cannot be seeded, so after the network is built every randomly
//! initialised variable is overwritten from a seeded generator, in name
//! order: weights of rank >= 2 (and the biases beside them) uniform in
//! `+-1/sqrt(fan_in)`, the modality embedding normal with std 0.02;
//! LayerNorm scales and shifts keep their constant 1 and 0.

use candle_core::{Device, Tensor};
use candle_nn::VarMap;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::augmentation::gaussian;
use crate::PerceptionError;

/// Re-initialises the random variables of `varmap` from `seed`.
pub fn seeded_init(varmap: &VarMap, seed: u64) -> Result<(), PerceptionError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let data = varmap
        .data()
        .lock()
        .map_err(|_| PerceptionError::BadInput {
            what: "variable map".into(),
            reason: "lock poisoned".into(),
        })?;
    let mut names: Vec<&String> = data.keys().collect();
    names.sort();
    let fan_in_of = |name: &str| -> Option<usize> {
        let dims = data.get(name)?.dims().to_vec();
        (dims.len() >= 2).then(|| dims[1..].iter().product())
    };
    for name in names {
        let var = &data[name];
        let dims = var.dims().to_vec();
        let n: usize = dims.iter().product();
        let values: Vec<f32> = if name.ends_with("modality_embedding") {
            (0..n).map(|_| (0.02 * gaussian(&mut rng)) as f32).collect()
        } else if dims.len() >= 2 {
            let bound = 1.0 / (fan_in_of(name).unwrap_or(1) as f64).sqrt();
            (0..n)
                .map(|_| rng.random_range(-bound..bound) as f32)
                .collect()
        } else if let Some(fan_in) = name
            .strip_suffix("bias")
            .and_then(|p| fan_in_of(&format!("{p}weight")))
        {
            let bound = 1.0 / (fan_in as f64).sqrt();
            (0..n)
                .map(|_| rng.random_range(-bound..bound) as f32)
                .collect()
        } else {
            continue;
        };
        var.set(&Tensor::from_vec(values, dims, &Device::Cpu)?)?;
    }
    Ok(())
}
