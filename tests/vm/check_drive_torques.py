#!/usr/bin/env python3
"""Checks that the torque armctl identify recorded is the one the drives put on the bus: every ARM_DRIVE_TORQUE in
an LCM log must be, joint by joint and in order, the Torque_Estimate of an ODrive Get_Torques frame (cmd 0x01C) of
that joint's node in a candump -L capture, times its gear ratio and direction. Both are decoded here on their own:
the LCM log by its file format with the generated Python types, the frames by the CAN Simple layout.

usage: check_drive_torques.py CANDUMP LCMLOG TYPES_DIR [--nodes 1,2,3] [--ratios 1,1,1] [--directions 1,1,1]
       [--channel ARM_DRIVE_TORQUE]
Prints a JSON summary; exit status 0 when every report matches a frame, 1 otherwise."""
import argparse
import collections
import json
import re
import struct
import sys

LINE = re.compile(r"^\((\d+)\.(\d{6})\) (\S+) ([0-9A-F]{3})#([0-9A-F]*)$")
GET_TORQUES = 0x01C
LOG_SYNC = 0xEDA1DA01


def lcm_log_events(path):
    """(channel, data) of each event of an LCM log file."""
    with open(path, "rb") as f:
        blob = f.read()
    at = 0
    while at + 28 <= len(blob):
        sync, _number, _utime, channel_len, data_len = struct.unpack_from(">IqqII", blob, at)
        if sync != LOG_SYNC:
            raise ValueError(f"{path}: no event sync word at byte {at}")
        at += 28
        channel = blob[at:at + channel_len].decode()
        at += channel_len
        yield channel, blob[at:at + data_len]
        at += data_len


def frame_torques(path, nodes):
    """Per node, the Torque_Estimate of its Get_Torques frames, in the order they came."""
    estimates = {n: [] for n in nodes}
    with open(path) as f:
        for line in f:
            m = LINE.match(line.strip())
            if not m:
                continue
            can_id = int(m.group(4), 16)
            node, cmd = can_id >> 5, can_id & 0x1F
            data = bytes.fromhex(m.group(5))
            if cmd != GET_TORQUES or node not in estimates or len(data) != 8:
                continue
            _target, estimate = struct.unpack("<ff", data)
            estimates[node].append(estimate)
    return estimates


def same(a, b):
    return abs(a - b) <= 1e-9 * max(1.0, abs(b))


Match = collections.namedtuple("Match", "matched skipped missing")  # missing: a report no frame matched, or None


def anchor(frames, reports, window=20):
    """(report index, frame index) to match the others from, or None. The run starts at rest, where the drives report
    the same value for long (hanging, 1e-16 N m of rounding, all the same to `same`), so its first reports alone
    would match wherever the arm rested as it does. The anchor is the first `window` reports that move (most of them
    differ from the one before) and follow one another in exactly one place among the frames. A lost report inside
    them, or a window found twice, moves it on to the next window. The places are looked up by exact value (the
    bridge's torque is the frame's times the ratio, as here), so a log that matches nowhere costs one pass."""
    n = min(window, len(reports))
    at = collections.defaultdict(list)
    for k, value in enumerate(frames):
        at[value].append(k)

    def follows(first, k):
        return k + n <= len(frames) and all(same(frames[k + i], reports[first + i]) for i in range(n))

    for first in range(len(reports) - n + 1):
        if sum(not same(reports[first + m], reports[first + m - 1]) for m in range(1, n)) <= n // 2:
            continue
        places = [k for k in at.get(reports[first], ()) if follows(first, k)]
        if len(places) == 1:
            return first, places[0]
    # Nothing moves, or no value is exact: the first reports, where they first follow one another.
    return next(((0, k) for k in range(len(frames) - n + 1) if follows(0, k)), None)


def match_in_order(frames, reports):
    """Each report among the frames in order, from the first frame on and then from the frame after the last match."""
    matched = skipped = 0
    k = 0
    for torque in reports:
        start = k
        while k < len(frames) and not same(frames[k], torque):
            k += 1
        if k == len(frames):
            return Match(matched, skipped, torque)
        skipped += k - start
        matched += 1
        k += 1
    return Match(matched, skipped, None)


def match_around_anchor(frames, reports):
    """The reports from the anchor on, forward from its frame; those before it, backward from there. None when the
    log cannot be placed among the frames at all."""
    placed = anchor(frames, reports)
    if placed is None:
        return None, None
    first, k = placed
    after = match_in_order(frames[k:], reports[first:])
    before = match_in_order(frames[:k][::-1], reports[:first][::-1])
    missing = after.missing if after.missing is not None else before.missing
    return placed, Match(after.matched + before.matched, after.skipped + before.skipped, missing)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("candump")
    p.add_argument("lcmlog")
    p.add_argument("types")
    p.add_argument("--nodes", default="1,2,3")
    p.add_argument("--ratios", default="1,1,1")
    p.add_argument("--directions", default="1,1,1")
    p.add_argument("--channel", default="ARM_DRIVE_TORQUE")
    a = p.parse_args()
    sys.path.insert(0, a.types)
    from arm import drive_torque_t  # noqa: E402  (the generated types of this build)

    nodes = [int(n) for n in a.nodes.split(",")]
    ratios = [float(r) for r in a.ratios.split(",")]
    directions = [int(d) for d in a.directions.split(",")]
    frames = frame_torques(a.candump, set(nodes))
    logged = [[] for _ in nodes]
    for channel, data in lcm_log_events(a.lcmlog):
        if channel == a.channel:
            r = drive_torque_t.decode(data)
            logged[r.joint].append(r.torque)
    problems = []
    summary = {"frames": {str(n): len(frames[n]) for n in nodes}, "reports": [len(r) for r in logged],
               "anchor": [], "matched": [], "frames_skipped": []}
    for j, node in enumerate(nodes):
        # The joint's torque from the motor's: torque times the gear ratio, in the joint's sense. Its float32 value
        # times the ratio in double, as the bridge computes it.
        joint_side = [e * ratios[j] * directions[j] for e in frames[node]]
        placed, match = match_around_anchor(joint_side, logged[j])
        summary["anchor"].append(placed)
        if placed is None:
            problems.append(f"joint {j + 1}: its reports follow one another nowhere among node {node}'s Get_Torques "
                            f"frames")
            match = Match(0, 0, None)
        elif match.missing is not None:
            problems.append(f"joint {j + 1}: the report {match.missing!r} is no Get_Torques frame of node {node} in "
                            f"its place (the log placed with its report {placed[0]} at frame {placed[1]})")
        matched, skipped = match.matched, match.skipped
        summary["matched"].append(matched)
        summary["frames_skipped"].append(skipped)
        if not logged[j]:
            problems.append(f"joint {j + 1}: no report in the log")
        # Reports the recorder missed between two it has: LCM over UDP may drop one; more means they were not the
        # same stream.
        elif skipped > 0.01 * len(logged[j]) + 2:
            problems.append(f"joint {j + 1}: {skipped} Get_Torques frames of node {node} between the logged reports "
                            f"have no report")
    summary["problems"] = problems
    print(json.dumps(summary, indent=2))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
