//! The learned classifier: the dual-head network with its normalisation
//! statistics, saved and loaded as a directory
//! (`classifier.safetensors`, `classifier.json`, `normalisation.json`).

use std::collections::HashMap;
use std::path::Path;

use candle_core::{Device, Tensor};
use candle_nn::VarMap;
use serde::{Deserialize, Serialize};

use crate::{
    seeded_init, Batch, ClassPrior, DualHeadNetwork, LearnedConfig, Logits, NormalisationStats,
    ObjectClassifier, PerceptionError, Posterior, RepresentationConfig, Window,
};

/// The weights file in a model directory.
pub const WEIGHTS_FILE: &str = "classifier.safetensors";
/// The architecture file in a model directory.
pub const ARCHITECTURE_FILE: &str = "classifier.json";
/// The normalisation statistics file in a model directory.
pub const NORMALISATION_FILE: &str = "normalisation.json";
/// The format tag written to the architecture file.
pub const MODEL_FORMAT: &str = "handsight-dual-head/1";

/// One window's logits: 34 object logits and 4 weight logits.
pub type WindowLogits = (Vec<f32>, Vec<f32>);

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ArchitectureFile {
    format: String,
    architecture: LearnedConfig,
    /// The representation the model was trained on (a file written before
    /// it was recorded was trained on world-frame points).
    #[serde(default = "legacy_representation")]
    representation: RepresentationConfig,
    /// The training windows' class frequencies (a file written before
    /// they were recorded has none: the fused rule then assumes uniform).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    training_prior: Option<ClassPrior>,
}

/// The paper's dual-head classifier, ready to classify windows.
pub struct LearnedClassifier {
    config: LearnedConfig,
    varmap: VarMap,
    network: DualHeadNetwork,
    stats: NormalisationStats,
    representation: RepresentationConfig,
    training_prior: Option<ClassPrior>,
    device: Device,
}

impl std::fmt::Debug for LearnedClassifier {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LearnedClassifier")
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

impl LearnedClassifier {
    /// An untrained classifier: weights from `seed`, inputs normalised by `stats`.
    pub fn new(
        config: LearnedConfig,
        stats: NormalisationStats,
        seed: u64,
    ) -> Result<Self, PerceptionError> {
        config.validate()?;
        let device = Device::Cpu;
        let varmap = VarMap::new();
        let network = DualHeadNetwork::new(&config, &varmap, &device)?;
        seeded_init(&varmap, seed)?;
        Ok(Self {
            config,
            varmap,
            network,
            stats,
            representation: RepresentationConfig::default(),
            training_prior: None,
            device,
        })
    }

    /// The architecture.
    pub fn config(&self) -> &LearnedConfig {
        &self.config
    }

    /// The normalisation statistics.
    pub fn stats(&self) -> &NormalisationStats {
        &self.stats
    }

    /// The representation its windows must be built with (saved with the
    /// model; the default for a new classifier).
    pub fn representation(&self) -> &RepresentationConfig {
        &self.representation
    }

    /// Records the representation the classifier is trained on.
    pub fn set_representation(&mut self, representation: RepresentationConfig) {
        self.representation = representation;
    }

    /// The class frequencies of the windows it was trained on, if saved.
    pub fn training_prior(&self) -> Option<&ClassPrior> {
        self.training_prior.as_ref()
    }

    /// Records the class frequencies of its training windows.
    pub fn set_training_prior(&mut self, prior: ClassPrior) {
        self.training_prior = Some(prior);
    }

    /// Checks that windows built with `used` are what the model was trained
    /// on: a model trained on hand-relative points fed world-frame points
    /// (or other gains) would classify without complaint and be wrong.
    pub fn check_representation(&self, used: &RepresentationConfig) -> Result<(), PerceptionError> {
        if *used == self.representation {
            return Ok(());
        }
        Err(PerceptionError::BadInput {
            what: "representation".into(),
            reason: format!(
                "the model was trained with [representation] {} but the configuration gives {}",
                describe(&self.representation),
                describe(used)
            ),
        })
    }

    /// The trainable variables.
    pub(crate) fn varmap(&self) -> &VarMap {
        &self.varmap
    }

    /// The network's logits for normalised, stacked windows.
    pub(crate) fn forward(&self, batch: &Batch) -> Result<Logits, PerceptionError> {
        Ok(self.network.forward(batch)?)
    }

    /// Normalises and stacks raw windows.
    pub(crate) fn batch(&self, windows: &[&Window]) -> Result<Batch, PerceptionError> {
        let normalised = windows
            .iter()
            .map(|w| self.stats.apply(w))
            .collect::<Result<Vec<_>, _>>()?;
        let refs: Vec<&Window> = normalised.iter().collect();
        Batch::new(&refs, &self.config, &self.device)
    }

    /// The two heads' logits (object 34, weight 4) for each raw window.
    pub fn logits(&self, windows: &[&Window]) -> Result<Vec<WindowLogits>, PerceptionError> {
        let logits = self.forward(&self.batch(windows)?)?;
        let object = logits.object.to_vec2::<f32>()?;
        let weight = logits.weight.to_vec2::<f32>()?;
        Ok(object.into_iter().zip(weight).collect())
    }

    /// Writes the weights, the architecture and the statistics into `dir`
    /// (created if missing).
    pub fn save(&self, dir: &Path) -> Result<(), PerceptionError> {
        std::fs::create_dir_all(dir).map_err(|source| PerceptionError::Io {
            path: dir.display().to_string(),
            source,
        })?;
        let weights = dir.join(WEIGHTS_FILE);
        self.varmap.save(&weights)?;
        self.save_architecture(dir)?;
        self.stats.save(&dir.join(NORMALISATION_FILE))
    }

