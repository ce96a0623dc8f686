#!/usr/bin/env python3
"""Decode every message of an MCAP recording with two independent readers.

Usage: tools/verify_mcap.py [--mission] FILE.mcap [FILE.mcap ...]

With --mission, each file must also be a mission's recording: the
`handsight.mission_config` metadata record (with the mission file's text and
the perception configuration), every robot-boundary topic, and exactly one
/mission/outcome message.

The readers are the PyPI packages `mcap` with `mcap-ros2-support` (what
Foxglove uses) and `rosbags` (which refuses any profile but `ros2`, as
rosbag2 does). This script installs nothing: `.ci/run` pip-installs them.
Exits non-zero, naming the file, topic and message, on the first error of
either reader, or when the two disagree on any topic's messages (compared
field by field, through a digest of each decoded message).
"""

import dataclasses
import hashlib
import sys
from collections import defaultdict
from pathlib import Path


def plain(value):
    """A decoded message as nested lists of numbers and strings, the same
    for both readers (one gives Python objects and bytes, the other
    dataclasses and numpy arrays). Floats as repr, so NaN equals NaN."""
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, int):
        return int(value)
    if isinstance(value, (bytes, bytearray, memoryview)):
        return list(bytes(value))
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        return plain(value.tolist())
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if dataclasses.is_dataclass(value):
        names = [f.name for f in dataclasses.fields(value) if not f.name.startswith("__")]
    elif hasattr(value, "__slots__"):
        names = list(value.__slots__)
    else:
        names = sorted(k for k in vars(value) if not k.startswith("_"))
    # ROS constants are UPPER_CASE and fields lower_case: one reader lists
    # constants with the fields, the other does not.
    return {name: plain(getattr(value, name)) for name in names if not name.isupper()}


def digest(value) -> str:
    return hashlib.sha256(repr(plain(value)).encode()).hexdigest()


def decode_with_mcap(path: Path) -> dict:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    counts: dict = defaultdict(list)
    with path.open("rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        if header.profile != "ros2":
            raise SystemExit(f"{path}: profile is {header.profile!r}, not 'ros2'")
        summary = reader.get_summary()
        if summary is None or summary.statistics is None:
            raise SystemExit(f"{path}: no summary statistics (rosbag2 requires them)")
        for channel in summary.channels.values():
            if channel.message_encoding != "cdr":
                raise SystemExit(f"{path}: {channel.topic} is encoded {channel.message_encoding!r}")
            if "offered_qos_profiles" not in channel.metadata:
                raise SystemExit(f"{path}: {channel.topic} has no offered_qos_profiles")
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            if schema is None or schema.encoding != "ros2msg":
                raise SystemExit(f"{path}: {channel.topic} has no ros2msg schema")
            if decoded is None:
                raise SystemExit(f"{path}: {channel.topic} message {message.sequence} decoded to nothing")
            counts[channel.topic].append(digest(decoded))
        total = sum(len(v) for v in counts.values())
        if total != summary.statistics.message_count:
            raise SystemExit(
                f"{path}: decoded {total} messages, statistics say {summary.statistics.message_count}"
            )
    return counts


MISSION_TOPICS = [
    "/tf",
    *(f"/{hand}/{leaf}" for hand in ("left", "right") for leaf in (
        "ee_pose", "velocity", "wrench", "skin/raw", "skin/cell_poses", "cmd_twist",
        "skin/cloud", "virtual_wrench/force", "virtual_wrench/proximity")),
    "/mission/outcome",
]


def check_mission(path: Path, by_topic: dict) -> None:
    """A mission recording's metadata and topics."""
    from mcap.reader import make_reader

    with path.open("rb") as stream:
        reader = make_reader(stream)
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
    config = metadata.get("handsight.mission_config")
    if config is None:
        raise SystemExit(f"{path}: no handsight.mission_config metadata record")
    for key in ("mission", "mission_toml", "perception_toml", "class_names"):
        if not config.get(key):
            raise SystemExit(f"{path}: handsight.mission_config has no {key!r}")
    for topic in MISSION_TOPICS:
        if not by_topic.get(topic):
            raise SystemExit(f"{path}: no message on {topic}")
    if len(by_topic["/mission/outcome"]) != 1:
        raise SystemExit(f"{path}: {len(by_topic['/mission/outcome'])} /mission/outcome messages, expected 1")


def decode_with_rosbags(path: Path) -> dict:
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    counts: dict = defaultdict(list)
    typestore = get_typestore(Stores.ROS2_HUMBLE)
    with AnyReader([path], default_typestore=typestore) as reader:
        for connection, _timestamp, rawdata in reader.messages():
            try:
                decoded = reader.deserialize(rawdata, connection.msgtype)
            except Exception as error:  # name the message, then fail
                raise SystemExit(
                    f"{path}: rosbags could not decode {connection.topic} ({connection.msgtype}): {error}"
                ) from error
            counts[connection.topic].append(digest(decoded))
    return counts


def main(argv: list[str]) -> int:
    mission = "--mission" in argv[1:]
    names = [a for a in argv[1:] if a != "--mission"]
    if not names:
        print(__doc__, file=sys.stderr)
        return 2
    for name in names:
        path = Path(name)
        by_mcap = decode_with_mcap(path)
        by_rosbags = decode_with_rosbags(path)
        for topic in sorted(set(by_mcap) | set(by_rosbags)):
            a, b = by_mcap.get(topic, []), by_rosbags.get(topic, [])
            if len(a) != len(b):
                print(f"{path}: {topic}: mcap read {len(a)} messages, rosbags {len(b)}", file=sys.stderr)
                return 1
            # Both readers order by log time; messages sharing a log time may
            # come in either order, so compare the multisets.
            if sorted(a) != sorted(b):
                print(f"{path}: {topic}: the readers decoded different values", file=sys.stderr)
                return 1
        if mission:
            check_mission(path, by_mcap)
        total = sum(len(v) for v in by_mcap.values())
        print(
            f"{path}: {total} messages on {len(by_mcap)} topics decoded by mcap-ros2-support"
            " and rosbags, field for field the same"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
