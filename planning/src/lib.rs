//! Where to go: the tactile voxel map, zig-zag coverage, push and re-push
//! poses, bimanual grasp synthesis and collision queries.
#![warn(missing_docs)]
