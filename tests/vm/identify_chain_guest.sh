#!/bin/sh
# Runs inside the VM (tools/vm/run-in-vm.sh), where vcan0 is a real SocketCAN bus: a short armctl identify
# through the whole chain, arm-controller <-LCM-> arm-bridge --can vcan0 <-CAN-> arm-plant --can vcan0 (the
# emulated ODrive drives, free-running), on the physical arm (config/physical-arm.toml) carrying a payload its
# config does not know. What is recorded is ARM_STATE as the bridge publishes it from the drives' frames, and the
# torque the drives report (Get_Torques, on ARM_DRIVE_TORQUE). Writes its
# evidence to /out; the host checks it (identify_chain_test.sh).
set -u
cfg=${ARM_CONFIG:-/etc/arm/physical-arm.toml}
out=${ARM_OUT:-/out}
mkdir -p "$out"
# The VM's watchdogs, as in every chain here: emulation stalls a process for tens of milliseconds now and then.
slow="--set plant.can.watchdog_timeout_ms=1000 --set bridge.encoder_timeout_ms=500 \
--set bridge.heartbeat_timeout_ms=1500 --set bridge.command_timeout_ms=200 --set bridge.idle_timeout_ms=1000"
slow_controller="--set controller.state_timeout_ms=500"
# shellcheck source=tests/vm/guest_helpers.sh
. "${ARM_GUEST_HELPERS:-/usr/local/lib/lcm-arm/guest_helpers.sh}"

log "identify through CAN: the physical arm with an unknown 0.1 kg at its tip, drives free-running"
# The drives' Get_Torques frames (cmd 0x01C of any node: id & 0x01F), for the host to check that what armctl
# recorded is what the drives sent (check_drive_torques.py).
candump -r 33554432 -L vcan0,01C:01F > "$out/torques.candump" 2>&1 &
torque_dump=$!
# Hanging straight down at rest, as in physical_arm_chain_guest.sh: idle drives give no torque.
# About the CAN path, not the loop's timing: every loop_delay reflex gets the patience of the other CAN chains
# (guest_helpers.sh says why); the hold is tested in the physical chain.
start plant arm-plant --config "$cfg" $slow $bridge_patience --can vcan0 \
  --set 'plant.initial_position_rad=[-1.5707963267948966, 0.0, 0.0]' --set plant.payload_kg=0.1
start bridge arm-bridge --config "$cfg" $slow $bridge_patience --can vcan0
# As docs/model.md tells a user identifying an arm unlike its config: the collision reflex's thresholds above the
# model's error for the run (the unknown 0.1 kg and emulation's delays read as up to 2 N m on joint 1, the physical
# arm's threshold).
start controller arm-controller --config "$cfg" $slow_controller $bridge_patience \
  --set 'controller.reflexes.collision_threshold_Nm=[6.0, 3.0, 0.3]' --set 'controller.reflexes.contact_threshold_Nm=[4.0, 2.0, 0.2]'
wait_bridge idle 60
wait_until 60 "the controller takes a state" took_state
armctl --config "$cfg" bridge arm > "$out/arm.log" 2>&1 || fail "armctl bridge arm: $(cat "$out/arm.log")"
wait_bridge armed 60
# Short: one period of 5 s to fit on, 4 s to validate on. Emulation runs the drives below 1 kHz and stalls a
# process for up to a few hundred milliseconds now and then (57 ms and more seen): a gap of up to 250 periods is
# interpolated over here, which costs the fit accuracy but not the path this proves.
status=0
# The emulated drives report the torque of the tick that ended, as the plant's states carry it: --report-lag -0.5.
armctl --config "$cfg" identify --base-frequency 0.2 --periods 1 --max-gap 250 --silence-timeout 10 --report-lag -0.5 \
  --log "$out/identify.lcmlog" --out "$out/identified.toml" --json > "$out/identify.json" 2> "$out/identify.log" ||
  status=$?
echo "$status" > "$out/identify-status"
log "armctl identify exited $status: $(tail -n 3 "$out/identify.log" | tr '\n' ' ')"
armctl --config "$cfg" bridge status --json > "$out/bridge-status-end.json"
stop_all
kill "$torque_dump" 2>/dev/null
wait "$torque_dump" 2>/dev/null
log "done"
exit 0
