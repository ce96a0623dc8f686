#!/usr/bin/env python3
"""How well can the simulated data set's classes be told apart at all?

Usage: tools/separability.py [--jobs N] [--features CACHE.npz] DATA_DIR

An independent yardstick for the learned classifier (issue 7): hand-made
features of every labelled segment of a `handsight dataset generate`
recording, fitted with an extra-trees forest (scikit-learn) on the training
split and scored on the test split, by segment kind and per recording. The
features see what the network sees (skin, wrist wrench, hand poses) but over
the whole segment rather than a 1 s window:

- per cell: the share of frames in contact (force > 0.1 N or proximity >
  0.6), the mean and peak force, the nearest proximity distance;
- per hand: frame count, contact-cell count (mean, max), total skin force
  (mean, max, std), cells with a distance reading, mean distance, wrist force
  (mean, max, std), wrist torque (mean, max), mean vertical wrist force,
  the hand's displacement, its spread and its start position;
- the distance between the hands at the end (the squeeze's width) and the
  segment kind.

It is a diagnostic, not part of handsight: its figures are an estimate of
what the simulated touch carries (a better model could do better), written
into the model card. Needs numpy, scikit-learn, mcap, mcap-ros2-support
(pip install); reading 1,525 recordings takes about 12 min on 2 cores, so
--features caches the features.
"""

import argparse
import glob
import json
import os
import sys
from collections import Counter
from multiprocessing import Pool

import numpy as np

KINDS = ["push", "repush", "squeeze", "negative"]
HANDS = ("left", "right")
CELLS = 44
GLOBALS = 24


def class_names():
    """Object class names in classifier order (configs/objects.toml, then the negative)."""
    import tomllib

    path = os.path.join(os.path.dirname(__file__), "..", "configs", "objects.toml")
    with open(path, "rb") as f:
        return [o["name"] for o in tomllib.load(f)["object"]] + ["negative"]


def stamp_ns(header):
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


