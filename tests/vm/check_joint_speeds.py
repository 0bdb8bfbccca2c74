#!/usr/bin/env python3
"""The joints' speeds in a recorded run (armctl log2csv of its ARM_STATE), as the issue measures them: each joint's
angle differentiated over windows of 10 ms of the states' own time stamps. Prints the fastest of each joint; fails
(exit 1) when one passes FACTOR x LIMIT, or, with --rest-last-s, when the arm moved faster than --rest-rad-s over
the run's last seconds (it did not come to rest).

  check_joint_speeds.py RUN.csv --limit 4 --factor 1.5 [--rest-last-s 0.5 --rest-rad-s 0.1]
"""
import argparse
import csv
import sys


def speeds(rows, window_us):
    """(t_s, [w1, w2, w3]) over each window of the recorded states."""
    out = []
    j = 0
    for i, row in enumerate(rows):
        j = max(j, i + 1)
        while j < len(rows) and rows[j][0] - row[0] < window_us:
            j += 1
        if j >= len(rows):
            break
        dt = (rows[j][0] - row[0]) * 1e-6
        out.append((row[0] * 1e-6, [(rows[j][1][k] - row[1][k]) / dt for k in range(3)]))
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("csv")
    parser.add_argument("--limit", type=float, required=True, help="arm.joint_velocity_limit_rad_s")
    parser.add_argument("--factor", type=float, default=1.5)
    parser.add_argument("--window-ms", type=float, default=10.0)
    parser.add_argument("--rest-last-s", type=float, default=0.0)
    parser.add_argument("--rest-rad-s", type=float, default=0.1)
    args = parser.parse_args()
    rows = []
    with open(args.csv, newline="") as f:
        for r in csv.DictReader(f):
            rows.append((int(r["utime"]), [float(r["q1"]), float(r["q2"]), float(r["q3"])]))
    rows.sort(key=lambda r: r[0])
    if len(rows) < 100:
        print(f"FAIL: only {len(rows)} states recorded")
        return 1
    w = speeds(rows, args.window_ms * 1000.0)
    fastest = [max(abs(s[1][k]) for s in w) for k in range(3)]
    span = (rows[-1][0] - rows[0][0]) * 1e-6
    print(f"{len(rows)} states over {span:.1f} s; fastest over {args.window_ms:g} ms windows: "
          + ", ".join(f"joint {k + 1} {fastest[k]:.3f} rad/s" for k in range(3))
          + f" (limit {args.limit:g}, bound {args.factor * args.limit:g})")
    status = 0
    for k in range(3):
        if fastest[k] > args.factor * args.limit:
            print(f"FAIL: joint {k + 1} reached {fastest[k]:.3f} rad/s, beyond {args.factor:g} x {args.limit:g}")
            status = 1
    if args.rest_last_s > 0:
        end = rows[-1][0] * 1e-6
        last = [s for s in w if s[0] >= end - args.rest_last_s - args.window_ms * 1e-3]
        moving = max(max(abs(x) for x in s[1]) for s in last) if last else float("inf")
        print(f"over the last {args.rest_last_s:g} s the fastest joint moved at {moving:.4f} rad/s")
        if moving > args.rest_rad_s:
            print(f"FAIL: not at rest at the end (above {args.rest_rad_s:g} rad/s)")
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
