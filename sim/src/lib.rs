//! The embedded default robot: a rapier3d world with a table, objects from
//! the catalogue and two skin-covered floating hands with wrist F/T sensors,
//! behind `handsight_robot::Robot`. Sensor models carry noise, per-recording
//! offsets, drift, dropout and dead cells; ground truth is exposed apart from
//! the observations.
#![warn(missing_docs)]

mod catalogue;
mod config;
mod error;
mod ground_truth;
mod hand_drive;
mod noise;
mod object_shape;
mod scene;
mod sim_robot;
mod skin_sensor;
mod top_view_svg;

pub use catalogue::{Catalogue, ObjectShape, ObjectSpec, WeightClass, WeightVariant};
pub use config::{HandDriveConfig, SimConfig, SkinNoiseConfig, WorldConfig, WristFtConfig};
pub use error::SimError;
pub use ground_truth::{GroundTruth, ObjectTruth};
pub use hand_drive::drive_wrench;
pub use noise::Noise;
pub use object_shape::{collision_shape, rest_height_m};
pub use scene::{Placement, Scene, SceneArea};
pub use sim_robot::{hand_footprint_m, palm_forward, SimRobot};
pub use skin_sensor::SkinSensor;
pub use top_view_svg::top_view_svg;
