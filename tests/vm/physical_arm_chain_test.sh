#!/usr/bin/env bash
# The physical arm over a real vcan0 with the emulated drives free-running: boots a qemu VM, runs
# arm-controller <-LCM-> arm-bridge <-CAN-> arm-plant --can (no --lockstep) with config/physical-arm.toml
# (physical_arm_chain_guest.sh), then checks on the host that both moves reached and still hold, and prints
# the loop rate the emulator held (software emulation cannot hold 1 kHz; the rate is reported, never asserted).
#   physical_arm_chain_test.sh BUILD_DIR           in a VM (this machine's kernel has no CAN)
#   physical_arm_chain_test.sh BUILD_DIR --direct  on this machine's own vcan0 (tools/vcan.sh up), no VM
# ARM_KEEP_OUT=DIR keeps the guest's evidence (logs, statuses, rate.txt) in DIR.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/vm/run_chain_scenario.sh
source "$here/run_chain_scenario.sh"
chain_test_start "$@"
run_chain_scenario physical_arm_chain_guest.sh physical-arm.toml

[ -f "$out/rate.txt" ] || fail "no rate.txt from the guest"
echo "emulator loop rate (guest wall time; 1 kHz nominal):"
sed 's/^/  /' "$out/rate.txt"
sed 's/^/  /' "$out/latency.txt" 2>/dev/null || true
# In no case does a joint pass 1.5 times its velocity limit (arm.joint_velocity_limit_rad_s, 4 rad/s), measured over
# 10 ms windows of every recorded state; after a reflex the arm is at rest at the end.
check_joint_speeds 4
pass_if_reflex "$out/watch-reflex.log" "the physical arm over a real vcan0, drives free-running"
[ "$(grep -c '^reached:' "$out/move.log")" -eq 2 ] || fail "expected two reached moves: $(cat "$out/move.log")"
grep -q '^move joints to (45.000, -60.000, 30.000) deg' "$out/move.log" || fail "move 1 was not the joint target"
grep -q '^move to x 0.3000 m, y 0.1000 m, alpha 30.000 deg' "$out/move.log" || fail "move 2 was not the pose target"
# The controller's own figures, a move after the other and 2000 states after the last: holding, within tolerance.
for f in watch-1 watch-2 watch-hold; do
  grep -q '| holding ' "$out/$f.log" || fail "not holding ($f): $(cat "$out/$f.log")"
  echo "$f: $(sed 's/.*| holding *\(tool ([^)]*) err [0-9.]* mm\).*/\1/' "$out/$f.log")"
done
grep -q 'plant active' "$out/watch-hold.log" || fail "the plant's drives are not all armed: $(cat "$out/watch-hold.log")"
grep -q 'bridge armed' "$out/watch-hold.log" || fail "the bridge is not armed: $(cat "$out/watch-hold.log")"
echo "PASS: the physical arm over a real vcan0, drives free-running, reached both targets and holds"
