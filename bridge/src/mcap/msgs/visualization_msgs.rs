//! `visualization_msgs`: markers, in the ROS 2 Humble definition (without
//! the texture and mesh-file fields that Iron added).

use serde::{Deserialize, Serialize};

use super::builtin_interfaces::Duration;
use super::geometry_msgs::{Point, Pose, Vector3};
use super::std_msgs::{ColorRGBA, Header};

/// `visualization_msgs/msg/Marker`: one shape for RViz or Foxglove.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    /// Time and frame.
    pub header: Header,
    /// Namespace; with `id`, names the marker.
    pub ns: String,
    /// ID within the namespace.
    pub id: i32,
    /// Shape, one of `Marker::ARROW ..= TRIANGLE_LIST`.
    pub r#type: i32,
    /// `Marker::ADD`, `DELETE` or `DELETEALL`.
    pub action: i32,
    /// Pose in the header's frame.
    pub pose: Pose,
    /// Size, m (1, 1, 1 is the default size).
    pub scale: Vector3,
    /// Colour.
    pub color: ColorRGBA,
    /// How long the marker lasts; zero is forever.
    pub lifetime: Duration,
    /// Whether to retransform into its frame every time step.
    pub frame_locked: bool,
    /// Points, for the list types.
    pub points: Vec<Point>,
    /// Per-point colours: empty or one per point.
    pub colors: Vec<ColorRGBA>,
    /// Text, for `TEXT_VIEW_FACING`.
    pub text: String,
    /// Mesh URI, for `MESH_RESOURCE`.
    pub mesh_resource: String,
    /// Whether to use the mesh's own materials.
    pub mesh_use_embedded_materials: bool,
}

impl Marker {
    /// An arrow.
    pub const ARROW: i32 = 0;
    /// A cube.
    pub const CUBE: i32 = 1;
    /// A sphere.
    pub const SPHERE: i32 = 2;
    /// A cylinder.
    pub const CYLINDER: i32 = 3;
    /// A line strip through `points`.
    pub const LINE_STRIP: i32 = 4;
    /// Line segments between pairs of `points`.
    pub const LINE_LIST: i32 = 5;
    /// A cube at each of `points` (the voxel map).
    pub const CUBE_LIST: i32 = 6;
    /// A sphere at each of `points`.
    pub const SPHERE_LIST: i32 = 7;
    /// A square at each of `points`.
    pub const POINTS: i32 = 8;
    /// Text facing the camera.
    pub const TEXT_VIEW_FACING: i32 = 9;
    /// A mesh.
    pub const MESH_RESOURCE: i32 = 10;
    /// Triangles from triples of `points`.
    pub const TRIANGLE_LIST: i32 = 11;
    /// Add or modify.
    pub const ADD: i32 = 0;
    /// Delete this marker.
    pub const DELETE: i32 = 2;
    /// Delete every marker (in the namespace, if given).
    pub const DELETEALL: i32 = 3;
}

/// `visualization_msgs/msg/MarkerArray`: several markers at once.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MarkerArray {
    /// The markers.
    pub markers: Vec<Marker>,
}

ros_message!(
    Marker,
    "visualization_msgs",
    "Marker",
    [Header, Pose, Vector3, ColorRGBA, Duration, Point]
);
ros_message!(MarkerArray, "visualization_msgs", "MarkerArray", [Marker]);
