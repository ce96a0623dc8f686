//! The embedded default robot: a rapier3d world with objects, two
//! skin-covered hands, wrist F/T sensors, a gripper and soft fingers.
#![warn(missing_docs)]
