#!/usr/bin/env python3
"""Checks a candump -L log of a CAN bus carrying MIT-mode motor frames (CubeMars AK / Mini Cheetah protocol),
decoding them on its own from the protocol facts (independently of the C++ codec), and estimates the bus load.

usage: check_mit_candump.py LOG [--motors 1,2,3] [--master-id 0] [--reply-on-motor-id] [--ranges P,V,T,KP,KD]
           [--bitrate 1000000] [--torque-limit 18] [--kp-limit KP] [--kd-limit KD] [--min-commands 100]
           [--allow-set-zero] [--json OUT]
       check_mit_candump.py --self-test
Exit status 0 when every frame is classified and the rules hold, 1 otherwise (the reasons are printed)."""
import argparse
import json
import re
import sys

LINE = re.compile(r"^\((\d+)\.(\d{6})\) (\S+) ([0-9A-F]{3}|[0-9A-F]{8})#(R|[0-9A-F]*)$")
SPECIAL = {bytes([0xFF] * 7 + [0xFC]): "enter", bytes([0xFF] * 7 + [0xFD]): "exit",
           bytes([0xFF] * 7 + [0xFE]): "zero"}
SPECIAL_BY_NAME = {name: data for data, name in SPECIAL.items()}
KINDS = ("enter", "exit", "zero", "command", "reply")
T_ZERO = 2047  # raw 12-bit torque nearest 0 N m: the span has no exact midpoint


def frame_bits(n):  # classic 11-bit frame, worst-case bit stuffing
    return 47 + 8 * n + (34 + 8 * n - 1) // 4


def to_float(u, lo, hi, bits):
    return u * (hi - lo) / ((1 << bits) - 1) + lo


def decode_command(d, r):
    """Raw (p, v, kp, kd, t) and their values, from p 16 | v 12 | kp 12 | kd 12 | t 12, MSB first."""
    P, V, T, KP, KD = r
    raw = (d[0] << 8 | d[1], d[2] << 4 | d[3] >> 4, (d[3] & 0xF) << 8 | d[4], d[5] << 4 | d[6] >> 4,
           (d[6] & 0xF) << 8 | d[7])
    return raw, (to_float(raw[0], -P, P, 16), to_float(raw[1], -V, V, 12), to_float(raw[2], 0, KP, 12),
                 to_float(raw[3], 0, KD, 12), to_float(raw[4], -T, T, 12))


def decode_reply(d, r):
    """(p, v, t) of a reply: d0 motor id, p 16, v 12, t 12 (then temperature and error with DLC 8)."""
    P, V, T = r[:3]
    return (to_float(d[1] << 8 | d[2], -P, P, 16), to_float(d[3] << 4 | d[4] >> 4, -V, V, 12),
            to_float((d[4] & 0xF) << 8 | d[5], -T, T, 12))


