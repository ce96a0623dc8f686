#!/usr/bin/env python3
"""An independent ROS 2 peer for `handsight sim-node`, on Cyclone DDS.

Cyclone DDS (PyPI package `cyclonedds`) is a DDS implementation nobody here
wrote, and the default middleware of several ROS 2 distributions. This
peer talks to the sim-node the way an rclcpp/rclpy node would on the wire:
topics `rt/<name>`, type names `pkg::msg::dds_::Type_`, little-endian CDR.

It checks that
  1. a hand's wrist wrench (`geometry_msgs/WrenchStamped`) decodes: frame
     `<hand>_hand`, every number finite, a plausible stamp;
  2. its raw skin (`handsight_msgs/SkinFrame`: strings and sequences)
     decodes: 44 cells, 132 forces, proximities in [0, 1];
     its pose (`geometry_msgs/PoseStamped`) decodes: frame `world`, a unit
     quaternion;
  3. a `geometry_msgs/TwistStamped` published on `rt/<hand>/cmd_twist`
     (reliable) moves the hand: its pose advances along the commanded
     direction by at least --min-move-m.

Usage: ROS_DOMAIN_ID=55 python3 tools/ros2_peer.py [--hand left] [--timeout-s 30]
Exit code 0 when every check passes, 1 otherwise (with the reason).
"""

import argparse
import math
import os
import sys
import time
from dataclasses import dataclass

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import float64, int32, sequence, uint32
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration


# The ROS 2 message types as IDL structs, fields in .msg order; the type
# names are the ones rmw gives them on the wire.
@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32
    nanosec: uint32


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float64
    y: float64
    z: float64
    w: float64


@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point
    orientation: Quaternion


@dataclass
class PoseStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header
    pose: Pose


@dataclass
class Wrench(IdlStruct, typename="geometry_msgs::msg::dds_::Wrench_"):
    force: Vector3
    torque: Vector3


@dataclass
class WrenchStamped(IdlStruct, typename="geometry_msgs::msg::dds_::WrenchStamped_"):
    header: Header
    wrench: Wrench


