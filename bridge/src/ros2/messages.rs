//! The live bridge's side of the shared message types: the `ros2_client`
//! marker trait on them, and checked conversions between them and the
//! robot boundary's types. A message that fails a check becomes a
//! [`Rejection`] naming the topic and field; it is never partly used.

use std::time::{SystemTime, UNIX_EPOCH};

use handsight_robot::{EePose, SkinFrame, SkinLayout, Twist, Wrench};
use nalgebra::Vector3 as NVector3;

use super::rejections::{RejectReason, Rejection};
use crate::mcap::msgs::geometry_msgs::{
    Point, Pose, PoseStamped, Quaternion, Twist as TwistMsg, TwistStamped, Vector3,
    Wrench as WrenchMsg, WrenchStamped,
};
use crate::mcap::msgs::handsight_msgs::SkinFrame as SkinFrameMsg;
use crate::mcap::msgs::std_msgs::{Float64, Header};

impl ros2_client::Message for WrenchStamped {}
impl ros2_client::Message for PoseStamped {}
impl ros2_client::Message for TwistStamped {}
impl ros2_client::Message for SkinFrameMsg {}
impl ros2_client::Message for Float64 {}

/// Nanoseconds since the Unix epoch on this machine's clock: the stamp ROS 2
/// drivers put in headers.
pub fn wall_stamp_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(0)
}

fn reject(reason: RejectReason, detail: String) -> Rejection {
    Rejection { reason, detail }
}

fn check_frame(topic: &str, header: &Header, expected: &str) -> Result<(), Rejection> {
    if header.frame_id == expected {
        Ok(())
    } else {
        Err(reject(
            RejectReason::WrongFrame,
            format!(
                "{topic}: frame_id {:?}, expected {expected:?}",
                header.frame_id
            ),
        ))
    }
}

fn check_finite(topic: &str, names: &[&str], values: &[f64]) -> Result<(), Rejection> {
    for (name, v) in names.iter().zip(values) {
        if !v.is_finite() {
            return Err(reject(
                RejectReason::NonFinite,
                format!("{topic}: {name} is {v}"),
            ));
        }
    }
    Ok(())
}

