//! How to move: admittance, grasp force allocation (Clarabel), width
//! regulation, tendon and servo finger control.
#![warn(missing_docs)]
