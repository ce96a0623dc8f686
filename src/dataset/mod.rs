//! The training data: seeded simulated recordings of the mission's pushes,
//! re-pushes and bimanual squeezes over the object catalogue, with
//! negatives, written as MCAP with their labels, and read back into
//! labelled classifier windows split by recording seed.

mod config;
mod episode;
mod generate;
mod harvest;
mod load;
mod recording;
mod report;
mod scenario;

pub use config::{DatasetConfig, Split};
pub use episode::MIN_TOUCH_FRAMES;
pub use generate::generate;
pub use harvest::MissionHarvest;
pub use load::load_split;
pub use recording::{LoadedRecording, RecordingSource, RecordingSummary, SegmentKind};
pub use report::{markdown, report, write_report, ClassifierReport};
pub use scenario::{Configs, Scenario};
