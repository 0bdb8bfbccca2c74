#!/usr/bin/env bash
# CAN faults over a real vcan0 in a qemu VM: error frames, a rogue node's malformed frames, bus-off, and the
# interface going down and up, injected into the running chain (can_faults_guest.sh); the bridge's status
# around each is checked on the host (check_can_faults.py).
#   can_faults_test.sh BUILD_DIR           in a VM (this machine's kernel has no CAN)
#   can_faults_test.sh BUILD_DIR --direct  on this machine's own vcan0 (tools/vcan.sh up), no VM; needs root
# ARM_KEEP_OUT=DIR keeps the guest's evidence (logs, status snapshots, the bridge's --can-log) in DIR.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/vm/run_chain_scenario.sh
source "$here/run_chain_scenario.sh"
chain_test_start "$@"
run_chain_scenario can_faults_guest.sh
python3 "$here/check_can_faults.py" "$out"
