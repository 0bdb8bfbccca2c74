#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz targets (tests/fuzz/corpus/<target>/): valid messages encoded by
lcm-gen's own Python encoder, and edge cases (truncated, a hostile array or string length, NaN and Inf, an
embedded NUL), plus CAN scripts for the bridge target. Deterministic; rerun after a change of lcmtypes/:

    tests/fuzz/make_seeds.py build/lcmtypes/arm_lcmtypes/python

tools/fuzz.sh never writes here: what a run finds stays in build-asan/fuzz-run/<target>/corpus. To keep the
inputs that add coverage, minimised: build-asan/tests/fuzz/fuzz_<target> -merge=1 tests/fuzz/corpus/<target>
build-asan/fuzz-run/<target>/corpus. A crash input that was fixed goes in too, as a regression test.
"""
import math
import os
import struct
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "../../build/lcmtypes/arm_lcmtypes/python"))
import arm  # noqa: E402  (lcm-gen's Python types)

NAN, INF = math.nan, math.inf
corpus = os.path.join(here, "corpus")


def write(target, name, data):
    d = os.path.join(corpus, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def hostile_variants(target, good, count_offset=None):
    """The valid encoding, every edge case a decoder must survive."""
    write(target, "valid", good)
    write(target, "truncated", good[:-1])
    write(target, "fingerprint_only", good[:8])
    write(target, "trailing_byte", good + b"\0")
    write(target, "wrong_fingerprint", bytes([good[0] ^ 0xFF]) + good[1:])
    if count_offset is not None:
        assert struct.unpack(">i", good[count_offset:count_offset + 4])[0] == 3, target
        for tag, count in (("huge", 0x7FFFFFFF), ("negative", -1), ("zero", 0), ("four", 4)):
            write(target, "count_" + tag, good[:count_offset] + struct.pack(">i", count) + good[count_offset + 4:])


def string_variants(target, good, offset):
    """A hostile length for the string whose int32 length is at offset."""
    for tag, length in (("zero", 0), ("negative", -2), ("huge", 0x7FFFFFF0)):
        write(target, "string_" + tag, good[:offset] + struct.pack(">i", length) + good[offset + 4:])
    (length,) = struct.unpack(">i", good[offset:offset + 4])
    assert good[offset + 4 + length - 1] == 0, target  # offset is a string's length
    if length > 1:  # an embedded NUL
        write(target, "string_nul", good[:offset + 4] + b"\0" + good[offset + 5:])


def unsigned(message):
    """auth_t as a sender without a key leaves it: all zero. (lcm-gen 1.3's Python default for a byte array is a
    str, which Python 3 cannot encode.)"""
    message.auth.mac = bytes(32)
    return message


AUTH = 48  # auth_t, the last 48 bytes of every message that moves the arm


def signed_variants(target, good):
    """The auth tail as an attacker writes it: a sender, a counter and a MAC of noise; and a cut-off tail."""
    write(target, "auth_forged", good[:-AUTH] + struct.pack(">qq", 0x1234, 1_700_000_000_000_000) + bytes(range(32)))
    write(target, "auth_cut", good[:-20])


def control_messages():
    s = unsigned(arm.joint_state_t())
    s.utime, s.seq, s.command_seq, s.num_joints = 1000, 1, 0, 3
    s.position, s.velocity, s.torque = [0.1, -0.2, 0.3], [0.0, 1.0, -1.0], [1.5, 0.5, 0.05]
    good = s.encode()
    hostile_variants("lcm_joint_state_t", good, 8 + 24)
    signed_variants("lcm_joint_state_t", good)
    # The last torque, before reflex_hold's one byte.
    write("lcm_joint_state_t", "nan", good[:-AUTH - 9] + struct.pack(">d", NAN) + good[-AUTH - 1:])
    write("lcm_joint_state_t", "inf", good[:36] + struct.pack(">d", -INF) + good[44:])

    c = unsigned(arm.joint_command_t())
    c.utime, c.seq, c.state_seq, c.num_joints, c.torque = 1000, 2, 1, 3, [1.0, -2.0, 0.5]
    c.position_ref, c.velocity_ref, c.stiffness, c.damping = [0.1, 0.2, 0.3], [0.0, 0.5, 0.0], [40.0, 30.0, 1.0], [2.0, 1.5, 0.1]
    good = c.encode()
    hostile_variants("lcm_joint_command_t", good, 8 + 24)
    signed_variants("lcm_joint_command_t", good)
    write("lcm_joint_command_t", "nan", good[:-AUTH - 8] + struct.pack(">d", NAN) + good[-AUTH:])

    t = unsigned(arm.joint_target_t())
    t.utime, t.num_joints, t.position = 7, 3, [0.78, -1.04, 0.52]
    good = t.encode()
    hostile_variants("lcm_joint_target_t", good, 8 + 8)
    signed_variants("lcm_joint_target_t", good)
    write("lcm_joint_target_t", "inf", good[:-AUTH - 8] + struct.pack(">d", INF) + good[-AUTH:])

    p = unsigned(arm.pose_target_t())
    p.utime, p.x, p.y, p.alpha, p.elbow = 9, 0.3, 0.1, 0.52, arm.pose_target_t.ELBOW_NEAREST
    good = p.encode()
    hostile_variants("lcm_pose_target_t", good)
    signed_variants("lcm_pose_target_t", good)
    write("lcm_pose_target_t", "nan", good[:16] + struct.pack(">d", NAN) + good[24:])

    m = unsigned(arm.motion_command_t())
    m.utime, m.action, m.speed = 11, arm.motion_command_t.SET_SPEED, 0.25
    good = m.encode()
    hostile_variants("lcm_motion_command_t", good)
    signed_variants("lcm_motion_command_t", good)
    write("lcm_motion_command_t", "nan", good[:-AUTH - 8] + struct.pack(">d", NAN) + good[-AUTH:])
    write("lcm_motion_command_t", "unknown_action", good[:16] + bytes([9]) + good[17:])
    m.action, m.speed = arm.motion_command_t.STOP, 0.0
    write("lcm_motion_command_t", "stop", m.encode())

    # fingerprint 8, utime 8, state_seq 8, joint 4, torque 8 (at 28), torque_target 8 (at 36), auth
    t = unsigned(arm.drive_torque_t())
    t.utime, t.state_seq, t.joint, t.torque, t.torque_target = 1000, 41, 2, -0.75, -0.8
    good = t.encode()
    hostile_variants("lcm_drive_torque_t", good)
    signed_variants("lcm_drive_torque_t", good)
    write("lcm_drive_torque_t", "nan", good[:28] + struct.pack(">d", NAN) + good[36:])
    write("lcm_drive_torque_t", "inf_target", good[:36] + struct.pack(">d", -INF) + good[44:])
    write("lcm_drive_torque_t", "joint_negative", good[:24] + struct.pack(">i", -1) + good[28:])
    write("lcm_drive_torque_t", "joint_three", good[:24] + struct.pack(">i", 3) + good[28:])
    t.state_seq, t.joint = -1, 0
    write("lcm_drive_torque_t", "before_any_state", t.encode())

    prog = unsigned(arm.program_t())
    prog.utime, prog.name = 12, "pick and place"
    for kind, target in ((arm.program_move_t.POSE, [0.3, 0.1, 0.5]), (arm.program_move_t.ARC, [0.1, 0.3, 1.5]),
                         (arm.program_move_t.JOINT, [0.7, -1.0, 0.4])):
        mv = arm.program_move_t()
        mv.kind, mv.target, mv.via, mv.elbow = kind, target, [0.25, 0.22], 0
        mv.speed, mv.blend_radius, mv.dwell_s = 1.0, 0.02, 0.0
        prog.moves.append(mv)
    prog.num_moves = len(prog.moves)
    good = prog.encode()
    count_at = 16 + 4 + len(prog.name) + 1
    hostile_variants("lcm_program_t", good, count_at)
    write("lcm_program_t", "count_huge_33", good[:count_at] + struct.pack(">i", 33) + good[count_at + 4:])
    string_variants("lcm_program_t", good, 16)
    signed_variants("lcm_program_t", good)

    ex = unsigned(arm.excitation_t())
    ex.utime, ex.name, ex.base_frequency_hz, ex.harmonics, ex.periods = 13, "identify", 0.1, 3, 1
    ex.q_start = [0.3, -0.6, 0.2]
    ex.a = [[0.1, -0.05, 0.0, 0, 0, 0, 0, 0] for _ in range(3)]
    ex.b = [[0.08, -0.02, 0.0, 0, 0, 0, 0, 0] for _ in range(3)]
    good = ex.encode()
    hostile_variants("lcm_excitation_t", good)
    string_variants("lcm_excitation_t", good, 16)
    signed_variants("lcm_excitation_t", good)
    name_end = 16 + 4 + len(ex.name) + 1
    write("lcm_excitation_t", "nan", good[:name_end] + struct.pack(">d", NAN) + good[name_end + 8:])


def status_messages():
    cs = arm.controller_status_t()
    cs.utime, cs.mode, cs.message = 5, "moving", "accepted: straight line in (x, y, alpha), elbow up"
    cs.target_type, cs.target_utime, cs.target_pose, cs.target_elbow = 1, 9, [0.3, 0.1, 0.52], 1
    cs.last_rejected_utime, cs.last_rejection = 0, ""
    cs.num_joints = 3
    cs.target_q = cs.q_ref = cs.q = cs.q_error = cs.torque = cs.external_torque = [0.1, 0.2, 0.3]
    cs.tool_pose, cs.pose_error = [0.3, 0.1, 0.5], [0.0, 0.0, 0.02]
    cs.position_error_m, cs.trajectory_progress = 0.001, 0.5
    cs.motion_state, cs.speed_override, cs.speed_rate, cs.motion_reply = "pausing", 0.5, 0.3, "pausing: braking"
    cs.auth, cs.auth_key_id, cs.auth_accept_key_id, cs.auth_rejected_bad_mac = "authenticated", "0a1b2c3d", "9f8e7d6c", 12
    good = cs.encode()
    hostile_variants("lcm_controller_status_t", good)
    string_variants("lcm_controller_status_t", good, 16)  # mode
    count_at = 16 + 4 + len("moving") + 1 + 4 + len(cs.message) + 1 + 1 + 8 + 24 + 1 + 8 + 4 + 1
    hostile_variants("lcm_controller_status_t", good, count_at)
    write("lcm_controller_status_t", "valid", good)

    ps = arm.plant_status_t()
    ps.utime, ps.model, ps.lockstep, ps.command_link, ps.message = 5, "seed", True, "active", "commands arrive"
    ps.sim_time_s, ps.last_command_age_us = 1.5, 900
    ps.auth, ps.auth_key_error = "authenticated", "security key file '/etc/lcm-arm/arm.key': 31 bytes"
    good = ps.encode()
    hostile_variants("lcm_plant_status_t", good)
    string_variants("lcm_plant_status_t", good, 16)

    bs = arm.bridge_status_t()
    bs.utime, bs.state, bs.message, bs.operator_command_utime = 5, "armed", "every axis in closed-loop torque control", 0
    bs.protocol, bs.can_interface, bs.num_axes = "odrive", "vcan0", 3
    bs.node_id, bs.axis_state = [1, 2, 3], ["CLOSED_LOOP_CONTROL"] * 3
    bs.axis_error, bs.axis_error_text, bs.feedback_age_us = [0, 0, 0], ["none"] * 3, [100, 200, -1]
    bs.last_error_frame, bs.bus_load, bs.bitrate_bps = "controller: rx buffer overflow", 0.69, 1e6
    bs.auth = "unauthenticated"
    good = bs.encode()
    hostile_variants("lcm_bridge_status_t", good)
    string_variants("lcm_bridge_status_t", good, 16)
    count_at = 16 + 4 + len(bs.state) + 1 + 4 + len(bs.message) + 1 + 8 + 4 + len(bs.protocol) + 1 + 4 + len(bs.can_interface) + 1
    hostile_variants("lcm_bridge_status_t", good, count_at)
    write("lcm_bridge_status_t", "valid", good)

    bc = unsigned(arm.bridge_command_t())
    bc.utime, bc.action = 77, "arm"
    good = bc.encode()
    hostile_variants("lcm_bridge_command_t", good)
    string_variants("lcm_bridge_command_t", good, 16)
    signed_variants("lcm_bridge_command_t", good)


# ---- CAN scripts for bridge_can (the format of bridge_can_fuzz.cpp's Script) ------------------------------------
def frame_to(node, cmd, data, rtr=False):
    return bytes([1, node << 6 | (0x20 if rtr else 0) | cmd, len(data)]) + data.ljust(8, b"\0")


def heartbeat(node, state=8, errors=0):
    return frame_to(node, 0x01, struct.pack("<IBBB", errors, state, 0, 0))


def estimates(node, pos, vel):
    return frame_to(node, 0x09, struct.pack("<ff", pos, vel))


def tick(ms=1):
    return bytes([3, ms - 1])


def command(t1, t2, t3):
    return bytes([5, 1]) + struct.pack(">ddd", t1, t2, t3)


def error_frame(class_bits, data):
    return bytes([2]) + struct.pack(">I", class_bits) + bytes([len(data)]) + data.ljust(8, b"\0")


def can_scripts():
    feedback = b"".join(heartbeat(n) + estimates(n, 0.1 * n, 0.0) for n in (1, 2, 3))
    armed = feedback + tick()
    write("bridge_can", "arm_and_command", armed + command(1.0, -2.0, 0.5) + feedback + tick() +
          command(1e9, -1e9, 0.0) + feedback + tick())
    write("bridge_can", "axis_error", armed + heartbeat(2, 8, 0x800) + tick())
    write("bridge_can", "silent_then_rearm", armed + tick(255) + bytes([4, 1]) + armed)
    write("bridge_can", "malformed", armed + frame_to(1, 0x09, b"\1\2\3") + frame_to(2, 0x01, b"") +
          frame_to(3, 0x17, b"\xff" * 8) + estimates(1, math.nan, 0.0) + estimates(2, math.inf, 1.0) + tick())
    # bus-off (CAN_ERR_BUSOFF 0x40), controller problems (0x04: rx overflow, tx passive), no ACK (0x20)
    write("bridge_can", "error_frames", armed + error_frame(0x04, b"\0\x11") + error_frame(0x20, b"") +
          error_frame(0x40, b"") + tick())
    write("bridge_can", "bus_down", armed + bytes([6, 1]) + command(1.0, 1.0, 1.0) + tick() + bytes([6, 0]) +
          tick() + bytes([4, 1]) + armed)
    write("bridge_can", "link_down", armed + bytes([6, 3]) + command(1.0, 1.0, 1.0) + tick() + tick(255) +
          bytes([6, 2]) + tick() + bytes([4, 1]) + armed)
    torques = b"".join(frame_to(n, 0x1C, struct.pack("<ff", 0.5 * n, -0.25 * n)) for n in (1, 2, 3))
    write("bridge_can", "torque_reports", torques + armed + command(1.0, -2.0, 0.5) + feedback + torques + tick() +
          frame_to(2, 0x1C, struct.pack("<ff", 1.0, math.nan)) + frame_to(3, 0x1C, b"\1\2\3") +
          frame_to(1, 0x1C, b"", rtr=True) + tick())
    write("bridge_can", "queries", armed + frame_to(1, 0x01, b"", rtr=True) + bytes([0, 0, 0, 0x23, 0, 4]) +
          b"\0" * 8 + tick())


# ---- CAN scripts for bridge_can_mit: the same format, MIT frames --------------------------------------------------

def any_frame(can_id, data, rtr=False):
    return bytes([0]) + struct.pack(">I", can_id) + bytes([1 if rtr else 0, len(data)]) + data.ljust(8, b"\0")


def mit_scripts():
    replies = b"".join(any_frame(0, bytes([n, 0x80, 0x00, 0x80, 0x08, 0x00, 25, 0])) for n in (1, 2, 3))
    armed = replies + tick() + replies + tick()
    write("bridge_can_mit", "arm_and_command", armed + command(1.0, -2.0, 0.5) + replies + tick() +
          command(1e9, -1e9, 0.0) + replies + tick())
    write("bridge_can_mit", "silent_then_rearm", armed + tick(255) + bytes([4, 1]) + armed)
    write("bridge_can_mit", "malformed", armed + any_frame(0, b"\1\2\3") + any_frame(0, bytes([2] + [0xFF] * 6)) +
          any_frame(0, bytes([9, 0, 0, 0, 0, 0])) + any_frame(0, b"\xff" * 7 + b"\xfc") + tick())
    write("bridge_can_mit", "error_code", armed + any_frame(0, bytes([2, 0x80, 0, 0x80, 8, 0, 90, 1])) + tick())
    write("bridge_can_mit", "wrapped", armed + any_frame(0, bytes([1, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 25, 0])) +
          any_frame(0, bytes([1, 0, 0, 0, 0, 0, 25, 0])) + tick())
    write("bridge_can_mit", "six_bytes_and_bus_down", armed + any_frame(0, bytes([3, 0x80, 0, 0x80, 8, 0])) +
          bytes([6, 1]) + command(1.0, 1.0, 1.0) + tick() + bytes([6, 0]) + tick() + bytes([4, 1]) + armed)


def view_inputs():
    """arm-view's target: a page's requests, and the valid messages of the channels it reads (written above)."""
    for name, text in (
            ("pose_target", '{"type":"pose_target","x":0.25,"y":0.15,"alpha":0.5,"elbow":"up"}'),
            ("joint_target", '{"type":"joint_target","q":[0.1,-0.2,0.3]}'),
            ("pose_overflow", '{"type":"pose_target","x":1e999,"y":0,"alpha":0}'),
            ("joint_nested", '{"type":"joint_target","q":[[[[1]]]]}'),
            ("bad_surrogate", '{"type":"pose_target","x":0,"y":0,"alpha":0,"elbow":"\\ud800"}')):
        write("view_input", name, text.encode())
    for message in ("joint_state_t", "controller_status_t", "plant_status_t", "bridge_status_t", "pose_target_t"):
        with open(os.path.join(corpus, "lcm_" + message, "valid"), "rb") as f:
            write("view_input", message, f.read())


control_messages()
status_messages()
can_scripts()
mit_scripts()
view_inputs()