@dataclass
class Twist(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3
    angular: Vector3


@dataclass
class TwistStamped(IdlStruct, typename="geometry_msgs::msg::dds_::TwistStamped_"):
    header: Header
    twist: Twist


@dataclass
class SkinFrame(IdlStruct, typename="handsight_msgs::msg::dds_::SkinFrame_"):
    header: Header
    hand: str
    proximity_raw: sequence[float64]
    distance_m: sequence[float64]
    forces_n: sequence[float64]
    valid: sequence[bool]


SENSOR_QOS = Qos(
    Policy.Reliability.BestEffort,
    Policy.Durability.Volatile,
    Policy.History.KeepLast(4),
)
COMMAND_QOS = Qos(
    Policy.Reliability.Reliable(duration(milliseconds=100)),
    Policy.Durability.Volatile,
    Policy.History.KeepLast(10),
)


class Failed(Exception):
    pass


def newest(reader):
    """The newest sample waiting on `reader`, or None."""
    samples = reader.take(N=100)
    return samples[-1] if samples else None


def wait_for(reader, what, deadline):
    while time.monotonic() < deadline:
        sample = newest(reader)
        if sample is not None:
            return sample
        time.sleep(0.01)
    raise Failed(f"no {what} before the deadline")


def check_wrench(msg, hand):
    frame = f"{hand}_hand"
    if msg.header.frame_id != frame:
        raise Failed(f"wrench frame_id {msg.header.frame_id!r}, expected {frame!r}")
    values = [
        msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z,
        msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z,
    ]
    if not all(math.isfinite(v) for v in values):
        raise Failed(f"wrench has non-finite values: {values}")
    # A hand's own weight (~1 kg on the TOMM hand) shows on the wrist F/T:
    # a decoded wrench of exactly zero means the fields were misread.
    if max(abs(v) for v in values[:3]) < 1e-6:
        raise Failed(f"wrench force is all zero: {values}")
    stamp_s = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
    if abs(stamp_s - time.time()) > 60.0:
        raise Failed(f"wrench stamp {stamp_s} s is not this machine's clock")
    return values


def check_skin(msg, hand, cells):
    frame = f"{hand}_hand"
    if msg.header.frame_id != frame or msg.hand != hand:
        raise Failed(f"skin frame_id {msg.header.frame_id!r} hand {msg.hand!r}, expected {frame!r} {hand!r}")
    sizes = (len(msg.proximity_raw), len(msg.distance_m), len(msg.forces_n), len(msg.valid))
    if sizes != (cells, cells, 3 * cells, cells):
        raise Failed(f"skin sizes {sizes}, expected {(cells, cells, 3 * cells, cells)}")
    if not all(0.0 <= p <= 1.0 for p in msg.proximity_raw):
        raise Failed(f"skin proximity outside [0, 1]: {msg.proximity_raw}")
    # NaN distance means nothing in range; anything else is a distance, m.
    if not all(math.isnan(d) or 0.0 <= d <= 1.0 for d in msg.distance_m):
        raise Failed(f"skin distances out of range: {msg.distance_m}")
    if not all(math.isfinite(f) for f in msg.forces_n):
        raise Failed("skin forces not finite")
    return sum(msg.valid)


def check_pose(msg):
    if msg.header.frame_id != "world":
        raise Failed(f"pose frame_id {msg.header.frame_id!r}, expected 'world'")
    q = msg.pose.orientation
    norm = math.sqrt(q.x**2 + q.y**2 + q.z**2 + q.w**2)
    if abs(norm - 1.0) > 1e-6:
        raise Failed(f"pose quaternion norm {norm}, expected 1")
    p = msg.pose.position
    if not all(math.isfinite(v) for v in (p.x, p.y, p.z)):
        raise Failed(f"pose position not finite: {p}")
    return (p.x, p.y, p.z)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hand", choices=["left", "right"], default="left")
    parser.add_argument("--timeout-s", type=float, default=30.0)
    parser.add_argument("--speed-m-per-s", type=float, default=0.05)
    parser.add_argument("--min-move-m", type=float, default=0.01)
    parser.add_argument("--cells", type=int, default=44, help="skin cells per hand")
    args = parser.parse_args()

    domain_id = int(os.environ.get("ROS_DOMAIN_ID", "0") or "0")
    deadline = time.monotonic() + args.timeout_s
    hand = args.hand
    dp = DomainParticipant(domain_id)
    wrench_reader = DataReader(
        dp, Topic(dp, f"rt/{hand}/wrench", WrenchStamped), qos=SENSOR_QOS
    )
    pose_reader = DataReader(
        dp, Topic(dp, f"rt/{hand}/ee_pose", PoseStamped), qos=SENSOR_QOS
    )
    skin_reader = DataReader(
        dp, Topic(dp, f"rt/{hand}/skin/raw", SkinFrame), qos=SENSOR_QOS
    )
    twist_writer = DataWriter(
        dp, Topic(dp, f"rt/{hand}/cmd_twist", TwistStamped), qos=COMMAND_QOS
    )

    try:
        wrench = check_wrench(wait_for(wrench_reader, f"rt/{hand}/wrench", deadline), hand)
        print(f"ros2_peer: rt/{hand}/wrench decoded (domain {domain_id}): "
              f"force {wrench[0]:.3f} {wrench[1]:.3f} {wrench[2]:.3f} N")
        valid = check_skin(
            wait_for(skin_reader, f"rt/{hand}/skin/raw", deadline), hand, args.cells
        )
        print(f"ros2_peer: rt/{hand}/skin/raw decoded: {args.cells} cells, {valid} valid")
        start = check_pose(wait_for(pose_reader, f"rt/{hand}/ee_pose", deadline))
        print(f"ros2_peer: rt/{hand}/ee_pose decoded: "
              f"{start[0]:.4f} {start[1]:.4f} {start[2]:.4f} m")

        # Sideways (+y for the left hand, -y for the right) is clear of the
        # objects ahead on the table in the demo scenes.
        direction = 1.0 if hand == "left" else -1.0
        moved = 0.0
        while time.monotonic() < deadline:
            now_ns = time.time_ns()
            twist_writer.write(TwistStamped(
                header=Header(
                    stamp=Time(sec=now_ns // 1_000_000_000, nanosec=now_ns % 1_000_000_000),
                    frame_id="world",
                ),
                twist=Twist(
                    linear=Vector3(x=0.0, y=direction * args.speed_m_per_s, z=0.0),
                    angular=Vector3(x=0.0, y=0.0, z=0.0),
                ),
            ))
            sample = newest(pose_reader)
            if sample is not None:
                p = check_pose(sample)
                moved = direction * (p[1] - start[1])
                if moved >= args.min_move_m:
                    break
            time.sleep(0.02)
        if moved < args.min_move_m:
            raise Failed(
                f"the hand moved {moved:.4f} m along the command, expected {args.min_move_m} m"
            )
        print(f"ros2_peer: TwistStamped on rt/{hand}/cmd_twist moved the hand {moved:.4f} m")
    except Failed as e:
        print(f"ros2_peer: FAILED: {e}", file=sys.stderr)
        return 1
    finally:
        # Leave the hand still.
        now_ns = time.time_ns()
        twist_writer.write(TwistStamped(
            header=Header(
                stamp=Time(sec=now_ns // 1_000_000_000, nanosec=now_ns % 1_000_000_000),
                frame_id="world",
            ),
            twist=Twist(linear=Vector3(x=0.0, y=0.0, z=0.0), angular=Vector3(x=0.0, y=0.0, z=0.0)),
        ))
    print("ros2_peer: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
