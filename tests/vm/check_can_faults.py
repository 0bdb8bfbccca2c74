#!/usr/bin/env python3
"""Checks the evidence of can_faults_guest.sh: the ARM_BRIDGE_STATUS snapshots (armctl bridge status --json)
taken around each injected CAN fault. Prints one line per fault with its result; exits 1 if any check fails.
    check_can_faults.py OUT_DIR
"""
import json
import os
import sys

out = sys.argv[1]
failures = []
checks = 0


def status(name):
    with open(os.path.join(out, "status-%s.json" % name)) as f:
        return json.load(f)


def check(fault, condition, detail):
    global checks
    checks += 1
    print("%-5s %s: %s" % ("ok" if condition else "FAIL", fault, detail))
    if not condition:
        failures.append(fault)


def moved(name):
    """The move's end: reached, or stopped by a reflex that the controller named (the control went on; the lecture's
    law, proven for no delay, may trip one on a loaded machine: docs/safety.md, "Reflexes")."""
    with open(os.path.join(out, "move-%s.log" % name)) as f:
        lines = [line for line in f if line.startswith("reached:") or line.startswith("reflex ")]
    return lines[-1].strip() if lines else ""


before, errors = status("before-error-frames"), status("after-error-frames")
check("error frames", errors["error_frames"] - before["error_frames"] == 3 and errors["state"] == "armed",
      "%d counted (3 sent), state %s" % (errors["error_frames"] - before["error_frames"], errors["state"]))
check("error frames", errors["last_error_frame"] == "no ACK on transmission (no other node on the bus?)",
      "last decoded as %r" % errors["last_error_frame"])

rogue = status("after-rogue")
malformed = rogue["malformed_frames"] - errors["malformed_frames"]
check("rogue node", malformed == 40, "%d malformed frames counted (40 sent with our ids, 10 more of an unknown "
      "command ignored)" % malformed)
check("rogue node", rogue["state"] == "armed" and moved("rogue") != "",
      "state %s; the move during the burst: %s" % (rogue["state"], moved("rogue") or "not reached"))

bus_off, later, rearmed = status("bus-off"), status("bus-off-later"), status("rearmed-after-bus-off")
check("bus-off", bus_off["state"] == "fault" and "bus-off" in bus_off["message"], bus_off["message"])
check("bus-off", later["state"] == "fault" and rearmed["state"] == "armed",
      "%s through the next 10 statuses; %s after armctl bridge arm" % (later["state"], rearmed["state"]))

down, down_later = status("link-down"), status("link-down-later")
check("link down", down["state"] == "fault" and "CAN interface vcan0 is down (ENETDOWN: Network is down)" in
      down["message"] and "armctl bridge arm" in down["message"], down["message"])
check("link down", down_later["state"] == "fault" and down_later["send_failures"] >= down["send_failures"],
      "%s through the next 10 statuses down, %d send failures" % (down_later["state"], down_later["send_failures"]))
up, up_later, rearmed = status("link-up"), status("link-up-later"), status("rearmed-after-link")
check("link up", up["state"] == "fault" and "vcan0 is up again" in up["message"] and
      "Re-arm with: armctl bridge arm" in up["message"], up["message"])
check("link up", up_later["state"] == "fault", "%s through the next 10 statuses: re-arming waits for the operator" %
      up_later["state"])
check("link up", rearmed["state"] == "armed" and moved("after-link") != "",
      "%s after armctl bridge arm; then %s" % (rearmed["state"], moved("after-link") or "the move was not reached"))

print("can faults: %d passed, %d failed" % (checks - len(failures), len(failures)))
sys.exit(1 if failures else 0)
