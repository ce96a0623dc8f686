//! What really is in the simulated world, kept apart from the observation:
//! for tests, datasets and scoring. Perception and behaviours never read it.

use handsight_robot::PerHand;
use nalgebra::Isometry3;

use crate::WeightClass;

/// One object as it really is.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectTruth {
    /// Catalogue name.
    pub name: String,
    /// Weight class.
    pub weight: WeightClass,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Pose of the object frame (the shape's centre), world frame.
    pub pose: Isometry3<f64>,
}

/// The world as it really is at one frame.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct GroundTruth {
    /// Simulation time, s.
    pub time_s: f64,
    /// Every object, in scene order.
    pub objects: Vec<ObjectTruth>,
    /// Per hand: the mean normal contact force over the last frame on each
    /// object (by index in `objects`), N; objects not touched are absent.
    pub hand_contacts_n: PerHand<Vec<(usize, f64)>>,
    /// Per hand: the drive's set-point, world frame.
    pub setpoints: PerHand<Isometry3<f64>>,
}
