# package_guest_can.sh: steps 2 (the CAN half) and 7 of package_guest.sh (sourced): arm-bridge@arm1 between the
# controller and the plant emulating the drives on vcan0, a move through CAN; then `systemctl stop` ends each unit
# within its TimeoutStopSec with exit 0.
# shellcheck shell=bash disable=SC2154  # guest_lib.sh's and package_guest.sh's
# stopped_cleanly UNIT: systemctl stop returned; the process exited 0 (ExecMainCode 1 is CLD_EXITED: no signal ended
# it, not even the SIGTERM that systemd takes as clean), and was not killed at TimeoutStopSec (Result=timeout). The
# unit must be enabled: systemd unloads a unit nothing refers to once it stops, and then shows its defaults.
stopped_cleanly() {
  systemctl stop "$1" || return 1
  systemctl show -p ActiveState -p Result -p ExecMainCode -p ExecMainStatus "$1" > "$out/stopped-$1.txt"
  [ "$(sort "$out/stopped-$1.txt" | tr '\n' ' ')" = "ActiveState=inactive ExecMainCode=1 ExecMainStatus=0 Result=success " ]
}
log "7. systemctl stop: each process exits 0 within its TimeoutStopSec"
check "stop arm-controller@arm1: exit 0" stopped_cleanly arm-controller@arm1
check "stop arm-plant@arm1: exit 0" stopped_cleanly arm-plant@arm1

log "2b. arm-bridge@arm1 with the plant emulating the drives on vcan0; armctl bridge arm; a move through CAN"
# The VM tests' settings for emulation (tests/vm/can_chain_guest.sh): watchdogs ten times their defaults, and the
# bridge's loop_delay with the patience of tests/integration's patientPeers.
plant_args --can vcan0 --lockstep --set plant.can.watchdog_timeout_ms=1000
mkdir -p /etc/systemd/system/arm-bridge@arm1.service.d
printf '[Service]\nEnvironment="ARM_ARGS=%s"\n' "--set bridge.encoder_timeout_ms=500 \
--set bridge.heartbeat_timeout_ms=1500 --set bridge.command_timeout_ms=200 --set bridge.idle_timeout_ms=1000 \
--set controller.reflexes.loop_delay_window_ticks=1000 --set controller.reflexes.loop_delay_late_states=999" \
  > /etc/systemd/system/arm-bridge@arm1.service.d/args.conf
key_conf arm-bridge@arm1 "arm-key:$arm_key"
systemctl daemon-reload
check "enable arm-bridge@arm1" systemctl enable arm-bridge@arm1
check "start arm-plant@arm1 (on vcan0), arm-bridge@arm1, arm-controller@arm1" \
  systemctl start arm-plant@arm1 arm-bridge@arm1 arm-controller@arm1
check "the three run" wait_for 60 systemctl is-active -q arm-plant@arm1 arm-bridge@arm1 arm-controller@arm1
bridge_state_is() { arm bridge status --json 2>/dev/null | tee "$out/bridge-status.json" | grep -q "\"state\": \"$1\""; }
arm bridge arm > "$out/bridge-arm.log" 2>&1
check "armctl bridge arm: the bridge is armed" wait_for 60 bridge_state_is armed
# Armed, the arm may have fallen before the controller took it: a reflex holds it, recovered once it rests (as in
# tests/vm/can_chain_guest.sh).
recovered() { arm recover > "$out/recover.log" 2>&1; }
check "the controller takes the arm (armctl recover)" wait_for 90 recovered
# The lecture's law is proven for no delay and the bridge adds a tick: reached, or a reflex stops the arm, named
# (as in tests/vm/can_chain_guest.sh); armctl exits 4 for a reflex.
can_move() {
  local rc=0
  move_joints move-can.log 30 -30 20 || rc=$?
  [ "$rc" -eq 0 ] && { echo reached > "$out/can-outcome.txt"; return 0; }
  [ "$rc" -eq 4 ] && grep -q '^reflex' "$out/move-can.log" && { echo reflex > "$out/can-outcome.txt"; return 0; }
  return 1
}
check "a move through CAN: reached, or a reflex named" can_move
for unit in arm-controller@arm1 arm-bridge@arm1 arm-plant@arm1; do
  check "stop $unit: exit 0" stopped_cleanly "$unit"
done
frames_both_ways() {  # the bridge's summary at its stop: frames sent and received on vcan0
  journalctl -b -u arm-bridge@arm1 --no-pager -o cat | grep -q 'stopping; [1-9][0-9]* frames sent, [1-9][0-9]* received'
}
check "the bridge sent and received frames on vcan0" frames_both_ways
