#!/usr/bin/env python3
"""Checks a candump -L log of the arm's CAN bus, decoding ODrive CAN Simple frames on its own
(independently of the C++ codec), and estimates the bus load from the frames it saw (the drives' Get_Torques
reports included). Torque control, and position
control for commands with drive-side impedance (Set_Input_Pos, Set_Pos_Gain, Set_Vel_Gains).

usage: check_candump.py LOG [--nodes 1,2,3] [--bitrate 1000000] [--torque-limit 20] [--json OUT]
Exit status 0 when every frame decodes as expected, 1 otherwise (the reasons are printed)."""
import argparse
import json
import math
import re
import struct
import sys

LINE = re.compile(r"^\((\d+)\.(\d{6})\) (\S+) ([0-9A-F]{3}|[0-9A-F]{8})#(R|[0-9A-F]*)$")
HOST_COMMANDS = {0x002: "Estop", 0x003: "Get_Error", 0x007: "Set_Axis_State", 0x00B: "Set_Controller_Mode",
                 0x00C: "Set_Input_Pos", 0x00E: "Set_Input_Torque", 0x018: "Clear_Errors", 0x01A: "Set_Pos_Gain",
                 0x01B: "Set_Vel_Gains"}
# Torque control with passthrough input; position control (a command with drive-side impedance: the reflexes' hold,
# or controller.computed_torque.drive_impedance) with passthrough input.
CONTROL_MODES = {(1, 1), (3, 1)}
DRIVE_MESSAGES = {0x001: "Heartbeat", 0x003: "Get_Error", 0x009: "Get_Encoder_Estimates", 0x01C: "Get_Torques"}
CLOSED_LOOP = 8
IDLE = 1


def frame_bits(n):  # classic 11-bit frame, worst-case bit stuffing
    return 47 + 8 * n + (34 + 8 * n - 1) // 4


def main():
    p = argparse.ArgumentParser()
    p.add_argument("log")
    p.add_argument("--nodes", default="1,2,3")
    p.add_argument("--bitrate", type=float, default=1e6)
    p.add_argument("--torque-limit", type=float, default=20.0)
    p.add_argument("--json")
    a = p.parse_args()
    nodes = {int(n) for n in a.nodes.split(",")}
    problems = []
    counts = {}
    frames = []  # (t, bits)
    states = {n: set() for n in nodes}
    torques = {n: 0 for n in nodes}
    max_torque = 0.0
    with open(a.log) as f:
        for number, line in enumerate(f, 1):
            m = LINE.match(line.strip())
            if not m:
                problems.append(f"line {number}: not candump -L format: {line.strip()!r}")
                continue
            t = int(m.group(1)) + int(m.group(2)) * 1e-6
            can_id = int(m.group(4), 16)
            rtr = m.group(5) == "R"
            data = b"" if rtr else bytes.fromhex(m.group(5))
            frames.append((t, frame_bits(0 if rtr else len(data))))
            if len(m.group(4)) == 8:
                problems.append(f"line {number}: unexpected extended/error frame {m.group(4)}")
                continue
            node, cmd = can_id >> 5, can_id & 0x1F
            if node not in nodes:
                problems.append(f"line {number}: frame for unknown node {node}")
                continue
            name = DRIVE_MESSAGES.get(cmd) or HOST_COMMANDS.get(cmd)
            if name is None:
                problems.append(f"line {number}: unexpected command 0x{cmd:03X} for node {node}")
                continue
            counts[name] = counts.get(name, 0) + 1
            if name == "Set_Input_Torque":
                if len(data) < 4:
                    problems.append(f"line {number}: Set_Input_Torque with {len(data)} bytes")
                    continue
                (torque,) = struct.unpack_from("<f", data)
                if not math.isfinite(torque) or abs(torque) > a.torque_limit * (1 + 1e-6):
                    problems.append(f"line {number}: torque {torque} beyond the limit")
                torques[node] += 1
                max_torque = max(max_torque, abs(torque))
            elif name == "Get_Encoder_Estimates":
                if len(data) != 8:
                    problems.append(f"line {number}: encoder estimates with {len(data)} bytes")
                    continue
                pos, vel = struct.unpack("<ff", data)
                if not (math.isfinite(pos) and math.isfinite(vel)):
                    problems.append(f"line {number}: non-finite encoder estimate {pos} {vel}")
            elif name == "Get_Torques" and not rtr:  # Torque_Target, Torque_Estimate
                if len(data) != 8:
                    problems.append(f"line {number}: Get_Torques with {len(data)} bytes")
                    continue
                target, estimate = struct.unpack("<ff", data)
                if not (math.isfinite(target) and math.isfinite(estimate)):
                    problems.append(f"line {number}: non-finite torques {target} {estimate}")
            elif name == "Heartbeat":
                if len(data) != 8:
                    problems.append(f"line {number}: heartbeat with {len(data)} bytes")
                    continue
                error, state = struct.unpack_from("<IB", data)
                states[node].add(state)
            elif name == "Set_Axis_State" and len(data) < 4:
                problems.append(f"line {number}: Set_Axis_State with {len(data)} bytes")
            elif name == "Set_Controller_Mode":
                control, input_mode = struct.unpack("<II", data)
                if (control, input_mode) not in CONTROL_MODES:
                    problems.append(f"line {number}: controller mode {control}/{input_mode}, expected torque or "
                                    "position control, passthrough")
            elif name == "Set_Input_Pos":
                if len(data) != 8:
                    problems.append(f"line {number}: Set_Input_Pos with {len(data)} bytes")
                    continue
                pos, vel_ff, torque_ff = struct.unpack("<fhh", data)
                if not math.isfinite(pos) or abs(torque_ff * 1e-3) > a.torque_limit * (1 + 1e-6):
                    problems.append(f"line {number}: Set_Input_Pos {pos} with feed-forward {torque_ff * 1e-3} N m")
                max_torque = max(max_torque, abs(torque_ff * 1e-3))
            elif name in ("Set_Pos_Gain", "Set_Vel_Gains"):
                gains = struct.unpack("<f" if name == "Set_Pos_Gain" else "<ff", data[: 4 if name == "Set_Pos_Gain" else 8])
                if not all(math.isfinite(g) and g >= 0.0 for g in gains):
                    problems.append(f"line {number}: {name} {gains}: expected finite gains >= 0")
    for n in sorted(nodes):
        if CLOSED_LOOP not in states[n]:
            problems.append(f"node {n}: no heartbeat reports CLOSED_LOOP_CONTROL")
        if torques[n] == 0:
            problems.append(f"node {n}: no Set_Input_Torque")
    for needed in ("Set_Controller_Mode", "Set_Axis_State", "Set_Input_Torque", "Get_Encoder_Estimates", "Heartbeat"):
        if counts.get(needed, 0) == 0:
            problems.append(f"no {needed} frame at all")
    # Bus load over whole seconds, the busiest one reported.
    load = 0.0
    if frames:
        start = frames[0][0]
        windows = {}
        for t, bits in frames:
            windows[int(t - start)] = windows.get(int(t - start), 0) + bits
        full = [bits for second, bits in windows.items() if second < int(frames[-1][0] - start)]
        load = max(full) / a.bitrate if full else 0.0
    result = {"frames": len(frames), "counts": counts, "max_torque_Nm": max_torque, "bus_load_busiest_second": load,
              "problems": problems}
    print(json.dumps(result, indent=2))
    if a.json:
        with open(a.json, "w") as out:
            json.dump(result, out, indent=2)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
