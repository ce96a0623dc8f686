//! Signals to estimates: tactile point clouds, virtual wrenches, contact
//! detection, windows and voting, and the object/weight classifier (paper
//! 003, Sec. III-C and III-D) with its learned and calibrated
//! implementations.
#![warn(missing_docs)]

mod attention_block;
mod augmentation;
mod batch;
mod calibrated_classifier;
mod classes;
mod contact;
mod dual_head_network;
mod error;
mod frame_features;
mod fusion;
mod learned_classifier;
mod learned_config;
mod modality;
mod normalisation;
mod object_classifier;
mod perception_config;
mod point_cloud_encoder;
mod posterior;
mod push_classification;
mod representation_config;
mod seeded_init;
mod stream_encoder;
mod tactile_point_cloud;
mod training;
mod virtual_wrench;
mod voting;
mod window;
mod windowing;

pub use attention_block::AttentionBlock;
pub use augmentation::AugmentationConfig;
pub use batch::Batch;
pub use calibrated_classifier::{CalibratedClassifier, CalibratedConfig};
pub use classes::{Label, WeightClass, NEGATIVE_OBJECT, OBJECT_CLASSES, WEIGHT_CLASSES};
pub use contact::{contact_normal, detect_contacts, ContactSet, ObjectCentreEstimator};
pub use dual_head_network::{DualHeadNetwork, Logits};
pub use error::PerceptionError;
pub use frame_features::frame_features;
pub use fusion::{fuse, max_confidence, ClassPrior, FusedEstimate, FusionConfig, FusionRule};
pub use learned_classifier::{
    LearnedClassifier, WindowLogits, ARCHITECTURE_FILE, MODEL_FORMAT, NORMALISATION_FILE,
    WEIGHTS_FILE,
};
pub use learned_config::LearnedConfig;
pub use modality::{
    Availability, Modality, CELLS, POINT_FEATURES, POSE_FEATURES, RAW_SKIN_FEATURES,
    SKIN_WRENCH_FEATURES, WRIST_WRENCH_FEATURES,
};
pub use normalisation::NormalisationStats;
pub use object_classifier::ObjectClassifier;
pub use perception_config::{ClassifierKind, PerceptionConfig};
pub use point_cloud_encoder::PointCloudEncoder;
pub use posterior::{ArgMax, Posterior};
pub use push_classification::{classify_push, PushClassification};
pub use representation_config::{ContactConfig, RepresentationConfig};
pub use seeded_init::seeded_init;
pub use stream_encoder::StreamEncoder;
pub use tactile_point_cloud::{
    displacement_m, hand_points, point_position_m, tactile_point_cloud, TactilePointCloud,
};
pub use training::{
    evaluate, train, train_with_checkpoints, EpochReport, Example, Metrics, TrainingConfig,
    TrainingOutcome,
};
pub use virtual_wrench::{skin_wrenches, SkinWrenches};
pub use voting::{majority_vote, ClassVote, Vote, VoteOutcome};
pub use window::{modality_name, FrameFeatures, Window};
pub use windowing::{contact_onset, WindowingConfig};
