#!/usr/bin/env bash
# The real-SocketCAN test: boots a qemu VM with Debian's kernel and a vcan0, runs the chain
# arm-controller <-LCM-> arm-bridge <-CAN-> arm-plant --can (can_chain_guest.sh) inside it, then checks
# the evidence on the host: the moves reached, the bus capture decodes as ODrive CAN Simple, the bridge
# went IDLE when the controller died and faulted naming the node whose driver went silent.
#   can_chain_test.sh BUILD_DIR           in a VM (this machine's kernel has no CAN)
#   can_chain_test.sh BUILD_DIR --direct  on this machine's own vcan0 (tools/vcan.sh up), no VM
# ARM_KEEP_OUT=DIR keeps the guest's evidence (logs, status snapshots, the bridge's --can-log) in DIR.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/vm/run_chain_scenario.sh
source "$here/run_chain_scenario.sh"
chain_test_start "$@"
run_chain_scenario can_chain_guest.sh

if [ "$(cat "$out/outcome.txt")" = reflex ]; then
  # The other allowed outcome: a reflex stopped the arm, and the controller's status names it.
  grep -q '| fault ' "$out/watch.log" && grep -q 'reflex ' "$out/watch.log" ||
    fail "a reflex ended the moves, but the status does not name it: $(cat "$out/watch.log")"
  echo "a reflex stopped the moves: $(grep -E '^reflex' "$out/move.log" | tail -1)"
else
  [ "$(grep -c '^reached:' "$out/move.log")" -ge 2 ] || fail "expected two reached moves: $(cat "$out/move.log")"
fi
grep -q 'no ARM_COMMAND for more than' "$out/bridge-status-idle.json" || fail "idle for the wrong reason"
grep -q '"state": "fault"' "$out/bridge-status-fault.json" || fail "no fault"
grep -q 'node 2 (joint 2) went silent' "$out/bridge-status-fault.json" || \
  fail "the fault does not name node 2: $(cat "$out/bridge-status-fault.json")"

# The capture decodes as ODrive CAN Simple, independently of the C++ codec.
python3 "$here/check_candump.py" "$out/candump.log" --json "$out/candump-check.json" >/dev/null || \
  fail "candump capture: $(cat "$out/candump-check.json")"
# The bridge's own --can-log holds the same traffic in the same format.
python3 "$here/check_candump.py" "$out/bridge-frames.log" >/dev/null || fail "the bridge's --can-log does not decode"
load=$(sed -n 's/^  "bus_load": \(.*\),$/\1/p' "$out/bridge-status-moving.json")
capture_load=$(sed -n 's/^  "bus_load_busiest_second": \(.*\),$/\1/p' "$out/candump-check.json")
echo "bus load: the bridge reports $load while moving; the capture's busiest second is $capture_load"
echo "PASS: the chain over a real vcan0 reached its targets (or a reflex stopped it, named), decoded, went IDLE and faulted as expected"
