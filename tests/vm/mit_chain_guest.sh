#!/bin/sh
# Runs inside the VM (tools/vm/run-in-vm.sh), where vcan0 is a real SocketCAN bus: the physical arm
# (config/physical-arm.toml) with can.protocol = "mit", arm-controller <-LCM-> arm-bridge <-CAN-> arm-plant --can
# emulating MIT-mode drives in lockstep (they step once per round of the bridge's polls). The bus itself gives
# a tick of delay here (a command goes out at the tick after the state it answers), so the plant adds none.
# Writes its evidence to /out; the host checks it (mit_chain_test.sh) with an independent MIT decoder.
set -u
cfg=${ARM_CONFIG:-/etc/arm/physical-arm.toml}
out=${ARM_OUT:-/out}
mkdir -p "$out"
# Custom ranges sized to the arm: the torque of an AK80-9 (18 N m), an AK60-6 (15) and, for joint 3 (0.5 N m,
# 0.0002 kg m^2), +-1 N m: an 18 N m drive's 12-bit step (8.8 mN m) would be 44 rad/s^2 there. Drive impedance asks
# joint 1 for a damping of about 24 N m s/rad (M_11 kv), beyond an AK80-9's kd range of 5, which the bridge refuses:
# the kp and kd ranges are widened to carry it. The rounds wait for the controller's answer up to 50 ms (emulation
# is slow), so the lockstep plant steps once per answered state.
# The reached velocity tolerance is above the replies' velocity step (100 rad/s / 4095 = 24 mrad/s on AK80-9).
mit='--set can.protocol="mit" --set plant.actuation_delay_us=0.0 --set bridge.answer_wait_ms=50.0
--set controller.reached.velocity_tolerance_rad_s=0.03
--set can.mit.models=["custom","custom","custom"] --set can.mit.custom.torque_Nm=[18.0,15.0,1.0]
--set can.mit.custom.kp_max=[1000.0,500.0,500.0] --set can.mit.custom.kd_max=[50.0,10.0,5.0]'
# Slow-emulation watchdogs, as in physical_arm_chain_guest.sh: software emulation stalls processes for tens of ms.
# shellcheck source=tests/vm/guest_helpers.sh
. "${ARM_GUEST_HELPERS:-/usr/local/lib/lcm-arm/guest_helpers.sh}"
slow="--set plant.can.watchdog_timeout_ms=1000 --set bridge.encoder_timeout_ms=500 \
--set bridge.heartbeat_timeout_ms=1500 --set bridge.command_timeout_ms=200 --set bridge.idle_timeout_ms=1000 \
$bridge_patience"
slow_controller="--set controller.state_timeout_ms=500"
hanging='plant.initial_position_rad=[-1.5707963267948966, 0.0, 0.0]'  # at rest: resting drives give no torque

log "1. MIT mode through the whole chain: arm, then a joint target and a pose target"
capture_can "$out/candump.log"
start plant arm-plant --config "$cfg" $slow $mit --can vcan0 --lockstep --set "$hanging"
start bridge arm-bridge --config "$cfg" $slow $mit --can vcan0
start controller arm-controller --config "$cfg" $slow_controller $mit
wait_bridge idle 60
wait_until 60 "the controller takes a state (the resting drives are polled)" took_state
armctl --config "$cfg" bridge arm > "$out/arm.log" 2>&1 || fail "armctl bridge arm: $(cat "$out/arm.log")"
wait_bridge armed 60
grep -q '"protocol": "mit"' "$out/bridge-status-armed.json" || fail "the bridge does not speak mit"
# Reached, or a reflex stops the arm (named; the host checks the status says so): never a whirl.
: > "$out/move.log"
move_or_reflex "$out/move.log" move-joints 45 -60 30 --timeout 150 &&
  move_or_reflex "$out/move.log" move 0.30 0.10 30 --timeout 150
armctl --config "$cfg" watch --count 1 > "$out/watch-reached.log" 2>&1
armctl --config "$cfg" bridge status --json > "$out/bridge-status-moved.json"
log "moves: $(grep -E '^(reached|reflex)' "$out/move.log" | tail -1)"

