//! The edges: MCAP recording and replay in ROS 2 conventions, and a ROS 2
//! `Robot` over DDS.
#![warn(missing_docs)]
