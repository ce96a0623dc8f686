//! The mission's MCAP recording (`recording.mcap`, issue #6): every cycle's
//! observation, command, tactile point clouds, virtual wrenches, tree
//! transitions and beliefs, the voxel map at its lower rate, the mission
//! configuration as metadata and the outcome at the end.
//!
//! [`MissionRecording`] writes it; [`belief_messages`] maps beliefs both
//! ways, so that [`rerun_perception`] (`handsight replay --rerun-perception`)
//! can redo them from the recorded frames.

pub mod belief_messages;
pub mod map_markers;
pub mod metadata;
pub mod mission_recording;
pub mod rerun_perception;
pub mod skin_messages;

pub use metadata::RecordingMetadata;
pub use mission_recording::MissionRecording;

#[cfg(test)]
mod tests;
