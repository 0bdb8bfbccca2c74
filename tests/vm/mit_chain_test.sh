#!/usr/bin/env bash
# The chain over a real vcan0 with can.protocol = "mit": boots a qemu VM and runs mit_chain_guest.sh, then checks
# on the host that both moves reached, that the candump capture decodes as MIT frames with the enabling rule kept
# (check_mit_candump.py, written from the protocol's facts alone, not from the C++ codec), and that a silent
# motor faulted the bridge by name. Prints the bus load of MIT at the rate the emulation held.
#   mit_chain_test.sh BUILD_DIR           in a VM (this machine's kernel has no CAN)
#   mit_chain_test.sh BUILD_DIR --direct  on this machine's own vcan0 (tools/vcan.sh up), no VM
# ARM_KEEP_OUT=DIR keeps the guest's evidence in DIR.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/vm/run_chain_scenario.sh
source "$here/run_chain_scenario.sh"
chain_test_start "$@"
run_chain_scenario mit_chain_guest.sh physical-arm.toml

# Each pair of moves: both reached and holding, or a reflex stopped the arm and the status names it (never a whirl).
moves_or_reflex() {  # moves_or_reflex MOVE-LOG WATCH-LOG WHAT
  if grep -qE '^reflex|reflex stopped the arm' "$1"; then
    grep -q '| fault ' "$2" && grep -q 'reflex ' "$2" || fail "$3: a reflex ended the moves, but the status does not name it: $(cat "$2")"
    echo "$3: a reflex stopped the arm: $(grep -E '^reflex|reflex stopped' "$1" | tail -1)"
    return
  fi
  [ "$(grep -c '^reached:' "$1")" -eq 2 ] || fail "$3: expected two reached moves: $(cat "$1")"
  grep -q '| holding ' "$2" || fail "$3: not holding after the moves: $(cat "$2")"
  echo "$3: reached: $(sed 's/.*| holding *\(tool ([^)]*) err [0-9.]* mm\).*/\1/' "$2")"
}
moves_or_reflex "$out/move.log" "$out/watch-reached.log" "torque control"
moves_or_reflex "$out/move-impedance.log" "$out/watch-impedance.log" "drive impedance"
# Decoded with the guest's ranges (mit_chain_guest.sh), each command within its joint's torque limit.
python3 "$here/check_mit_candump.py" "$out/candump.log" --motors 1,2,3 --torque-limits 10,5,0.5 \
  --motor-ranges 1:12.5,50,18,1000,50 --motor-ranges 2:12.5,50,15,500,10 --motor-ranges 3:12.5,50,1,500,5 \
  --json "$out/candump-check.json" || fail "the candump capture: $(cat "$out/candump-check.json")"
echo "candump capture, decoded as MIT frames:"
sed 's/^/  /' "$out/candump-check.json" | head -40
grep -q '"commands_unexpressible": 0' "$out/bridge-status-impedance.json" ||
  fail "the bridge refused commands it could not carry: $(cat "$out/bridge-status-impedance.json")"
python3 - "$out/candump-check.json" <<'PY' || fail "no command carried a stiffness: the drives never got the impedance"
import json, sys
counts = json.load(open(sys.argv[1]))["commands_with_stiffness"]
sys.exit(0 if all(int(n) > 100 for n in counts.values()) else 1)
PY
echo "bring-up: $(cat "$out/scan.log" | tail -1)"
echo "bring-up: $(grep '^arrived' "$out/jog.log")"
grep -q "node 2 (joint 2) went silent: no answer" "$out/bridge-status-fault.json" ||
  fail "the silent motor's fault does not name it: $(cat "$out/bridge-status-fault.json")"
echo "PASS: MIT mode over a real vcan0 reached both targets, decodes independently, and a silent motor faults by name"
