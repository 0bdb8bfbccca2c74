#!/usr/bin/env python3
"""check_drive_torques.py on a capture and a log written here: it passes what the drives sent, with reports lost in
the motion and at rest, a log that starts at rest after the arm rested just so for minutes (as while the excitation
was planned, in a slow VM), and one that starts hanging, where the torque is rounding (as vm.identify_chain's did);
it fails a wrong gear ratio, a report no frame carries, one stamped far from its frame, and more frames in a row
without a report than identify interpolates over.

usage: check_drive_torques_test.py TYPES_DIR"""
import json
import math
import os
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CHECK = os.path.join(HERE, "check_drive_torques.py")
NODES = (1, 2, 3)
RATIO = 9.0


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def frames_of(values):
    """Motor-side Torque_Estimate per tick, each as the float32 the frame carries."""
    return [f32(v / RATIO) for v in values]


def stamp_us(t):
    """When the frames of report t came: 10 ms apart."""
    return 1_000_000_000 + 10_000 * t


def write_candump(path, per_tick):
    """per_tick[t][j]: node j+1's motor-side estimate at report t."""
    with open(path, "w") as f:
        for t, estimates in enumerate(per_tick):
            for j, e in enumerate(estimates):
                can_id = (NODES[j] << 5) | 0x01C
                data = struct.pack("<ff", 0.0, e).hex().upper()
                f.write(f"({stamp_us(t) // 1_000_000}.{stamp_us(t) % 1_000_000:06d}) vcan0 {can_id:03X}#{data}\n")


def write_lcm_log(path, reports, drive_torque_t):
    """reports: (utime, joint, joint-side torque) in order, as ARM_DRIVE_TORQUE events."""
    with open(path, "wb") as f:
        for n, (utime, joint, torque) in enumerate(reports):
            m = drive_torque_t()
            m.utime = utime
            m.state_seq = n
            m.joint = joint
            m.torque = torque
            m.torque_target = torque
            m.auth.mac = bytes(32)  # unsigned, as lcm-gen's Python leaves a str there
            data = m.encode()
            channel = b"ARM_DRIVE_TORQUE"
            f.write(struct.pack(">IqqII", 0xEDA1DA01, n, n, len(channel), len(data)) + channel + data)


def run_check(folder, per_tick, logged_ticks, drive_torque_t, ratio=RATIO, alter=None, late_us=None):
    """late_us(t): how long after its frames the bridge stamped report t (60 us unless given)."""
    candump = os.path.join(folder, "torques.candump")
    lcmlog = os.path.join(folder, "identify.lcmlog")
    write_candump(candump, per_tick)
    reports = []
    for t in logged_ticks:
        for j in range(3):
            torque = per_tick[t][j] * RATIO
            utime = stamp_us(t) + (late_us(t) if late_us else 60)
            reports.append((utime, j, alter(t, j, torque) if alter else torque))
    write_lcm_log(lcmlog, reports, drive_torque_t)
    ratios = ",".join(str(ratio) for _ in NODES)
    r = subprocess.run([sys.executable, CHECK, candump, lcmlog, sys.argv[1], "--ratios", ratios],
                       capture_output=True, text=True)
    return r.returncode, json.loads(r.stdout)


def main():
    sys.path.insert(0, sys.argv[1])
    from arm import drive_torque_t  # noqa: E402  (the generated types of this build)

    # A long rest at the start pose (gravity held: the same value each report), the log's own rest at that same pose
    # and value, then the excitation.
    rest = [frames_of((1.25, 0.5, 0.02))] * 12000
    moving = [frames_of((1.25 + 0.3 * math.sin(0.05 * t), 0.5 + 0.2 * math.cos(0.07 * t),
                         0.02 + 0.01 * math.sin(0.11 * t))) for t in range(2000)]
    per_tick = rest + moving + rest[:100]
    logged = list(range(12000 - 30, len(per_tick)))
    # Hanging before it was armed, the drives sent 0; armed and hanging, 1e-16 N m of rounding, which `same` cannot
    # tell from 0.
    hanging = [frames_of((2e-16 * (1 + 1e-6 * t), 9e-18, -5e-19)) for t in range(30)]
    per_tick_hanging = [frames_of((0.0, 0.0, 0.0))] * 12000 + hanging + moving
    logged_hanging = list(range(12000, len(per_tick_hanging)))
    # A stall of emulation: the drive sends one value twice, every tenth report of the motion.
    per_tick_repeats = rest + [moving[t - t % 10 // 9] for t in range(len(moving))]
    logged_repeats = list(range(12000 - 30, len(per_tick_repeats)))
    no_frame = "is no Get_Torques frame of node 2"

    # (what, frames per tick, the ticks logged, run_check's options, the frames skipped when it must pass, or the
    # words of its problem when it must fail)
    cases = [
        ("a log that starts at rest after a long rest just so", per_tick, logged, {}, 0),
        ("one report lost", per_tick, [t for t in logged if t != 12500], {}, 1),
        ("a log that starts hanging, with the motion's first report lost", per_tick_hanging,
         [t for t in logged_hanging if t != 12030], {}, 1),
        ("a report lost five into the motion", per_tick_hanging, [t for t in logged_hanging if t != 12035], {}, 1),
        ("three lost in a row while hanging", per_tick_hanging,
         [t for t in logged_hanging if not 12005 <= t < 12008], {}, 3),
        ("three lost in a row at rest after the motion", per_tick,
         [t for t in logged if not 14010 <= t < 14013], {}, 3),
        ("three lost in a row in a log that never moves", rest,
         [t for t in range(5000, 6000) if not 5500 <= t < 5503], {}, 3),
        ("a value the drive sent twice, every tenth report", per_tick_repeats, logged_repeats, {}, 0),
        ("a log that never moves", rest, list(range(5000, 6000)), {}, 0),
        ("a wrong gear ratio", per_tick, logged, {"ratio": 8.0}, "is no Get_Torques frame of node 1 stamped within"),
        ("a report no frame carries", per_tick, logged, {"alter": lambda t, j, v: v + 0.001 if t == 12600 and j == 1
                                                         else v}, no_frame),
        ("a recorder that lost 20 in a row", per_tick, [t for t in logged if not 12400 <= t < 12420], {}, 20),
        ("100 frames missing between two reports", per_tick, [t for t in logged if not 12400 <= t < 12500], {},
         "100 Get_Torques frames of node 1 in a row have no report"),
        ("a report stamped 30 ms after its frame", per_tick, logged,
         {"late_us": lambda t: 30_000 if t == 12700 else 60}, "is no Get_Torques frame of node 1 stamped within 20 ms"),
    ]
    failures = []
    with tempfile.TemporaryDirectory() as folder:
        for what, frames, ticks, options, expected in cases:
            status, summary = run_check(folder, frames, ticks, drive_torque_t, **options)
            if isinstance(expected, int):
                ok = (status == 0 and summary["frames_skipped"] == [expected] * 3
                      and summary["matched"] == [len(ticks)] * 3)
            else:
                ok = status != 0 and any(expected in p for p in summary["problems"])
            if not ok:
                failures.append(f"{what}: {summary}")
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print(f"PASS: check_drive_torques.py, {len(cases)} cases: it passes the drives' reports and fails what they "
              f"did not send")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
