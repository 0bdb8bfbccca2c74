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


# at: the frame each report matched, in the reports' order; missing: (index, torque) of a report no frame matched.
Match = collections.namedtuple("Match", "at missing")


def match_reports(frames, stamps, reports, utimes, max_offset_us):
    """Each report is the frame after the last one matched that has its value and is stamped nearest its own stamp,
    within max_offset_us. At rest the drives send the same value for long (hanging, 1e-16 N m of rounding, all the
    same to `same`), so the value alone does not tell those frames apart; the time does."""
    at = []
    k = 0
    for i, (torque, utime) in enumerate(zip(reports, utimes)):
        while k < len(frames) and stamps[k] < utime - max_offset_us:
            k += 1
        best = None
        m = k
        while m < len(frames) and stamps[m] <= utime + max_offset_us:
            if same(frames[m], torque) and (best is None or abs(stamps[m] - utime) < abs(stamps[best] - utime)):
                best = m
            m += 1
        if best is None:
            return Match(at, (i, torque))
        at.append(best)
        k = best + 1
    return Match(at, None)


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
    problems = []
    for channel, data in lcm_log_events(a.lcmlog):
        if channel == a.channel:
            r = drive_torque_t.decode(data)
            if not 0 <= r.joint < len(nodes):
                problems.append(f"a report for joint index {r.joint}, beyond the {len(nodes)} nodes given")
                continue
            logged[r.joint].append(r.torque)
            logged_utimes[r.joint].append(r.utime)
    summary = {"frames": {str(n): len(frames[n]) for n in nodes}, "reports": [len(r) for r in logged],
               "matched": [], "frames_skipped": [], "most_lost_in_a_row": [], "offset_us": []}
    for j, node in enumerate(nodes):
        # The joint's torque from the motor's: torque times the gear ratio, in the joint's sense. Its float32 value
        # times the ratio in double, as the bridge computes it.
        joint_side = [e * ratios[j] * directions[j] for e in frames[node]]
        if not logged[j]:
            problems.append(f"joint {j + 1}: no report in the log")
            for key in ("matched", "frames_skipped", "most_lost_in_a_row", "offset_us"):
                summary[key].append(None)
            continue
        match = match_reports(joint_side, stamps[node], logged[j], logged_utimes[j], a.max_offset_ms * 1000)
        if match.missing is not None:
            i, torque = match.missing
            problems.append(f"joint {j + 1}: its report {i} ({torque!r} N m) is no Get_Torques frame of node {node} "
                            f"stamped within {a.max_offset_ms:g} ms of it, after the frame of the report before")
        skipped, most_in_a_row = lost_runs(match.at)
        summary["matched"].append(len(match.at))
        summary["frames_skipped"].append(skipped)
        summary["most_lost_in_a_row"].append(most_in_a_row)
        offsets = [logged_utimes[j][i] - stamps[node][k] for i, k in enumerate(match.at)]
        summary["offset_us"].append([min(offsets), max(offsets)] if offsets else None)
        if most_in_a_row > a.max_lost:
            problems.append(f"joint {j + 1}: {most_in_a_row} Get_Torques frames of node {node} in a row have no report "
                            f"(at most {a.max_lost})")
    summary["problems"] = problems
    print(json.dumps(summary, indent=2))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
