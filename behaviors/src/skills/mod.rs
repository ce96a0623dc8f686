//! The skills the task nodes start and poll: each one a motion with its own
//! state, stepped once per cycle by the mission runtime with the latest
//! observation, returning hand commands. Controllers come from
//! `handsight-control`; skills sequence them and decide when they are done.

mod force_guard;
mod grasp_lift;
mod hand_frames;
mod palm_contact;
mod path_following;
mod pose_tracking;
mod push;
mod safe_stop;
mod skill_status;
mod skills_config;
mod squeeze;
mod trajectory;

pub use force_guard::{guard_crossed, max_cell_force_n, skin_guard_away, touched, wrist_force_n};
pub use grasp_lift::{GraspLiftHold, LoadWindow};
pub use hand_frames::{
    hand_measurement, palm_normal, planner_pose, robot_orientation, robot_pose, skin_tare,
};
pub use palm_contact::Recentre;
pub use path_following::PathFollower;
pub use pose_tracking::{distance_m, move_through, track_pose};
pub use push::PushSkill;
pub use safe_stop::safe_stop;
pub use skill_status::SkillStatus;
pub use skills_config::SkillsConfig;
pub use squeeze::{ApproachTouch, VerificationSqueeze};
pub use trajectory::Trajectory;