def check(lines, a):
    motors = a.motor_set
    ranges = {m: a.motor_ranges.get(m, a.range_values) for m in motors}  # each motor's firmware ranges
    limits = {m: a.motor_limits.get(m, a.torque_limit) for m in motors}
    problems, frames = [], []  # frames: (time, bits)
    counts = {m: dict.fromkeys(KINDS, 0) for m in motors}
    unknown, reply_dlc = 0, {6: 0, 8: 0}
    pending = dict.fromkeys(motors, 0)  # host frames to the motor not (yet) answered
    armed = dict.fromkeys(motors, False)  # a zero command since the last exit, and no nonzero command after it
    last_was_host = dict.fromkeys(motors, False)
    cmd_times = {m: [] for m in motors}
    spans = {m: {} for m in motors}
    errors = {m: {} for m in motors}
    with_gains = {m: 0 for m in motors}  # commands that hand the drive a stiffness (drive-side impedance)
    max_torque = 0.0
    for number, line in enumerate(lines, 1):
        line = line.strip()
        if not line:
            continue
        m = LINE.match(line)
        if not m or (m.group(5) != "R" and len(m.group(5)) % 2):
            problems.append(f"line {number}: not candump -L format: {line!r}")
            continue
        t = int(m.group(1)) + int(m.group(2)) * 1e-6
        rtr = m.group(5) == "R"
        data = b"" if rtr else bytes.fromhex(m.group(5))
        frames.append((t, frame_bits(len(data))))
        can_id, kind = int(m.group(4), 16), None
        why = f"id 0x{can_id:03X}, {len(data)} bytes"
        if a.reply_on_motor_id:
            # A reply shares its id with the commands to that motor. Heuristic: it is a reply when byte 0 is that
            # id and it has 6 bytes, or 8 bytes and the last frame on that id was a host frame. A command whose
            # high position byte equals the id, sent right after another host frame, would be misread as a reply.
            is_reply = can_id in motors and data[:1] == bytes([can_id]) and (
                len(data) == 6 or (len(data) == 8 and last_was_host[can_id]))
        else:
            is_reply = can_id == a.master_id and len(data) in (6, 8) and data[0] in motors
        if len(m.group(4)) == 8 or rtr:
            why = "extended, error or remote frame"
        elif can_id in motors and data in SPECIAL:
            kind, motor = SPECIAL[data], can_id
        elif is_reply:
            kind, motor = "reply", data[0]
        elif can_id in motors and len(data) == 8:
            kind, motor = "command", can_id
        if kind is None:
            unknown += 1
            problems.append(f"line {number}: unknown frame ({why}): {line}")
            continue
        counts[motor][kind] += 1
        if kind == "reply":
            reply_dlc[len(data)] += 1
            last_was_host[motor] = False
            if pending[motor] == 0:
                problems.append(f"line {number}: reply from motor {motor} with no host frame to it outstanding")
            else:
                pending[motor] -= 1
            for key, x in zip(("p_rad", "v_rad_s", "t_Nm"), decode_reply(data, ranges[motor])):
                lo, hi = spans[motor].get(key, (x, x))
                spans[motor][key] = (min(lo, x), max(hi, x))
            if len(data) == 8 and data[7]:
                errors[motor][data[7]] = errors[motor].get(data[7], 0) + 1
            continue
        pending[motor] += 1
        last_was_host[motor] = True
        if kind == "command":
            r = ranges[motor]
            quantum = 2 * r[2] / 4095
            raw, (_, _, kp, kd, torque) = decode_command(data, r)
            cmd_times[motor].append(t)
            with_gains[motor] += raw[2] > 0
            armed[motor] = raw[2] == raw[3] == 0 and abs(raw[4] - T_ZERO) <= 1
            max_torque = max(max_torque, abs(torque))
            if abs(torque) > limits[motor] + quantum:
                problems.append(f"line {number}: motor {motor} commanded {torque:.3f} N m, beyond the limit")
            if kp > (a.kp_limit or r[3]) * (1 + 1e-9) or kd > (a.kd_limit or r[4]) * (1 + 1e-9):
                problems.append(f"line {number}: motor {motor} commanded kp {kp:.3f} kd {kd:.4f}, beyond the limit")
        elif kind == "enter" and not armed[motor]:
            problems.append(f"line {number}: motor {motor} enters motor mode without a zero command "
                            "(kp = kd = t = 0) before it since its last exit")
        elif kind == "exit":
            armed[motor] = False
        elif kind == "zero" and not a.allow_set_zero:
            problems.append(f"line {number}: set-zero frame to motor {motor} (not allowed without --allow-set-zero)")
    for m in sorted(motors):
        c = counts[m]
        if c["enter"] == 0:
            problems.append(f"motor {m}: never enters motor mode")
        if c["command"] < a.min_commands:
            problems.append(f"motor {m}: {c['command']} command frames, fewer than {a.min_commands}")
        if c["reply"] == 0:
            problems.append(f"motor {m}: no reply")
    frames.sort()
    duration = frames[-1][0] - frames[0][0] if frames else 0.0
    mean = sum(b for _, b in frames) / a.bitrate / duration if duration > 0 else None
    busiest = None
    if duration >= 1:  # slide a one-second window; the partial ones at the end are dominated by full ones
        j = bits = best = 0
        for start, b in frames:
            while j < len(frames) and frames[j][0] < start + 1:
                bits += frames[j][1]
                j += 1
            best = max(best, bits)
            bits -= b
        busiest = best / a.bitrate
    rates = {m: (len(ts) - 1) / (ts[-1] - ts[0]) if len(ts) > 1 and ts[-1] > ts[0] else None
             for m, ts in cmd_times.items()}
    return {"frames": len(frames), "duration_s": round(duration, 6), "counts": counts, "unknown_frames": unknown,
            "reply_dlc": reply_dlc, "unanswered_host_frames": pending, "bus_load_busiest_second": busiest,
            "bus_load_mean": mean, "command_rate_hz": rates, "max_command_torque_Nm": max_torque,
            "reply_ranges": {m: {k: list(v) for k, v in s.items()} for m, s in spans.items()},
            "reply_error_codes": errors, "commands_with_stiffness": with_gains, "problems": problems}


