//! How to move: admittance, grasp force allocation (Clarabel), width
//! regulation, tendon and servo finger control.
#![warn(missing_docs)]

mod admittance;
mod admittance_config;
mod allocation;
mod allocation_config;
mod contact;
mod control_config;
mod error;
mod force_allocation;
mod force_limited_push;
mod grasp_closing;
mod grasp_load;
mod grasp_problem;
mod grasp_socp;
mod tool_gravity;
mod width_regulator;
mod wrench_filter;

pub use admittance::{task_frame_along, Admittance, AdmittanceInput, VelocityCap};
pub use admittance_config::{AdmittanceConfig, WrenchSource};
pub use allocation::{Allocation, AllocationOutcome, GraspForces, HandForce};
pub use allocation_config::AllocationConfig;
pub use contact::Contact;
pub use control_config::ControlConfig;
pub use error::ControlError;
pub use force_allocation::ForceAllocator;
pub use force_limited_push::{ForceLimitedPush, HandMeasurement, PushConfig, PushStep};
pub use grasp_closing::{ClosingPhase, ClosingStep, GraspClosing, GraspClosingConfig};
pub use grasp_load::{GraspLoadConfig, WeightClass};
pub use grasp_problem::{FrictionModel, GraspProblem, Objective};
pub use tool_gravity::ToolGravity;
pub use width_regulator::{GraspState, WidthRegulator, WidthRegulatorConfig};
pub use wrench_filter::WrenchFilter;
