#!/bin/sh
# Runs inside the VM (tools/vm/run-in-vm.sh), where vcan0 is a real SocketCAN bus: the lecture's default config
# (config/arm.toml) with only can.protocol = "mit" changed, as a user would first try MIT drives: the default models
# (AK80-9), the lecture's law, and the plant emulating the drives free-running on its own 1 kHz clock (and the VM's
# slow watchdogs). Before the
# reflexes this whirled (alpha past 538 deg). Now both moves are reached, or a reflex stops the arm, named, and it
# comes to rest: never a whirl. Writes its evidence to /out; the host checks it (mit_default_test.sh).
set -u
cfg=${ARM_CONFIG:-/etc/arm/arm.toml}
out=${ARM_OUT:-/out}
mkdir -p "$out"
mit='--set can.protocol="mit"'
# The VM's watchdogs, as in every chain here: emulation stalls a process for tens of milliseconds now and then, which
# the default timeouts (meant for real hardware) take for a dead peer. They are not the control law's.
slow="--set plant.can.watchdog_timeout_ms=1000 --set bridge.encoder_timeout_ms=500 \
--set bridge.heartbeat_timeout_ms=1500 --set bridge.command_timeout_ms=200 --set bridge.idle_timeout_ms=1000"
slow_controller="--set controller.state_timeout_ms=500"
# shellcheck source=tests/vm/guest_helpers.sh
. "${ARM_GUEST_HELPERS:-/usr/local/lib/lcm-arm/guest_helpers.sh}"

log "the default config with can.protocol = mit: arm, then a joint target and a pose target"
start plant arm-plant --config "$cfg" $slow $mit --can vcan0
start bridge arm-bridge --config "$cfg" $slow $mit --can vcan0
start controller arm-controller --config "$cfg" $slow_controller $mit
# Every state, for the host to measure the joints' speeds (check_joint_speeds.py).
start logger lcm-logger --flush-interval=1 -c ARM_STATE -f "$out/states.lcm"
wait_bridge idle 60
wait_until 60 "the controller takes a state (the drives are polled)" took_state
armctl --config "$cfg" bridge arm > "$out/arm.log" 2>&1 || fail "armctl bridge arm: $(cat "$out/arm.log")"
wait_bridge armed 60
grep -q '"protocol": "mit"' "$out/bridge-status-armed.json" || fail "the bridge does not speak mit"
echo reached > "$out/outcome.txt"
: > "$out/move.log"
move_or_reflex "$out/move.log" move-joints 45 -60 30 --timeout 60 &&
  move_or_reflex "$out/move.log" move 0.30 0.10 30 --timeout 60
armctl --config "$cfg" watch --count 1 > "$out/watch-end.log" 2>&1
# Reached: it holds for 2000 states. A reflex: its reaction brings the arm to rest within them (the host checks the
# last half second).
wait_states 2000 "$out/watch-end.log" "after the moves"
log "2000 states later: $(cat "$out/watch-end.log")"
armctl --config "$cfg" bridge status --json > "$out/bridge-status-end.json"
stop_all
log "done"
exit 0