def read_recording(path):
    """Labels and per-hand time series (skin, pose, wrench) of one file."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        labels = None
        for m in reader.iter_metadata():
            if m.name == "handsight.dataset_labels":
                labels = json.loads(m.metadata["labels"])
        data = {h: {"skin": [], "pose": [], "wrench": []} for h in HANDS}
        for _, channel, _, msg in reader.iter_decoded_messages():
            parts = channel.topic.split("/")
            if len(parts) < 3 or parts[1] not in HANDS:
                continue
            hand = data[parts[1]]
            if channel.topic.endswith("skin/raw"):
                force = np.linalg.norm(np.array(msg.forces_n).reshape(-1, 3), axis=1)
                hand["skin"].append((stamp_ns(msg.header), force,
                                     np.array(msg.proximity_raw), np.array(msg.distance_m, dtype=float)))
            elif channel.topic.endswith("ee_pose"):
                p, q = msg.pose.position, msg.pose.orientation
                hand["pose"].append((stamp_ns(msg.header), np.array([p.x, p.y, p.z, q.x, q.y, q.z, q.w])))
            elif channel.topic.endswith("/wrench"):
                f, t = msg.wrench.force, msg.wrench.torque
                hand["wrench"].append((stamp_ns(msg.header), np.array([f.x, f.y, f.z, t.x, t.y, t.z])))
    if labels is None:
        raise ValueError(f"{path}: no handsight.dataset_labels metadata (not a data-set recording?)")
    return labels, data


def hand_features(hand, start, end):
    inside = lambda series: [x for x in series if start <= x[0] <= end]
    skin = inside(hand["skin"])
    pose = np.array([x[1] for x in inside(hand["pose"])])
    wrench = np.array([x[1] for x in inside(hand["wrench"])])
    if len(skin) < 5 or len(pose) == 0 or len(wrench) == 0:
        return None
    force = np.array([x[1] for x in skin])
    proximity = np.array([x[2] for x in skin])
    distance = np.array([x[3] for x in skin])
    contact = (force > 0.1) | (proximity > 0.6)
    in_range = np.isfinite(distance)
    distance = np.where(in_range, distance, 0.03)
    per_cell = np.concatenate([contact.mean(0), force.mean(0), force.max(0), distance.min(0)])
    total = force.sum(1)
    wrist = np.linalg.norm(wrench[:, :3], axis=1)
    torque = np.abs(wrench[:, 3:])
    moved = pose[-1, :3] - pose[0, :3]
    g = [len(skin), contact.sum(1).mean(), contact.sum(1).max(), total.mean(), total.max(), total.std(),
         in_range.sum(1).mean(), distance.mean(), wrist.mean(), wrist.max(), wrist.std(),
         torque.mean(), torque.max(), wrench[:, 2].mean(), *moved, np.linalg.norm(moved),
         *pose[:, :3].std(0), *pose[0, :3]]
    return np.concatenate([per_cell, np.array(g)])


def segment_rows(path):
    labels, data = read_recording(path)
    rows = []
    for s in labels["segments"]:
        parts = []
        for h in HANDS:
            f = hand_features(data[h], s["start_ns"], s["end_ns"]) if h in s["hands"] else None
            parts.append(f if f is not None else np.zeros(4 * CELLS + GLOBALS))
        gap = 0.0
        if len(s["hands"]) == 2:
            ends = [[x[1] for x in data[h]["pose"] if s["start_ns"] <= x[0] <= s["end_ns"]] for h in HANDS]
            if ends[0] and ends[1]:
                gap = float(np.linalg.norm(ends[0][-1][:3] - ends[1][-1][:3]))
        kind = KINDS.index(s["kind"])
        rows.append((labels["seed"], labels["split"], kind, s["object_class"], s["weight_class"],
                     np.concatenate(parts + [np.array([gap, kind])])))
    return rows


def load_features(data_dir, jobs, cache):
    if cache and os.path.exists(cache):
        z = np.load(cache)
        return z["seed"], z["split"], z["kind"], z["obj"], z["weight"], z["x"]
    files = sorted(glob.glob(os.path.join(data_dir, "seed_*.mcap")))
    if not files:
        sys.exit(f"{data_dir}: no seed_*.mcap recordings (make them with handsight dataset generate)")
    rows = []
    with Pool(jobs) as pool:
        for i, r in enumerate(pool.imap(segment_rows, files, chunksize=4)):
            rows += r
            if i % 100 == 0:
                print(f"read {i + 1} / {len(files)} recordings, {len(rows)} segments", file=sys.stderr)
    cols = list(zip(*rows))
    out = [np.array(c) for c in cols[:5]] + [np.nan_to_num(np.stack(cols[5]).astype(float))]
    if cache:
        np.savez(cache, seed=out[0], split=out[1], kind=out[2], obj=out[3], weight=out[4], x=out[5])
    return tuple(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("data_dir")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--features", help="cache file for the features (.npz)")
    args = ap.parse_args()
    from sklearn.ensemble import ExtraTreesClassifier

    seed, split, kind, obj, weight, x = load_features(args.data_dir, args.jobs, args.features)
    train, test = split == "train", split == "test"
    print(f"{len(x)} segments: {train.sum()} training, {test.sum()} test")
    predictions = {}
    for name, y in (("object", obj), ("weight", weight)):
        forest = ExtraTreesClassifier(500, n_jobs=args.jobs, random_state=0).fit(x[train], y[train])
        p = forest.predict(x[test])
        predictions[name] = p
        by_kind = "  ".join(
            f"{k} {100 * (p[kind[test] == i] == y[test][kind[test] == i]).mean():.1f} %"
            for i, k in enumerate(KINDS) if (kind[test] == i).any())
        print(f"{name} per segment: {100 * (p == y[test]).mean():.1f} %  ({by_kind})")
        # Per recording: every segment's log-probabilities summed (product of
        # the forest's distributions), and the pushes alone.
        logp = np.log(forest.predict_proba(x[test]) + 1e-3)
        for label, use in (("all segments", np.ones(test.sum(), bool)), ("pushes only", kind[test] < 2)):
            right = [forest.classes_[logp[(seed[test] == s) & use].sum(0).argmax()] == y[test][seed[test] == s][0]
                     for s in sorted(set(seed[test])) if ((seed[test] == s) & use).any()]
            print(f"{name} per recording, {label}: {100 * np.mean(right):.1f} % of {len(right)}")
        if name == "object":
            names = class_names()
            print("object: the most confused pairs (true -> predicted: count):",
                  ", ".join(f"{names[a]} -> {names[b]}: {n}" for (a, b), n in
                            Counter((a, b) for a, b in zip(y[test], p) if a != b).most_common(12)))
    joint = (predictions["object"] == obj[test]) & (predictions["weight"] == weight[test])
    print(f"joint per segment: {100 * joint.mean():.1f} %")


if __name__ == "__main__":
    main()
