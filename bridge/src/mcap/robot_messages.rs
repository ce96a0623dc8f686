//! The robot's types as ROS messages and back. Every conversion keeps the
//! bits of every `f64` (CDR stores them as they are), so a recorded
//! observation reads back equal, except its time, which a ROS stamp holds
//! to the nanosecond.

use handsight_robot::{EePose, SkinCellReading, Twist, Wrench};
use nalgebra::{Isometry3, Quaternion as NaQuaternion, Translation3, UnitQuaternion, Vector3};

use super::msgs::geometry_msgs::{self as geo, Point, Pose};
use super::msgs::handsight_msgs::SkinFrame as SkinFrameMsg;
use super::msgs::std_msgs::Header;
use crate::BridgeError;

/// The world frame's name in recordings.
pub const WORLD_FRAME: &str = "world";

/// A hand's frame name: `left_hand` or `right_hand`.
pub fn hand_frame(hand: &str) -> String {
    format!("{hand}_hand")
}

/// Robot time (s) as nanoseconds on the recording's clock, rounded to the
/// nearest nanosecond. Refuses what a ROS stamp cannot hold: negative or
/// non-finite times and times past `i32::MAX` s.
pub fn time_s_to_ns(what: &str, time_s: f64) -> Result<u64, BridgeError> {
    const MAX_S: f64 = i32::MAX as f64;
    if !time_s.is_finite() || !(0.0..MAX_S).contains(&time_s) {
        return Err(BridgeError::Unrecordable {
            what: what.to_string(),
            reason: format!("time {time_s} s is outside [0, {MAX_S}) s"),
        });
    }
    Ok((time_s * 1e9).round() as u64)
}

/// Nanoseconds on the recording's clock as robot time, s (the nearest
/// `f64` to `ns / 1e9`).
pub fn ns_to_time_s(ns: u64) -> f64 {
    ns as f64 / 1e9
}

