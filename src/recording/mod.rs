//! The mission's MCAP recording (`recording.mcap`, issue #6): every cycle's
//! observation, command, tactile point clouds, virtual wrenches, tree
//! transitions and beliefs, the voxel map at its lower rate, the mission
//! configuration as metadata and the outcome at the end.
//!
//! [`MissionRecording`] writes it; [`belief_messages`] maps beliefs both
//! ways, so that [`rerun_perception`] (`handsight replay --rerun-perception`)
//! can redo them from the recorded frames.

pub mod belief_messages;
mod map_markers;
mod metadata;
mod mission_recording;
pub mod rerun_perception;
mod skin_messages;

pub use map_markers::map_markers;
pub use metadata::{RecordingMetadata, MISSION_RESULT_METADATA};
pub use mission_recording::{outcome_result, MissionRecording, RecordingOptions};
pub use skin_messages::{hand_cloud, virtual_wrench_messages};

#[cfg(test)]
mod tests;
