//! Signals to estimates: tactile point clouds, virtual wrenches, windows and
//! voting, the object/weight classifier, curvature filtering and grasp-state
//! fusion, finger shape estimators.
#![warn(missing_docs)]