log "1b. the controller hands its PD to the drives (drive_impedance): a pose target on MIT's own law"
kill "$pid_controller"; wait "$pid_controller" 2>/dev/null
start controller2 arm-controller --config "$cfg" $slow_controller $mit --set controller.computed_torque.drive_impedance=true
# The bridge has gone to zero torque, and perhaps disarmed, while no controller ran: re-armed explicitly.
wait_until 60 "the new controller takes a state" took_state
armctl --config "$cfg" bridge arm > "$out/arm2.log" 2>&1 || fail "armctl bridge arm: $(cat "$out/arm2.log")"
wait_bridge armed 60
# The arm fell while no controller ran, to wherever, and may still swing past a joint's velocity limit when the
# drives take it again: a reflex then holds it, and is recovered once it rests.
recover_at_rest 60
# A joint move first, then the pose target from there.
: > "$out/move-impedance.log"
move_or_reflex "$out/move-impedance.log" move-joints 45 -60 30 --timeout 150 &&
  move_or_reflex "$out/move-impedance.log" move 0.15 0.25 90 --timeout 150
armctl --config "$cfg" watch --count 1 > "$out/watch-impedance.log" 2>&1
armctl --config "$cfg" bridge status --json > "$out/bridge-status-impedance.json"
log "moves: $(grep -E '^(reached|reflex)' "$out/move-impedance.log" | tail -1)"

# The capture the host decodes ends here: the scan probes ids that are no motor of the arm's.
kill "$dump"; wait "$dump" 2>/dev/null

armctl --config "$cfg" bridge scan > "$out/scan-armed.log" 2>&1 && fail "scan while armed was not refused"
grep -q "^refused: 'scan' is a bring-up step" "$out/scan-armed.log" || fail "scan while armed: $(cat "$out/scan-armed.log")"
stop_all

log "1c. bring-up on a freshly powered arm, hanging at rest: scan, errors, a jog of joint 3, its zero"
start plant arm-plant --config "$cfg" $slow $mit --can vcan0 --lockstep --set "$hanging"
start bridge arm-bridge --config "$cfg" $slow $mit --can vcan0
wait_bridge idle 60
armctl --config "$cfg" bridge scan > "$out/scan.log" 2>&1 || fail "scan: $(cat "$out/scan.log")"
grep -q "nodes heard on vcan0: 1, 2, 3; configured and silent: none" "$out/scan.log" || fail "scan: $(cat "$out/scan.log")"
armctl --config "$cfg" bridge errors > "$out/errors.log" 2>&1 || fail "errors: $(cat "$out/errors.log")"
grep -q "node 3 (joint 3) REST, errors none" "$out/errors.log" || fail "errors: $(cat "$out/errors.log")"
armctl --config "$cfg" bridge jog 3 --by 10 --torque-limit 0.3 > "$out/jog.log" 2>&1 || fail "jog: $(cat "$out/jog.log")"
log "jog: $(grep '^arrived' "$out/jog.log")"
armctl --config "$cfg" bridge set-zero 3 > "$out/set-zero.log" 2>&1 || fail "set-zero: $(cat "$out/set-zero.log")"
grep -q "answers again from its new zero" "$out/set-zero.log" || fail "set-zero: $(cat "$out/set-zero.log")"
armctl --config "$cfg" bridge calibrate 1 > "$out/calibrate.log" 2>&1 && fail "calibrate on MIT was not refused"
grep -q "^refused: mit drives are not calibrated over CAN" "$out/calibrate.log" || fail "calibrate: $(cat "$out/calibrate.log")"
stop_all

log "2. a motor goes silent: the bridge faults and names it"
start plant arm-plant --config "$cfg" $slow $mit --can vcan0 --lockstep --set "$hanging" --silence-joint 2 --silence-after 6
start bridge arm-bridge --config "$cfg" $slow $mit --can vcan0 --arm
start controller arm-controller --config "$cfg" $slow_controller $mit
wait_bridge armed 60
wait_bridge fault 60
stop_all
log "done"
exit 0