def summary(res):
    pct = lambda x: "n/a" if x is None else f"{100 * x:.1f} %"
    print(f"{res['frames']} frames over {res['duration_s']:.3f} s; bus load busiest second "
          f"{pct(res['bus_load_busiest_second'])}, mean {pct(res['bus_load_mean'])}")
    for m, c in sorted(res["counts"].items()):
        rate = res["command_rate_hz"][m]
        print(f"motor {m}: " + " ".join(f"{k} {c[k]}" for k in KINDS) +
              (f", {rate:.1f} Hz" if rate else "") + f", {res['unanswered_host_frames'][m]} host frames unanswered")
    print(f"replies: {res['reply_dlc'][6]} with 6 bytes, {res['reply_dlc'][8]} with 8; "
          f"{res['unknown_frames']} unknown frames")
    for reason in res["problems"][:50]:
        print("  " + reason)
    if len(res["problems"]) > 50:
        print(f"  ... and {len(res['problems']) - 50} more")
    print("FAIL" if res["problems"] else "OK")


def parse(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("log", nargs="?")
    p.add_argument("--motors", default="1,2,3")
    p.add_argument("--master-id", type=lambda s: int(s, 0), default=0)
    p.add_argument("--reply-on-motor-id", action="store_true")
    p.add_argument("--ranges", default="12.5,50,18,500,5", help="P,V,T,KP,KD (AK80-9 by default)")
    p.add_argument("--motor-ranges", action="append", default=[], metavar="ID:P,V,T,KP,KD",
                   help="one motor's ranges, where they differ from --ranges (repeatable)")
    p.add_argument("--torque-limits", help="each motor's torque limit, in --motors order (else --torque-limit)")
    p.add_argument("--bitrate", type=float, default=1e6)
    p.add_argument("--torque-limit", type=float, default=18.0)
    p.add_argument("--kp-limit", type=float, help="default KP")
    p.add_argument("--kd-limit", type=float, help="default KD")
    p.add_argument("--min-commands", type=int, default=100)
    p.add_argument("--allow-set-zero", action="store_true")
    p.add_argument("--json")
    p.add_argument("--self-test", action="store_true")
    a = p.parse_args(argv)
    try:
        a.motor_set = {int(n, 0) for n in a.motors.split(",")}
        a.range_values = tuple(float(x) for x in a.ranges.split(","))
        specs, a.motor_ranges = a.motor_ranges, {}
        for spec in specs:
            motor, values = spec.split(":")
            a.motor_ranges[int(motor, 0)] = tuple(float(x) for x in values.split(","))
        order = [int(n, 0) for n in a.motors.split(",")]
        a.motor_limits = dict(zip(order, (float(x) for x in a.torque_limits.split(",")))) if a.torque_limits else {}
    except ValueError as e:
        p.error(str(e))
    if any(len(v) != 5 or min(v) <= 0 for v in a.motor_ranges.values()):
        p.error("--motor-ranges needs ID:P,V,T,KP,KD with five positive numbers")
    if len(a.range_values) != 5 or min(a.range_values) <= 0:
        p.error("--ranges needs five positive numbers P,V,T,KP,KD")
    if not a.reply_on_motor_id and a.master_id in a.motor_set:
        p.error("--master-id equals a motor id: use --reply-on-motor-id")
    if a.log is None and not a.self_test:
        p.error("LOG is required")
    return a


# Self-test: hand-packed frames, using the firmware's encoder (clamp, then truncate).
def encode(x, lo, hi, bits):
    return int((min(max(x, lo), hi) - lo) * ((1 << bits) - 1) / (hi - lo))


def pack_command(p, v, kp, kd, t, r):
    P, V, T, KP, KD = r
    p, v, t = encode(p, -P, P, 16), encode(v, -V, V, 12), encode(t, -T, T, 12)
    kp, kd = encode(kp, 0, KP, 12), encode(kd, 0, KD, 12)
    return bytes([p >> 8, p & 0xFF, v >> 4, (v & 0xF) << 4 | kp >> 8, kp & 0xFF, kd >> 4, (kd & 0xF) << 4 | t >> 8,
                  t & 0xFF])


def pack_reply(motor, p, v, t, r, dlc):
    P, V, T = r[:3]
    p, v, t = encode(p, -P, P, 16), encode(v, -V, V, 12), encode(t, -T, T, 12)
    return bytes([motor, p >> 8, p & 0xFF, v >> 4, (v & 0xF) << 4 | t >> 8, t & 0xFF] + [40, 0][:dlc - 6])


def self_test():
    r = (12.5, 50.0, 18.0, 500.0, 5.0)
    # Golden frames worked out by hand from the formulas, so encoder and decoder cannot share a mistake.
    assert pack_command(0, 0, 0, 0, 0, r) == bytes.fromhex("7FFF7FF0000007FF")
    assert decode_command(bytes.fromhex("0000000FFF000FFF"), r)[1] == (-12.5, -50.0, 500.0, 0.0, 18.0)
    assert decode_reply(bytes.fromhex("01FFFF000FFF"), r) == (12.5, -50.0, 18.0)

    def log(reply_id=0, zero_first=True, extra=(), set_zero=False):
        frames, t = [], 0.0

        def host(m, data):
            nonlocal t
            frames.append((t, m, data))
            dlc = 6 if len(frames) % 3 else 8
            frames.append((t + 1e-4, m if reply_id is None else reply_id, pack_reply(m, 0.1 * m, 0.5, 0.2, r, dlc)))
            t += 0.01

        for m in (1, 2):
            host(m, pack_command(0, 0, 0 if zero_first else 10, 0, 0, r))
            if set_zero:
                host(m, SPECIAL_BY_NAME["zero"])
            host(m, SPECIAL_BY_NAME["enter"])
        for i in range(60):
            for m in (1, 2):
                host(m, pack_command(0.01 * i, 0.1, 20, 0.5, 1.5 * (-1) ** i, r))
        for m in (1, 2):
            host(m, SPECIAL_BY_NAME["exit"])
        frames[2:2] = extra
        return [f"({round(t * 1e6) // 10**6}.{round(t * 1e6) % 10**6:06d}) vcan0 {i:03X}#{d.hex().upper()}"
                for t, i, d in frames]

    base = ["-", "--motors", "1,2", "--min-commands", "50"]
    cases = [("compliant log", log(), [], None),
             ("replies on the motor id", log(reply_id=None), ["--reply-on-motor-id"], None),
             ("enter without a zero command", log(zero_first=False), [], "motor 1 enters motor mode without"),
             ("unsolicited reply", log(extra=[(0.0, 0, pack_reply(2, 0, 0, 0, r, 6))]), [], "no host frame"),
             ("unknown frame", log(extra=[(0.0, 5, pack_command(0, 0, 0, 0, 0, r))]), [], "unknown frame"),
             ("set zero", log(set_zero=True), [], "set-zero frame"),
             ("set zero allowed", log(set_zero=True), ["--allow-set-zero"], None)]
    for name, lines, extra, expected in cases:
        res = check(lines, parse(base + extra))
        problems = res["problems"]
        ok = not problems if expected is None else any(expected in p for p in problems)
        ok = ok and (expected is not None or min(res["reply_dlc"].values()) > 0)  # both reply lengths exercised
        if not ok:
            print(f"self-test FAILED: {name}: expected {expected or 'no problem'}, got {problems[:5]}")
            return 1
    print("self-test ok")
    return 0


def main():
    a = parse(sys.argv[1:])
    if a.self_test:
        return self_test()
    with open(a.log) as f:
        res = check(f, a)
    summary(res)
    if a.json:
        with open(a.json, "w") as out:
            json.dump(res, out, indent=2)
    return 1 if res["problems"] else 0


if __name__ == "__main__":
    sys.exit(main())
