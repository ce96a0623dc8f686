//! How to move: admittance, grasp force allocation (Clarabel), width
//! regulation, tendon and servo finger control.
#![warn(missing_docs)]

mod contact;
mod error;
mod force_allocation;
mod grasp_load;
mod grasp_problem;

pub use contact::Contact;
pub use error::ControlError;
pub use force_allocation::{
    Allocation, AllocationConfig, AllocationOutcome, ForceAllocator, GraspForces, HandForce,
};
pub use grasp_load::{GraspLoadConfig, WeightClass};
pub use grasp_problem::{FrictionModel, GraspProblem, Objective};
