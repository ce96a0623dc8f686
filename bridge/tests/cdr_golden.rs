//! Golden CDR bytes, derived by hand from the CDR rules (OMG CORBA 3.4,
//! 9.3; XCDR1 as ROS 2 uses it):
//! - the 4-byte encapsulation header `00 01 00 00` comes first, and
//!   alignment counts from the byte after it;
//! - each primitive is aligned to its own size (f64 to 8, u32 to 4);
//! - a string is a u32 length that counts the terminating NUL, the bytes,
//!   then the NUL;
//! - a sequence is a u32 element count, then the elements;
//! - structs add no padding of their own.

use handsight_bridge::mcap::msgs::builtin_interfaces::Time;
use handsight_bridge::mcap::msgs::geometry_msgs::{Vector3, Wrench, WrenchStamped};
use handsight_bridge::mcap::msgs::sensor_msgs::{tactile_cloud, ColoredPoint, PointCloud2};
use handsight_bridge::mcap::msgs::std_msgs::Header;
use handsight_bridge::mcap::{decode_cdr, encode_cdr};

#[test]
fn wrench_stamped_golden_bytes() {
    let message = WrenchStamped {
        header: Header {
            stamp: Time { sec: 1, nanosec: 2 },
            frame_id: "ab".into(),
        },
        wrench: Wrench {
            force: Vector3 {
                x: 1.0,
                y: 2.0,
                z: 3.0,
            },
            torque: Vector3 {
                x: 4.0,
                y: 5.0,
                z: 6.0,
            },
        },
    };
    // body offset: field
    //  0: stamp.sec i32 = 1
    //  4: stamp.nanosec u32 = 2
    //  8: frame_id length u32 = 3 ("ab" + NUL)
    // 12: 'a' 'b' NUL                               -> offset 15
    // 15: one padding byte so the f64 starts at 16 (had alignment counted
    //     from the start of the buffer, header included, it would be 5)
    // 16..64: force x y z, torque x y z as f64 LE: 1.0 = 0x3FF0000000000000,
    //     2.0 = 0x4000.., 3.0 = 0x4008.., 4.0 = 0x4010.., 5.0 = 0x4014.., 6.0 = 0x4018..
    #[rustfmt::skip]
    let expected: Vec<u8> = vec![
        0x00, 0x01, 0x00, 0x00,                         // encapsulation: CDR_LE
        0x01, 0x00, 0x00, 0x00,                         // sec
        0x02, 0x00, 0x00, 0x00,                         // nanosec
        0x03, 0x00, 0x00, 0x00,                         // frame_id length
        b'a', b'b', 0x00,                               // frame_id + NUL
        0x00,                                           // pad to 8
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F, // force.x = 1
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40, // force.y = 2
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x08, 0x40, // force.z = 3
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x10, 0x40, // torque.x = 4
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x14, 0x40, // torque.y = 5
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x18, 0x40, // torque.z = 6
    ];
    let encoded = encode_cdr(&message).unwrap();
    assert_eq!(encoded, expected);
    assert_eq!(decode_cdr::<WrenchStamped>(&expected).unwrap(), message);
}

#[test]
fn point_cloud2_golden_bytes() {
    let message = tactile_cloud(
        Header {
            stamp: Time { sec: 7, nanosec: 0 },
            frame_id: "f".into(),
        },
        &[ColoredPoint {
            xyz: [1.0, -2.0, 0.5],
            rgb: [255, 128, 0],
        }],
    );
    // body offset: field
    //   0: sec = 7; 4: nanosec = 0; 8: frame_id length 2; 12: 'f' NUL -> 14
    //  14: 2 pad bytes; 16: height = 1; 20: width = 1; 24: 6 fields
    //  each PointField (starting at a multiple of 4, 20 bytes):
    //      +0 name length 2, +4 name + NUL, +6 2 pad bytes, +8 offset,
    //      +12 datatype u8, +13 3 pad bytes, +16 count = 1
    //  x at 28, y at 48, z at 68 (FLOAT32 = 7, offsets 0 4 8);
    //  r at 88, g at 108, b at 128 (UINT8 = 2, offsets 12 13 14)
    // 148: is_bigendian = 0; 149: 3 pad bytes; 152: point_step = 16;
    // 156: row_step = 16; 160: data length 16; 164: the point:
    //      1.0f32 = 0x3F800000, -2.0f32 = 0xC0000000, 0.5f32 = 0x3F000000,
    //      r g b = ff 80 00, one pad byte in the point; 180: is_dense = 1
    #[rustfmt::skip]
    let expected: Vec<u8> = vec![
        0x00, 0x01, 0x00, 0x00,             // encapsulation
        0x07, 0x00, 0x00, 0x00,             // sec
        0x00, 0x00, 0x00, 0x00,             // nanosec
        0x02, 0x00, 0x00, 0x00, b'f', 0x00, // frame_id
        0x00, 0x00,                         // pad to 4
        0x01, 0x00, 0x00, 0x00,             // height
        0x01, 0x00, 0x00, 0x00,             // width
        0x06, 0x00, 0x00, 0x00,             // fields: 6
        0x02, 0x00, 0x00, 0x00, b'x', 0x00, 0x00, 0x00,
        0x00, 0x00, 0x00, 0x00, 0x07, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,
        0x02, 0x00, 0x00, 0x00, b'y', 0x00, 0x00, 0x00,
        0x04, 0x00, 0x00, 0x00, 0x07, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,
        0x02, 0x00, 0x00, 0x00, b'z', 0x00, 0x00, 0x00,
        0x08, 0x00, 0x00, 0x00, 0x07, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,
        0x02, 0x00, 0x00, 0x00, b'r', 0x00, 0x00, 0x00,
        0x0C, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,
        0x02, 0x00, 0x00, 0x00, b'g', 0x00, 0x00, 0x00,
        0x0D, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,
        0x02, 0x00, 0x00, 0x00, b'b', 0x00, 0x00, 0x00,
        0x0E, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,
        0x00,                               // is_bigendian
        0x00, 0x00, 0x00,                   // pad to 4
        0x10, 0x00, 0x00, 0x00,             // point_step
        0x10, 0x00, 0x00, 0x00,             // row_step
        0x10, 0x00, 0x00, 0x00,             // data: 16 bytes
        0x00, 0x00, 0x80, 0x3F,             //   x = 1.0
        0x00, 0x00, 0x00, 0xC0,             //   y = -2.0
        0x00, 0x00, 0x00, 0x3F,             //   z = 0.5
        0xFF, 0x80, 0x00, 0x00,             //   r g b, pad
        0x01,                               // is_dense
    ];
    let encoded = encode_cdr(&message).unwrap();
    assert_eq!(encoded.len(), 4 + 181);
    assert_eq!(encoded, expected);
    assert_eq!(decode_cdr::<PointCloud2>(&expected).unwrap(), message);
}

#[test]
fn decoding_refuses_big_endian_and_short_data() {
    let mut bytes = encode_cdr(&WrenchStamped::default()).unwrap();
    bytes[1] = 0x00; // CDR_BE
    let error = decode_cdr::<WrenchStamped>(&bytes).unwrap_err().to_string();
    assert!(error.contains("little-endian header"), "{error}");
    let bytes = encode_cdr(&WrenchStamped::default()).unwrap();
    let error = decode_cdr::<WrenchStamped>(&bytes[..bytes.len() - 1])
        .unwrap_err()
        .to_string();
    assert!(error.contains("WrenchStamped"), "{error}");
}
