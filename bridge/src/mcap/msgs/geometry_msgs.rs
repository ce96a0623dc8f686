//! `geometry_msgs`: vectors, points, orientations, poses, wrenches, twists
//! and transforms, plain and stamped. SI units: m, rad, N, N m, m/s, rad/s.

use serde::{Deserialize, Serialize};

use super::std_msgs::Header;

/// `geometry_msgs/msg/Vector3`: a vector in free space.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component.
    pub z: f64,
}

/// `geometry_msgs/msg/Point`: a position in free space, m.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// z, m.
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion`: an orientation; the default is the
/// identity, as in the `.msg` defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x (vector part).
    pub x: f64,
    /// y (vector part).
    pub y: f64,
    /// z (vector part).
    pub z: f64,
    /// w (scalar part).
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Self {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

/// `geometry_msgs/msg/Pose`: position and orientation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position, m.
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}

/// `geometry_msgs/msg/PoseStamped`: a pose in a frame at a time.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Time and frame.
    pub header: Header,
    /// The pose.
    pub pose: Pose,
}

/// `geometry_msgs/msg/PoseArray`: several poses in one frame at one time
/// (a hand's skin cell frames).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseArray {
    /// Time and frame.
    pub header: Header,
    /// The poses.
    pub poses: Vec<Pose>,
}

/// `geometry_msgs/msg/Wrench`: force and torque.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Wrench {
    /// Force, N.
    pub force: Vector3,
    /// Torque, N m.
    pub torque: Vector3,
}

/// `geometry_msgs/msg/WrenchStamped`: a wrench in a frame at a time.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WrenchStamped {
    /// Time and frame.
    pub header: Header,
    /// The wrench.
    pub wrench: Wrench,
}

/// `geometry_msgs/msg/Twist`: linear and angular velocity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity, m/s.
    pub linear: Vector3,
    /// Angular velocity, rad/s.
    pub angular: Vector3,
}

/// `geometry_msgs/msg/TwistStamped`: a twist in a frame at a time.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TwistStamped {
    /// Time and frame.
    pub header: Header,
    /// The twist.
    pub twist: Twist,
}

/// `geometry_msgs/msg/Transform`: a rigid transform between two frames.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Translation, m.
    pub translation: Vector3,
    /// Rotation.
    pub rotation: Quaternion,
}

/// `geometry_msgs/msg/TransformStamped`: the transform from `header.frame_id`
/// to `child_frame_id` at `header.stamp`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    /// Time and parent frame.
    pub header: Header,
    /// The child frame.
    pub child_frame_id: String,
    /// Pose of the child frame in the parent frame.
    pub transform: Transform,
}

ros_message!(Vector3, "geometry_msgs", "Vector3", []);
ros_message!(Point, "geometry_msgs", "Point", []);
ros_message!(Quaternion, "geometry_msgs", "Quaternion", []);
ros_message!(Pose, "geometry_msgs", "Pose", [Point, Quaternion]);
ros_message!(PoseStamped, "geometry_msgs", "PoseStamped", [Header, Pose]);
ros_message!(PoseArray, "geometry_msgs", "PoseArray", [Header, Pose]);
ros_message!(Wrench, "geometry_msgs", "Wrench", [Vector3]);
ros_message!(
    WrenchStamped,
    "geometry_msgs",
    "WrenchStamped",
    [Header, Wrench]
);
ros_message!(Twist, "geometry_msgs", "Twist", [Vector3]);
ros_message!(
    TwistStamped,
    "geometry_msgs",
    "TwistStamped",
    [Header, Twist]
);
ros_message!(
    Transform,
    "geometry_msgs",
    "Transform",
    [Vector3, Quaternion]
);
ros_message!(
    TransformStamped,
    "geometry_msgs",
    "TransformStamped",
    [Header, Transform]
);