fn quaternion_msg(q: &UnitQuaternion<f64>) -> geo::Quaternion {
    let q = q.quaternion();
    geo::Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

/// A recorded quaternion as a unit quaternion, bit for bit (no
/// renormalisation); refuses a non-finite one or one further than 1e-6
/// from unit norm.
fn unit_quaternion(
    q: &geo::Quaternion,
    topic: &str,
    time_ns: u64,
    field: &str,
) -> Result<UnitQuaternion<f64>, BridgeError> {
    let raw = NaQuaternion::new(q.w, q.x, q.y, q.z);
    let norm = raw.norm();
    if !norm.is_finite() || (norm - 1.0).abs() > 1e-6 {
        return Err(BridgeError::BadRecordedValue {
            topic: topic.to_string(),
            time_ns,
            field: field.to_string(),
            reason: format!("quaternion norm {norm}, expected 1 +- 1e-6"),
        });
    }
    Ok(UnitQuaternion::new_unchecked(raw))
}

fn vector_msg(v: &Vector3<f64>) -> geo::Vector3 {
    geo::Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn vector(v: &geo::Vector3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// A pose as a `geometry_msgs/Pose`.
pub fn pose_msg(translation_m: &Vector3<f64>, rotation: &UnitQuaternion<f64>) -> Pose {
    Pose {
        position: Point {
            x: translation_m.x,
            y: translation_m.y,
            z: translation_m.z,
        },
        orientation: quaternion_msg(rotation),
    }
}

/// An end-effector pose as a `geometry_msgs/Pose` (world frame).
pub fn ee_pose_msg(pose: &EePose) -> Pose {
    pose_msg(&pose.position_m, &pose.orientation)
}

/// A recorded pose as an [`EePose`]; `topic` and `time_ns` name it in errors.
pub fn ee_pose_from_msg(pose: &Pose, topic: &str, time_ns: u64) -> Result<EePose, BridgeError> {
    let p = &pose.position;
    Ok(EePose::new(
        Vector3::new(p.x, p.y, p.z),
        unit_quaternion(&pose.orientation, topic, time_ns, "pose.orientation")?,
    ))
}

/// A recorded pose as an isometry (a skin cell's frame in its hand).
pub fn isometry_from_msg(
    pose: &Pose,
    topic: &str,
    time_ns: u64,
    field: &str,
) -> Result<Isometry3<f64>, BridgeError> {
    let p = &pose.position;
    Ok(Isometry3::from_parts(
        Translation3::new(p.x, p.y, p.z),
        unit_quaternion(&pose.orientation, topic, time_ns, field)?,
    ))
}

/// A wrench as a `geometry_msgs/Wrench`.
pub fn wrench_msg(w: &Wrench) -> geo::Wrench {
    geo::Wrench {
        force: vector_msg(&w.force),
        torque: vector_msg(&w.torque),
    }
}

/// A recorded wrench.
pub fn wrench_from_msg(w: &geo::Wrench) -> Wrench {
    Wrench::new(vector(&w.force), vector(&w.torque))
}

/// A twist as a `geometry_msgs/Twist`.
pub fn twist_msg(t: &Twist) -> geo::Twist {
    geo::Twist {
        linear: vector_msg(&t.linear),
        angular: vector_msg(&t.angular),
    }
}

/// A recorded twist.
pub fn twist_from_msg(t: &geo::Twist) -> Twist {
    Twist::new(vector(&t.linear), vector(&t.angular))
}

/// One hand's skin readings as a `handsight_msgs/SkinFrame`; a cell that
/// detects nothing has distance NaN. The cell frames go separately (they
/// rarely change), see [`skin_cells_from_msg`].
pub fn skin_frame_msg(header: Header, hand: &str, cells: &[SkinCellReading]) -> SkinFrameMsg {
    let mut msg = SkinFrameMsg {
        header,
        hand: hand.to_string(),
        proximity_raw: Vec::with_capacity(cells.len()),
        distance_m: Vec::with_capacity(cells.len()),
        forces_n: Vec::with_capacity(3 * cells.len()),
        valid: Vec::with_capacity(cells.len()),
    };
    for c in cells {
        msg.proximity_raw.push(c.proximity_raw);
        msg.distance_m.push(c.distance_m.unwrap_or(f64::NAN));
        msg.forces_n.extend_from_slice(&c.forces_n);
        msg.valid.push(c.valid);
    }
    msg
}

/// A recorded skin frame with its hand's cell frames as readings; the
/// arrays must have one entry per cell frame (three for `forces_n`), and a
/// distance is NaN (nothing detected) or finite and not negative.
pub fn skin_cells_from_msg(
    msg: &SkinFrameMsg,
    cell_poses: &[Isometry3<f64>],
    topic: &str,
    time_ns: u64,
) -> Result<Vec<SkinCellReading>, BridgeError> {
    let n = cell_poses.len();
    let bad = |field: &str, reason: String| BridgeError::BadRecordedValue {
        topic: topic.to_string(),
        time_ns,
        field: field.to_string(),
        reason,
    };
    let lengths = [
        ("proximity_raw", msg.proximity_raw.len(), n),
        ("distance_m", msg.distance_m.len(), n),
        ("forces_n", msg.forces_n.len(), 3 * n),
        ("valid", msg.valid.len(), n),
    ];
    for (field, actual, expected) in lengths {
        if actual != expected {
            return Err(bad(
                field,
                format!("{actual} entries, expected {expected} for the hand's {n} cells"),
            ));
        }
    }
    let mut cells = Vec::with_capacity(n);
    for (k, pose) in cell_poses.iter().enumerate() {
        let d = msg.distance_m[k];
        let distance_m = if d.is_nan() {
            None
        } else if d.is_finite() && d >= 0.0 {
            Some(d)
        } else {
            return Err(bad(
                &format!("distance_m[{k}]"),
                format!("{d}, expected NaN (nothing detected) or [0, inf) m"),
            ));
        };
        cells.push(SkinCellReading {
            pose_in_hand: *pose,
            proximity_raw: msg.proximity_raw[k],
            distance_m,
            forces_n: [
                msg.forces_n[3 * k],
                msg.forces_n[3 * k + 1],
                msg.forces_n[3 * k + 2],
            ],
            valid: msg.valid[k],
        });
    }
    Ok(cells)
}
