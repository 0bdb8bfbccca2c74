#!/usr/bin/env bash
# armctl identify through CAN: boots a qemu VM and runs identify_chain_guest.sh (arm-controller, arm-bridge and the
# plant's emulated ODrive drives over a real vcan0, free-running), then checks on the host that the identification
# ran to its end, recorded the bridge's states and the torque the drives reported, and wrote a config that loads. The figures are printed, not held to
# the in-process bounds: under software emulation the drives run below 1 kHz on their own simulated clock while the
# bridge stamps states on the guest's, so the recording is not the arm's true timing (docs/model.md, "Measured").
#   identify_chain_test.sh BUILD_DIR           in a VM (this machine's kernel has no CAN)
#   identify_chain_test.sh BUILD_DIR --direct  on this machine's own vcan0 (tools/vcan.sh up), no VM
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/vm/run_chain_scenario.sh
source "$here/run_chain_scenario.sh"
chain_test_start "$@"
run_chain_scenario identify_chain_guest.sh physical-arm.toml

status=$(cat "$out/identify-status")
[ "$status" = 0 ] || fail "armctl identify exited $status: $(tail -n 20 "$out/identify.log")"
python3 - "$out/identify.json" <<'PY' || fail "the report: $(cat "$out/identify.json")"
import json, math, sys
r = json.load(open(sys.argv[1]))
for key in ("condition_number", "parameters", "validation_rms_Nm", "validation_nrms", "duration_s", "samples"):
    assert key in r, key
assert r["samples"] > 2000, r["samples"]
assert r["validation_samples"] > 500, r["validation_samples"]
assert all(math.isfinite(v) for v in r["validation_nrms"] + r["validation_rms_Nm"]), r["validation_nrms"]
# The torque fitted is the one the emulated ODrive drives reported (Get_Torques, every 10 ms of their clock).
assert r["torque_source"] == ["drive_reports"] * 3, r["torque_source"]
assert all(v > 0 for v in r["torque_report_rate_hz"]), r["torque_report_rate_hz"]
print("identify through CAN: %d ticks over %.1f s, condition number %.0f, validation NRMS %s, RMS %s N m; torque "
      "from the drives' reports at %s Hz"
      % (r["samples"], r["duration_s"], r["condition_number"],
         ", ".join("%.1f %%" % (100 * v) for v in r["validation_nrms"]),
         ", ".join("%.3g" % v for v in r["validation_rms_Nm"]),
         ", ".join("%.0f" % v for v in r["torque_report_rate_hz"])))
PY
# Independently of the C++ codecs: each torque report in the log is a Get_Torques frame of its node on the bus, by
# value and by time. Reports the recorder lost in a stall: at most 25 in a row (250 ms at 100 Hz, the --max-gap
# identify was given).
python3 "$here/check_drive_torques.py" "$out/torques.candump" "$out/identify.lcmlog" \
  "$build/lcmtypes/arm_lcmtypes/python" --max-lost 25 > "$out/drive-torques.json" ||
  fail "the recorded torque reports against the bus: $(cat "$out/drive-torques.json")"
echo "drive torque reports: $(tr -d ' \n' < "$out/drive-torques.json" | cut -c1-200)"
"$build/tools/armctl" --config "$out/identified.toml" fk 0 0 0 > "$out/fk.txt" 2>&1 ||
  fail "the identified config does not load: $(cat "$out/fk.txt")"
grep -q '^model = "rigid_body"' "$out/identified.toml" || fail "no rigid body in the identified config"
# The run is in the log: every state the bridge published while the excitations played.
"$build/tools/armctl" identify --from-log "$out/identify.lcmlog" --config "$root/config/physical-arm.toml" --max-gap 250 \
  --report-lag -0.5 \
  > "$out/from-log.txt" 2>&1 || fail "identify --from-log of the guest's log: $(tail -n 5 "$out/from-log.txt")"
echo "PASS: armctl identify through a real vcan0 and the emulated ODrive drives, config written and loaded"