    /// Writes the architecture file alone (the architecture, the
    /// representation and the training prior) into the existing model
    /// directory `dir`, leaving the weights and statistics as they are.
    pub fn save_architecture(&self, dir: &Path) -> Result<(), PerceptionError> {
        let arch = ArchitectureFile {
            format: MODEL_FORMAT.into(),
            architecture: self.config.clone(),
            representation: self.representation.clone(),
            training_prior: self.training_prior.clone(),
        };
        let arch_path = dir.join(ARCHITECTURE_FILE);
        let text = serde_json::to_string_pretty(&arch).map_err(|e| PerceptionError::BadFile {
            path: arch_path.display().to_string(),
            reason: e.to_string(),
        })?;
        std::fs::write(&arch_path, text).map_err(|source| PerceptionError::Io {
            path: arch_path.display().to_string(),
            source,
        })
    }

    /// Loads a classifier saved by [`save`](Self::save). A missing file is an
    /// [`PerceptionError::Io`] naming it; weights that do not fit the saved
    /// architecture (a missing or extra tensor, a different shape) are an
    /// [`PerceptionError::ArchitectureMismatch`] naming the tensor.
    pub fn load(dir: &Path) -> Result<Self, PerceptionError> {
        let arch_path = dir.join(ARCHITECTURE_FILE);
        let text = std::fs::read_to_string(&arch_path).map_err(|source| PerceptionError::Io {
            path: arch_path.display().to_string(),
            source,
        })?;
        let arch: ArchitectureFile =
            serde_json::from_str(&text).map_err(|e| PerceptionError::BadFile {
                path: arch_path.display().to_string(),
                reason: e.to_string(),
            })?;
        if arch.format != MODEL_FORMAT {
            return Err(PerceptionError::BadFile {
                path: arch_path.display().to_string(),
                reason: format!("format `{}`, expected `{MODEL_FORMAT}`", arch.format),
            });
        }
        let stats = NormalisationStats::load(&dir.join(NORMALISATION_FILE))?;
        arch.representation
            .validate()
            .map_err(|e| PerceptionError::BadFile {
                path: arch_path.display().to_string(),
                reason: format!("representation: {e}"),
            })?;
        if let Some(prior) = &arch.training_prior {
            prior
                .validate("training_prior")
                .map_err(|e| PerceptionError::BadFile {
                    path: arch_path.display().to_string(),
                    reason: e.to_string(),
                })?;
        }
        let mut classifier = Self::new(arch.architecture, stats, 0)?;
        classifier.representation = arch.representation;
        classifier.training_prior = arch.training_prior;
        classifier.load_weights(&dir.join(WEIGHTS_FILE))?;
        Ok(classifier)
    }

    /// Replaces every weight with the tensors in the safetensors file `path`,
    /// which must hold exactly this architecture's tensors.
    pub fn load_weights(&self, path: &Path) -> Result<(), PerceptionError> {
        if !path.is_file() {
            return Err(PerceptionError::Io {
                path: path.display().to_string(),
                source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
            });
        }
        let tensors: HashMap<String, Tensor> = candle_core::safetensors::load(path, &self.device)?;
        let mismatch = |reason: String| PerceptionError::ArchitectureMismatch {
            path: path.display().to_string(),
            reason,
        };
        let data = self
            .varmap
            .data()
            .lock()
            .map_err(|_| mismatch("variable map lock poisoned".into()))?;
        let mut names: Vec<&String> = data.keys().collect();
        names.sort();
        for name in &names {
            let var = &data[*name];
            let Some(t) = tensors.get(*name) else {
                return Err(mismatch(format!("tensor `{name}` is missing")));
            };
            if t.dims() != var.dims() || t.dtype() != var.dtype() {
                return Err(mismatch(format!(
                    "tensor `{name}` is {:?} {:?}, the architecture needs {:?} {:?}",
                    t.dtype(),
                    t.dims(),
                    var.dtype(),
                    var.dims()
                )));
            }
        }
        let mut extra: Vec<&String> = tensors.keys().filter(|k| !data.contains_key(*k)).collect();
        extra.sort();
        if let Some(name) = extra.first() {
            return Err(mismatch(format!(
                "tensor `{name}` is not part of the architecture"
            )));
        }
        for name in names {
            data[name].set(&tensors[name])?;
        }
        Ok(())
    }
}

impl ObjectClassifier for LearnedClassifier {
    fn classify(&mut self, window: &Window) -> Result<Posterior, PerceptionError> {
        let (object, weight) = self.logits(&[window])?.remove(0);
        Posterior::from_logits(&object, &weight)
    }

    fn classify_all(&mut self, windows: &[Window]) -> Result<Vec<Posterior>, PerceptionError> {
        if windows.is_empty() {
            return Ok(Vec::new());
        }
        let refs: Vec<&Window> = windows.iter().collect();
        self.logits(&refs)?
            .into_iter()
            .map(|(o, w)| Posterior::from_logits(&o, &w))
            .collect()
    }
}

/// What a model file without a `representation` was trained on.
fn legacy_representation() -> RepresentationConfig {
    RepresentationConfig {
        points_relative_to_hand: false,
        ..RepresentationConfig::default()
    }
}

fn describe(r: &RepresentationConfig) -> String {
    format!(
        "max_distance_m = {}, force_full_scale_n = {}, proximity_gain_n = {}, force_gain = {}, \
         points_relative_to_hand = {}",
        r.max_distance_m,
        r.force_full_scale_n,
        r.proximity_gain_n,
        r.force_gain,
        r.points_relative_to_hand
    )
}