fn vec3(v: &NVector3<f64>) -> Vector3 {
    Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn nvec3(v: &Vector3) -> NVector3<f64> {
    NVector3::new(v.x, v.y, v.z)
}

/// A wrench as a `WrenchStamped` in `frame`.
pub fn wrench_to_msg(wrench: &Wrench, stamp_ns: u64, frame: &str) -> WrenchStamped {
    WrenchStamped {
        header: Header::new(stamp_ns, frame),
        wrench: WrenchMsg {
            force: vec3(&wrench.force),
            torque: vec3(&wrench.torque),
        },
    }
}

/// The wrench in `msg`, which must be in `frame` and finite.
pub fn wrench_from_msg(msg: &WrenchStamped, topic: &str, frame: &str) -> Result<Wrench, Rejection> {
    check_frame(topic, &msg.header, frame)?;
    let (f, t) = (&msg.wrench.force, &msg.wrench.torque);
    check_finite(
        topic,
        &[
            "force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z",
        ],
        &[f.x, f.y, f.z, t.x, t.y, t.z],
    )?;
    Ok(Wrench::new(nvec3(f), nvec3(t)))
}

/// A pose as a `PoseStamped` in `frame`.
pub fn pose_to_msg(pose: &EePose, stamp_ns: u64, frame: &str) -> PoseStamped {
    let [x, y, z, qx, qy, qz, qw] = pose.to_array();
    PoseStamped {
        header: Header::new(stamp_ns, frame),
        pose: Pose {
            position: Point { x, y, z },
            orientation: Quaternion {
                x: qx,
                y: qy,
                z: qz,
                w: qw,
            },
        },
    }
}

/// The pose in `msg`, which must be in `frame`, finite, with a quaternion of
/// norm within `[0.9, 1.1]` (normalised here).
pub fn pose_from_msg(msg: &PoseStamped, topic: &str, frame: &str) -> Result<EePose, Rejection> {
    check_frame(topic, &msg.header, frame)?;
    let (p, q) = (&msg.pose.position, &msg.pose.orientation);
    let values = [p.x, p.y, p.z, q.x, q.y, q.z, q.w];
    check_finite(
        topic,
        &[
            "position.x",
            "position.y",
            "position.z",
            "orientation.x",
            "orientation.y",
            "orientation.z",
            "orientation.w",
        ],
        &values,
    )?;
    EePose::from_array(&values)
        .map_err(|e| reject(RejectReason::OutOfRange, format!("{topic}: {e}")))
}

/// A twist as a `TwistStamped` in `frame`.
pub fn twist_to_msg(twist: &Twist, stamp_ns: u64, frame: &str) -> TwistStamped {
    TwistStamped {
        header: Header::new(stamp_ns, frame),
        twist: TwistMsg {
            linear: vec3(&twist.linear),
            angular: vec3(&twist.angular),
        },
    }
}

/// The twist in `msg`, which must be in `frame` and finite.
pub fn twist_from_msg(msg: &TwistStamped, topic: &str, frame: &str) -> Result<Twist, Rejection> {
    check_frame(topic, &msg.header, frame)?;
    let (l, a) = (&msg.twist.linear, &msg.twist.angular);
    check_finite(
        topic,
        &[
            "linear.x",
            "linear.y",
            "linear.z",
            "angular.x",
            "angular.y",
            "angular.z",
        ],
        &[l.x, l.y, l.z, a.x, a.y, a.z],
    )?;
    Ok(Twist::new(nvec3(l), nvec3(a)))
}

/// One hand's skin frame as a `SkinFrame` message (distance NaN where
/// nothing is in range, as the `.msg` says).
pub fn skin_to_msg(skin: &SkinFrame, hand: &str, stamp_ns: u64, frame: &str) -> SkinFrameMsg {
    let mut msg = SkinFrameMsg {
        header: Header::new(stamp_ns, frame),
        hand: hand.to_string(),
        proximity_raw: Vec::with_capacity(skin.cells.len()),
        distance_m: Vec::with_capacity(skin.cells.len()),
        forces_n: Vec::with_capacity(3 * skin.cells.len()),
        valid: Vec::with_capacity(skin.cells.len()),
    };
    for c in &skin.cells {
        msg.proximity_raw.push(c.proximity_raw);
        msg.distance_m.push(c.distance_m.unwrap_or(f64::NAN));
        msg.forces_n.extend_from_slice(&c.forces_n);
        msg.valid.push(c.valid);
    }
    msg
}

/// Checks a skin message against `hand`, `frame` and `layout` (one entry per
/// layout cell in every array, three forces per cell), then writes it into
/// `out` with the cell poses from the layout. `out` is untouched when the
/// message is refused.
pub fn skin_from_msg(
    msg: &SkinFrameMsg,
    topic: &str,
    hand: &str,
    frame: &str,
    layout: &SkinLayout,
    out: &mut SkinFrame,
) -> Result<(), Rejection> {
    check_frame(topic, &msg.header, frame)?;
    if msg.hand != hand {
        return Err(reject(
            RejectReason::WrongSize,
            format!("{topic}: hand {:?}, expected {hand:?}", msg.hand),
        ));
    }
    let n = layout.len();
    for (field, len, expected) in [
        ("proximity_raw", msg.proximity_raw.len(), n),
        ("distance_m", msg.distance_m.len(), n),
        ("forces_n", msg.forces_n.len(), 3 * n),
        ("valid", msg.valid.len(), n),
    ] {
        if len != expected {
            return Err(reject(
                RejectReason::WrongSize,
                format!("{topic}: {field} has {len} entries, the layout needs {expected}"),
            ));
        }
    }
    for k in 0..n {
        let p = msg.proximity_raw[k];
        let d = msg.distance_m[k];
        let f = &msg.forces_n[3 * k..3 * k + 3];
        check_finite(topic, &[&format!("proximity_raw[{k}]")], &[p])?;
        for (i, v) in f.iter().enumerate() {
            check_finite(topic, &[&format!("forces_n[{}]", 3 * k + i)], &[*v])?;
        }
        if d.is_infinite() {
            return Err(reject(
                RejectReason::NonFinite,
                format!("{topic}: distance_m[{k}] is {d}"),
            ));
        }
        if !(0.0..=1.0).contains(&p) {
            return Err(reject(
                RejectReason::OutOfRange,
                format!("{topic}: proximity_raw[{k}] is {p}, allowed [0, 1]"),
            ));
        }
        if d < 0.0 {
            return Err(reject(
                RejectReason::OutOfRange,
                format!("{topic}: distance_m[{k}] is {d}, allowed [0, inf) m or NaN"),
            ));
        }
    }
    out.cells.clear();
    for (k, cell) in layout.cells.iter().enumerate() {
        let d = msg.distance_m[k];
        out.cells.push(handsight_robot::SkinCellReading {
            pose_in_hand: cell.pose_in_hand,
            proximity_raw: msg.proximity_raw[k],
            distance_m: (!d.is_nan()).then_some(d),
            forces_n: [
                msg.forces_n[3 * k],
                msg.forces_n[3 * k + 1],
                msg.forces_n[3 * k + 2],
            ],
            valid: msg.valid[k],
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use handsight_robot::SkinCellReading;

    #[test]
    fn skin_round_trips_and_bad_skins_are_named() {
        let layout = SkinLayout::tomm_hand();
        let mut skin = SkinFrame::idle(&layout);
        skin.cells[3] = SkinCellReading {
            distance_m: Some(0.012),
            proximity_raw: 0.4,
            forces_n: [0.1, 0.2, 0.3],
            valid: false,
            ..skin.cells[3]
        };
        let msg = skin_to_msg(&skin, "left", 5, "left_hand");
        let mut back = SkinFrame::default();
        skin_from_msg(&msg, "/l", "left", "left_hand", &layout, &mut back).unwrap();
        assert_eq!(back, skin);

        let mut short = msg.clone();
        short.valid.pop();
        let e = skin_from_msg(&short, "/l", "left", "left_hand", &layout, &mut back);
        assert_eq!(e.unwrap_err().reason, RejectReason::WrongSize);
        let mut nan = msg.clone();
        nan.forces_n[7] = f64::NAN;
        let e = skin_from_msg(&nan, "/l", "left", "left_hand", &layout, &mut back).unwrap_err();
        assert_eq!(e.reason, RejectReason::NonFinite);
        assert!(e.detail.contains("forces_n[7]"), "{e}");
        let e = skin_from_msg(&msg, "/l", "right", "left_hand", &layout, &mut back);
        assert_eq!(e.unwrap_err().reason, RejectReason::WrongSize);
        let e = skin_from_msg(&msg, "/l", "left", "right_hand", &layout, &mut back);
        assert_eq!(e.unwrap_err().reason, RejectReason::WrongFrame);
        assert_eq!(back, skin, "a refused message leaves the frame alone");
    }

    #[test]
    fn wrench_pose_and_twist_checks() {
        let w = Wrench::new(NVector3::new(1.0, 2.0, 3.0), NVector3::new(0.1, 0.2, 0.3));
        let mut m = wrench_to_msg(&w, 1, "left_hand");
        assert_eq!(wrench_from_msg(&m, "/w", "left_hand").unwrap(), w);
        m.wrench.torque.y = f64::NAN;
        let e = wrench_from_msg(&m, "/w", "left_hand").unwrap_err();
        assert!(e.detail.contains("torque.y"), "{e}");
        let mut p = pose_to_msg(&EePose::identity(), 1, "world");
        assert!(pose_from_msg(&p, "/p", "world").is_ok());
        assert_eq!(
            pose_from_msg(&p, "/p", "map").unwrap_err().reason,
            RejectReason::WrongFrame
        );
        p.pose.orientation.w = 3.0;
        assert_eq!(
            pose_from_msg(&p, "/p", "world").unwrap_err().reason,
            RejectReason::OutOfRange
        );
        let mut t = twist_to_msg(&Twist::zero(), 1, "world");
        t.twist.linear.x = f64::INFINITY;
        assert_eq!(
            twist_from_msg(&t, "/t", "world").unwrap_err().reason,
            RejectReason::NonFinite
        );
    }
}
