//! `sensor_msgs`: point clouds and joint states.

use serde::{Deserialize, Serialize};

use super::std_msgs::Header;

/// `sensor_msgs/msg/PointField`: one field of a point's binary layout.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PointField {
    /// Field name, e.g. `x`.
    pub name: String,
    /// Byte offset from the start of the point.
    pub offset: u32,
    /// One of the `PointField::INT8 ..= FLOAT64` codes.
    pub datatype: u8,
    /// How many elements the field has.
    pub count: u32,
}

impl PointField {
    /// `int8`.
    pub const INT8: u8 = 1;
    /// `uint8`.
    pub const UINT8: u8 = 2;
    /// `int16`.
    pub const INT16: u8 = 3;
    /// `uint16`.
    pub const UINT16: u8 = 4;
    /// `int32`.
    pub const INT32: u8 = 5;
    /// `uint32`.
    pub const UINT32: u8 = 6;
    /// `float32`.
    pub const FLOAT32: u8 = 7;
    /// `float64`.
    pub const FLOAT64: u8 = 8;
}

/// `sensor_msgs/msg/PointCloud2`: points as a binary blob described by
/// `fields`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PointCloud2 {
    /// Time and frame.
    pub header: Header,
    /// Rows; 1 for an unordered cloud.
    pub height: u32,
    /// Points per row.
    pub width: u32,
    /// The layout of one point.
    pub fields: Vec<PointField>,
    /// Whether `data` is big-endian.
    pub is_bigendian: bool,
    /// Bytes per point.
    pub point_step: u32,
    /// Bytes per row.
    pub row_step: u32,
    /// `row_step * height` bytes of points.
    #[serde(with = "super::byte_sequence")]
    pub data: Vec<u8>,
    /// True when no point is invalid.
    pub is_dense: bool,
}

/// `sensor_msgs/msg/JointState`: positions, velocities and efforts of
/// named joints (the gripper's opening and force).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointState {
    /// Time and frame.
    pub header: Header,
    /// Joint names.
    pub name: Vec<String>,
    /// Positions, m or rad; empty or one per name.
    pub position: Vec<f64>,
    /// Velocities, m/s or rad/s; empty or one per name.
    pub velocity: Vec<f64>,
    /// Efforts, N or N m; empty or one per name.
    pub effort: Vec<f64>,
}

/// Bytes per point of a [`tactile_cloud`]: x, y, z as `float32` at 0, 4, 8,
/// then r, g, b as `uint8` at 12, 13, 14 and one byte of padding.
pub const TACTILE_POINT_STEP: u32 = 16;

/// One point of a tactile cloud: position in the cloud's frame, m, and a
/// colour (e.g. contact force or proximity mapped to a colour).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ColoredPoint {
    /// Position, m.
    pub xyz: [f32; 3],
    /// Colour, 0-255 per channel.
    pub rgb: [u8; 3],
}

/// An unordered little-endian `PointCloud2` with fields x, y, z (`float32`)
/// and r, g, b (`uint8`), [`TACTILE_POINT_STEP`] bytes a point.
pub fn tactile_cloud(header: Header, points: &[ColoredPoint]) -> PointCloud2 {
    let field = |name: &str, offset: u32, datatype: u8| PointField {
        name: name.to_string(),
        offset,
        datatype,
        count: 1,
    };
    let mut data = Vec::with_capacity(points.len() * TACTILE_POINT_STEP as usize);
    for p in points {
        for c in p.xyz {
            data.extend_from_slice(&c.to_le_bytes());
        }
        data.extend_from_slice(&p.rgb);
        data.push(0);
    }
    PointCloud2 {
        header,
        height: 1,
        width: points.len() as u32,
        fields: vec![
            field("x", 0, PointField::FLOAT32),
            field("y", 4, PointField::FLOAT32),
            field("z", 8, PointField::FLOAT32),
            field("r", 12, PointField::UINT8),
            field("g", 13, PointField::UINT8),
            field("b", 14, PointField::UINT8),
        ],
        is_bigendian: false,
        point_step: TACTILE_POINT_STEP,
        row_step: TACTILE_POINT_STEP * points.len() as u32,
        data,
        is_dense: true,
    }
}

ros_message!(PointField, "sensor_msgs", "PointField", []);
ros_message!(JointState, "sensor_msgs", "JointState", [Header]);
ros_message!(
    PointCloud2,
    "sensor_msgs",
    "PointCloud2",
    [Header, PointField]
);
