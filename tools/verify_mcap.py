#!/usr/bin/env python3
"""Decode every message of an MCAP recording with two independent readers.

Usage: tools/verify_mcap.py FILE.mcap [FILE.mcap ...]

The readers are the PyPI packages `mcap` with `mcap-ros2-support` (what
Foxglove uses) and `rosbags` (which refuses any profile but `ros2`, as
rosbag2 does). This script installs nothing: `.ci/run` pip-installs them.
Exits non-zero, naming the file, topic and message, on the first error of
either reader, or when the two disagree on the message count per topic.
"""

import sys
from collections import Counter
from pathlib import Path


def decode_with_mcap(path: Path) -> Counter:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    counts: Counter = Counter()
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
            counts[channel.topic] += 1
        total = sum(counts.values())
        if total != summary.statistics.message_count:
            raise SystemExit(
                f"{path}: decoded {total} messages, statistics say {summary.statistics.message_count}"
            )
    return counts


def decode_with_rosbags(path: Path) -> Counter:
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    counts: Counter = Counter()
    typestore = get_typestore(Stores.ROS2_HUMBLE)
    with AnyReader([path], default_typestore=typestore) as reader:
        for connection, _timestamp, rawdata in reader.messages():
            try:
                reader.deserialize(rawdata, connection.msgtype)
            except Exception as error:  # name the message, then fail
                raise SystemExit(
                    f"{path}: rosbags could not decode {connection.topic} ({connection.msgtype}): {error}"
                ) from error
            counts[connection.topic] += 1
    return counts


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    for name in argv[1:]:
        path = Path(name)
        by_mcap = decode_with_mcap(path)
        by_rosbags = decode_with_rosbags(path)
        if by_mcap != by_rosbags:
            print(f"{path}: readers disagree: mcap {dict(by_mcap)} rosbags {dict(by_rosbags)}", file=sys.stderr)
            return 1
        print(
            f"{path}: {sum(by_mcap.values())} messages on {len(by_mcap)} topics decoded by mcap-ros2-support and rosbags"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
