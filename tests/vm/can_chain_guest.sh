#!/bin/sh
# Runs inside the VM (tools/vm/run-in-vm.sh), where vcan0 is a real SocketCAN bus:
# arm-controller <-LCM-> arm-bridge --can vcan0 <-CAN-> arm-plant --can vcan0 (emulated ODrive axes).
# Writes its evidence to /out; the host checks it (can_chain_test.sh).
set -u
# On a machine whose kernel has vcan (tools/vcan.sh up), it runs directly: set ARM_CONFIG, ARM_OUT and
# ARM_GUEST_HELPERS (tests/vm/guest_helpers.sh) and put the four binaries on PATH (can_chain_test.sh --direct
# does that).
cfg=${ARM_CONFIG:-/etc/arm/arm.toml}
out=${ARM_OUT:-/out}
mkdir -p "$out"
# Software emulation cannot hold 1 kHz, and the lecture's velocity gains (kp dT / (M L) = 1.33, 1.5, 1.0)
# are stable only when each command reaches the drives within the tick that produced its state. So the
# emulated drives run in lockstep: one simulation step per round of torque frames from the bridge, which
# is exactly the timing a fast enough machine gives. The bus traffic is the real protocol either way.
# Software emulation also stalls a process for tens of milliseconds now and then: the watchdogs get
# ten times their defaults here, which are meant for real hardware.
# shellcheck source=tests/vm/guest_helpers.sh
. "${ARM_GUEST_HELPERS:-/usr/local/lib/lcm-arm/guest_helpers.sh}"
slow="--set plant.can.watchdog_timeout_ms=1000 --set bridge.encoder_timeout_ms=500 \
--set bridge.heartbeat_timeout_ms=1500 --set bridge.command_timeout_ms=200 --set bridge.idle_timeout_ms=1000 \
$bridge_patience"
slow_controller="--set controller.state_timeout_ms=2000"  # lockstep under emulation: states come every 20-200 ms

log "1. the whole chain moves the arm to a pose target"
capture_can "$out/candump.log"
start plant arm-plant --config "$cfg" $slow --can vcan0 --lockstep
start bridge arm-bridge --config "$cfg" $slow --can vcan0 --arm --can-log "$out/bridge-frames.log"
start controller arm-controller --config "$cfg" $slow_controller
wait_bridge armed 30
# Armed before the controller ran, the arm got zero torque and may be falling when the controller takes it: past a
# joint's velocity limit, a reflex holds it first, and is recovered once it rests.
wait_status 30 bridge_shows commands_received -gt 100
recover_at_rest 60
echo reached > "$out/outcome.txt"
: > "$out/move.log"
# The lecture's law is proven for no delay; the bridge adds a tick: reached, or a reflex stops the arm. From wherever
# the arm came to rest, a joint move first (a straight tool line from there may cross a joint's limit), then poses.
move_or_reflex "$out/move.log" move-joints 45 -60 30 --timeout 120 &&
  move_or_reflex "$out/move.log" move 0.3 0.1 30 --timeout 120 &&
  move_or_reflex "$out/move.log" move 0.15 0.25 90 --timeout 120
armctl --config "$cfg" bridge status --json > "$out/bridge-status-moving.json"
armctl --config "$cfg" watch --count 1 > "$out/watch.log" 2>&1
log "$(cat "$out/outcome.txt"): $(grep -E '^(reached|reflex)' "$out/move.log" | tail -1)"

log "2. the controller dies: zero torque, then every axis to IDLE; re-arming is explicit"
kill -9 "$pid_controller"
wait_bridge idle 10
bridge_holds idle 10  # it does not leave IDLE on its own: the next 10 statuses (1 s at 10 Hz; more under emulation)
armctl --config "$cfg" bridge arm > "$out/rearm.log" 2>&1
wait_bridge armed 20
commands=$(bridge_field commands_received)
start controller2 arm-controller --config "$cfg" $slow_controller
# The new controller takes over: its commands arrive while the bridge stays armed, then it holds armed.
armed_commanded() {
  bridge_status
  [ "$(bridge_field state)" = armed ] || fail "a new controller did not keep the bridge armed: $(cat "$out/bridge-status.json")"
  [ "$(bridge_field commands_received)" -gt "$commands" ]
}
wait_status 30 armed_commanded
bridge_holds armed 10
armctl --config "$cfg" watch --count 1 > "$out/watch-after-restart.log" 2>&1
grep -q "state seq" "$out/watch-after-restart.log" || fail "no ARM_STATE after the restart"
stop_all
kill "$dump"; wait "$dump" 2>/dev/null

log "3. a driver goes silent: the bridge faults and names its node"
start plant arm-plant --config "$cfg" $slow --can vcan0 --lockstep --silence-joint 2 --silence-after 4
start bridge arm-bridge --config "$cfg" $slow --can vcan0 --arm
start controller arm-controller --config "$cfg" $slow_controller
wait_bridge armed 30
wait_bridge fault 20
stop_all
log "done"
exit 0
