//! Where to go: the tactile voxel map, zig-zag coverage, push and re-push
//! poses, bimanual grasp synthesis and collision queries, after paper 003
//! (Tactile Hide-and-Seek, section III-B). Pure geometry on nalgebra and
//! parry3d: no simulator, no behaviour tree.
#![warn(missing_docs)]

mod arm_region;
mod collision;
mod config;
mod connector;
mod coverage;
mod error;
mod gap_passes;
mod grasp_synthesis;
mod grid;
mod hand_sweep;
mod keep_out;
mod lift_profile;
mod low_route;
mod map_export;
mod objects;
mod push;
mod ray_traversal;
mod reachability;
mod repush;
mod search;
mod search_path;
mod singulate;
mod svg;
mod tactile_frame;
mod voxel_map;
mod zigzag;

pub use arm_region::{Arm, ArmRegion};
pub use collision::{bounding_box, CollisionRegion, HandShape};
pub use config::{GraspConfig, HandConfig, MapConfig, PlanningConfig, PushConfig, ZigzagConfig};
pub use coverage::Coverage;
pub use error::PlanningError;
pub use grasp_synthesis::{
    synthesize_bimanual_grasp, BimanualGrasp, GraspRejections, GraspSynthesis, HandGrasp,
};
pub use grid::{VoxelGrid, VoxelIndex};
pub use hand_sweep::sweep_box;
pub use map_export::{MapSnapshot, ObjectRecord, RegionRecord, VoxelRecord};
pub use objects::{LabelledObject, ObjectBounds, ObjectId, ObjectLabel};
pub use push::{
    contact_normal, estimate_object_centre, plan_push, push_normal, NormalSource, PushPlan,
};
pub use ray_traversal::traverse_segment;
pub use repush::{
    distance_outside_xy_m, pushes_further_out, RepushOutcome, RepushPlan, RepushPlanner,
    SideRejections,
};
pub use search::{ArmSearch, BimanualSearch, BimanualStatus, SearchStatus};
pub use singulate::{
    plan_singulation, SingulationOutcome, SingulationPlan, SingulationRejections, SingulationScene,
    SINGULATION_SIDES, SINGULATION_STANDOFF_M,
};
pub use tactile_frame::{HandSweep, ProximityRay, TactileFrame};
pub use voxel_map::{IntegrationStats, VoxelMap, VoxelState};
pub use zigzag::{lane_layout, plan_zigzag, LaneLayout, PathPoint, ZigzagPlan};
