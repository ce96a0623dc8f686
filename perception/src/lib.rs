//! Signals to estimates: tactile point clouds, virtual wrenches, contact
//! detection, windows and voting, and the object/weight classifier (paper
//! 003, Sec. III-C and III-D) with its learned and calibrated
//! implementations.
#![warn(missing_docs)]

mod calibrated_classifier;
mod classes;
mod error;
mod fusion;
mod modality;
mod object_classifier;
mod posterior;
mod voting;
mod window;
mod windowing;

pub use calibrated_classifier::{CalibratedClassifier, CalibratedConfig};
pub use classes::{Label, WeightClass, NEGATIVE_OBJECT, OBJECT_CLASSES, WEIGHT_CLASSES};
pub use error::PerceptionError;
pub use fusion::{fuse, max_confidence, FusedEstimate, FusionConfig, FusionRule};
pub use modality::{
    Availability, Modality, CELLS, POINT_FEATURES, POSE_FEATURES, RAW_SKIN_FEATURES,
    SKIN_WRENCH_FEATURES, WRIST_WRENCH_FEATURES,
};
pub use object_classifier::ObjectClassifier;
pub use posterior::{argmax, ArgMax, Posterior};
pub use voting::{majority_vote, ClassVote, Vote, VoteOutcome};
pub use window::{modality_name, FrameFeatures, Window};
pub use windowing::WindowingConfig;
