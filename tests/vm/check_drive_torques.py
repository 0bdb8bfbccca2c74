#!/usr/bin/env python3
"""Checks that the torque armctl identify recorded is the one the drives put on the bus: every ARM_DRIVE_TORQUE in
an LCM log must be, joint by joint and in order, the Torque_Estimate of an ODrive Get_Torques frame (cmd 0x01C) of
that joint's node in a candump -L capture, times its gear ratio and direction, stamped within --max-offset-ms of the
frame (the bridge stamps a report with the kernel's receive time, as candump does). Both are decoded here on their
own: the LCM log by its file format with the generated Python types, the frames by the CAN Simple layout. Frames the
log has no report of are reports the recorder lost (a stall of the guest, a datagram LCM dropped): at most --max-lost
in a row, as identify interpolates over a silence only so long.

usage: check_drive_torques.py CANDUMP LCMLOG TYPES_DIR [--nodes 1,2,3] [--ratios 1,1,1] [--directions 1,1,1]
       [--channel ARM_DRIVE_TORQUE] [--max-offset-ms 20] [--max-lost 25]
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
    """Per node, the Torque_Estimate of its Get_Torques frames and their stamps [us], in the order they came."""
    estimates = {n: [] for n in nodes}
    stamps = {n: [] for n in nodes}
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
            stamps[node].append(int(m.group(1)) * 1_000_000 + int(m.group(2)))
    return estimates, stamps


def same(a, b):
    return abs(a - b) <= 1e-9 * max(1.0, abs(b))


# at: the frame each report matched, in the reports' order; missing: a report no frame matched, or None.
Match = collections.namedtuple("Match", "at missing")


def anchor(frames, reports, near_first, window=20):
    """(report index, frame index) to match the others from, or None. The run starts at rest, where the drives report
    the same value for long (hanging, 1e-16 N m of rounding, all the same to `same`), so its first reports alone
    would match wherever the arm rested as it does. The anchor is the first `window` reports that move (most of them
    differ from the one before) and follow one another in exactly one place among the frames. A lost report inside
    them, or a window found twice, moves it on to the next window. The places are looked up by exact value (the
    bridge's torque is the frame's times the ratio, as here), so a log that matches nowhere costs one pass. A log
    that never moves is placed by its first report, at the first frame near_first(k) takes (stamped near it)."""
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
    return next(((0, k) for k in range(len(frames) - n + 1) if near_first(k) and follows(0, k)), None)


def match_in_order(frames, reports):
    """Each report among the frames in order, from the first frame on and then from the frame after the last match."""
    at = []
    k = 0
    for torque in reports:
        while k < len(frames) and not same(frames[k], torque):
            k += 1
        if k == len(frames):
            return Match(at, torque)
        at.append(k)
        k += 1
    return Match(at, None)


def match_around_anchor(frames, reports, near_first):
    """The reports from the anchor on, forward from its frame; those before it, backward from there. None when the
    log cannot be placed among the frames at all."""
    placed = anchor(frames, reports, near_first)
    if placed is None:
        return None, None
    first, k = placed
    after = match_in_order(frames[k:], reports[first:])
    before = match_in_order(frames[:k][::-1], reports[:first][::-1])
    at = [k - 1 - i for i in reversed(before.at)] + [k + i for i in after.at]
    return placed, Match(at, after.missing if after.missing is not None else before.missing)


def lost_runs(at):
    """(frames between the matched ones in all, the most in a row)."""
    runs = [b - a - 1 for a, b in zip(at, at[1:])]
    return sum(runs), max(runs, default=0)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("candump")
    p.add_argument("lcmlog")
    p.add_argument("types")
    p.add_argument("--nodes", default="1,2,3")
    p.add_argument("--ratios", default="1,1,1")
    p.add_argument("--directions", default="1,1,1")
    p.add_argument("--channel", default="ARM_DRIVE_TORQUE")
    p.add_argument("--max-offset-ms", type=float, default=20.0)
    p.add_argument("--max-lost", type=int, default=25)
    a = p.parse_args()
    sys.path.insert(0, a.types)
    from arm import drive_torque_t  # noqa: E402  (the generated types of this build)

    nodes = [int(n) for n in a.nodes.split(",")]
    ratios = [float(r) for r in a.ratios.split(",")]
    directions = [int(d) for d in a.directions.split(",")]
    frames, stamps = frame_torques(a.candump, set(nodes))
    logged = [[] for _ in nodes]
    logged_utimes = [[] for _ in nodes]
    for channel, data in lcm_log_events(a.lcmlog):
        if channel == a.channel:
            r = drive_torque_t.decode(data)
            logged[r.joint].append(r.torque)
            logged_utimes[r.joint].append(r.utime)
    problems = []
    summary = {"frames": {str(n): len(frames[n]) for n in nodes}, "reports": [len(r) for r in logged],
               "anchor": [], "matched": [], "frames_skipped": [], "most_lost_in_a_row": [], "offset_us": []}
    for j, node in enumerate(nodes):
        # The joint's torque from the motor's: torque times the gear ratio, in the joint's sense. Its float32 value
        # times the ratio in double, as the bridge computes it.
        joint_side = [e * ratios[j] * directions[j] for e in frames[node]]
        if not logged[j]:
            problems.append(f"joint {j + 1}: no report in the log")
            for key in ("anchor", "matched", "frames_skipped", "most_lost_in_a_row", "offset_us"):
                summary[key].append(None)
            continue
        max_offset_us = a.max_offset_ms * 1000

        def near_first(k):
            return abs(logged_utimes[j][0] - stamps[node][k]) <= max_offset_us

        placed, match = match_around_anchor(joint_side, logged[j], near_first)
        summary["anchor"].append(placed)
        if placed is None:
            problems.append(f"joint {j + 1}: its reports follow one another nowhere among node {node}'s Get_Torques "
                            f"frames")
            match = Match([], None)
        elif match.missing is not None:
            problems.append(f"joint {j + 1}: the report {match.missing!r} is no Get_Torques frame of node {node} in "
                            f"its place (the log placed with its report {placed[0]} at frame {placed[1]})")
        skipped, most_in_a_row = lost_runs(match.at)
        summary["matched"].append(len(match.at))
        summary["frames_skipped"].append(skipped)
        summary["most_lost_in_a_row"].append(most_in_a_row)
        # Every report matched (none missing): the i-th matched frame is the i-th report's.
        offsets = [] if match.missing is not None else [logged_utimes[j][i] - stamps[node][k]
                                                        for i, k in enumerate(match.at)]
        summary["offset_us"].append([min(offsets), max(offsets)] if offsets else None)
        # A report is its frame by value and by time: the same value at another time is another frame.
        far = [o for o in offsets if abs(o) > max_offset_us]
        if far:
            problems.append(f"joint {j + 1}: {len(far)} reports are stamped more than {a.max_offset_ms:g} ms from the "
                            f"frame they match (up to {max(far, key=abs) / 1000:.1f} ms)")
        if most_in_a_row > a.max_lost:
            problems.append(f"joint {j + 1}: {most_in_a_row} Get_Torques frames of node {node} in a row have no report "
                            f"(at most {a.max_lost})")
    summary["problems"] = problems
    print(json.dumps(summary, indent=2))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
