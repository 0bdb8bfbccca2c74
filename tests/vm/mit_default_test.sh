#!/usr/bin/env bash
# MIT mode with the default config (config/arm.toml, can.protocol = "mit" and nothing else) over a real vcan0: boots a
# qemu VM and runs mit_default_guest.sh, then checks on the host that it never whirled: no joint passed 6 times its
# velocity limit (arm.joint_velocity_limit_rad_s, 4 rad/s: 24 rad/s; before the reflexes alpha went past 538 deg), and
# either both moves were reached and held, or a reflex stopped the arm, the controller's
# status names it, and the arm came to rest. The peak itself is timing, not the law: the lecture's law is made for no
# delay, the VM's loop runs at a few hundred hertz under software emulation, and MIT drives keep their last torque
# through a stall of the guest's host processes (plant.can.mit_timeout_ms is 0, as most drives ship), so the light
# joint 3 passes its limit before the hold or the float reaches its drive. Measured here: 4.8, 5.3, 8.0 and, once in
# CI after a collision, 14.2 rad/s at most, the arm at rest after each. The bound tells those from a whirl, with room
# for a slower host.
#   mit_default_test.sh BUILD_DIR           in a VM (this machine's kernel has no CAN)
#   mit_default_test.sh BUILD_DIR --direct  on this machine's own vcan0 (tools/vcan.sh up), no VM
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/vm/run_chain_scenario.sh
source "$here/run_chain_scenario.sh"
chain_test_start "$@"
run_chain_scenario mit_default_guest.sh arm.toml

check_joint_speeds 4 6
pass_if_reflex "$out/watch-end.log" "MIT mode with the default config"
[ "$(grep -c '^reached:' "$out/move.log")" -eq 2 ] || fail "expected two reached moves: $(cat "$out/move.log")"
grep -q '| holding ' "$out/watch-end.log" || fail "not holding 2000 states after the moves: $(cat "$out/watch-end.log")"
grep -q '"state": "armed"' "$out/bridge-status-end.json" || fail "the bridge is not armed: $(cat "$out/bridge-status-end.json")"
echo "holding: $(sed 's/.*| holding *\(tool ([^)]*) err [0-9.]* mm\).*/\1/' "$out/watch-end.log")"
echo "PASS: MIT mode with the default config reached both targets over a real vcan0 and holds"
