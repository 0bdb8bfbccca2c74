#!/bin/sh
# Runs inside the VM (tools/vm/run-in-vm.sh): arm-controller <-LCM-> arm-bridge --can vcan0 <-CAN-> arm-plant
# --can vcan0 --lockstep, and the faults a real bus has, injected while the arm is under control:
#   1. error frames (vcan makes none itself: cansend writes them with CAN_ERR_FLAG, 0x20000000, in the id),
#   2. a rogue node sending malformed frames with our nodes' ids while the arm moves,
#   3. bus-off,
#   4. the interface down (for 10 of the bridge's statuses) and up again (ip link set vcan0 down / up).
# Snapshots of ARM_BRIDGE_STATUS (armctl bridge status --json) go to /out; the host checks them
# (can_faults_test.sh, check_can_faults.py). Direct run: see can_chain_guest.sh (ARM_CONFIG, ARM_OUT,
# ARM_GUEST_HELPERS, PATH).
set -u
cfg=${ARM_CONFIG:-/etc/arm/arm.toml}
out=${ARM_OUT:-/out}
mkdir -p "$out"
# Lockstep drives, and watchdogs far beyond their defaults: under software emulation, with a cansend or an
# armctl process starting every few hundred milliseconds, a process stalls for up to a second now and then
# (see can_chain_guest.sh). The faults tested here do not depend on these timeouts.
# shellcheck source=tests/vm/guest_helpers.sh
. "${ARM_GUEST_HELPERS:-/usr/local/lib/lcm-arm/guest_helpers.sh}"
slow="--set plant.can.watchdog_timeout_ms=3000 --set bridge.encoder_timeout_ms=2000 \
--set bridge.heartbeat_timeout_ms=3000 --set bridge.command_timeout_ms=1000 --set bridge.idle_timeout_ms=5000 \
--set bridge.startup_timeout_ms=10000 $bridge_patience"
snapshot() { cp "$out/bridge-status.json" "$out/status-$1.json"; }  # the status last seen, as status-NAME.json
move() {  # move NAME ARGS...: an armctl move that must be reached
  name=$1; shift
  armctl --config "$cfg" "$@" --timeout 120 > "$out/move-$name.log" 2>&1 || fail "move $name: $(cat "$out/move-$name.log")"
}

log "0. the chain arms"
start plant arm-plant --config "$cfg" $slow --can vcan0 --lockstep
start bridge arm-bridge --config "$cfg" $slow --can vcan0 --arm --can-log "$out/bridge-frames.log"
start controller arm-controller --config "$cfg" --set controller.state_timeout_ms=5000  # lockstep under emulation: states come every 20-200 ms
wait_bridge armed 30
# Armed before the controller ran, the arm got zero torque and may be falling when the controller takes it: a
# reflex then holds it (docs/safety.md, "Reflexes"), recovered once it rests, before the moves.
wait_status 30 bridge_shows commands_received -gt 100
recover_at_rest 60
snapshot armed
snapshot before-error-frames
error_frames=$(bridge_field error_frames)

log "1. error frames: counted, decoded, no fault"
cansend vcan0 20000004#0011       # CAN_ERR_CRTL: rx buffer overflow, rx error-passive
cansend vcan0 20000008#0000000000000000   # CAN_ERR_PROT: protocol violation
cansend vcan0 20000020#           # CAN_ERR_ACK: no ACK
wait_status 10 bridge_shows error_frames -ge $((error_frames + 3))
snapshot after-error-frames
[ "$(bridge_field state)" = armed ] || fail "an error frame that is not bus-off faulted the bridge: $(cat "$out/bridge-status.json")"

log "2. a rogue node sends malformed frames with the ids of nodes 1-3 while the arm moves"
(
  for i in 1 2 3 4 5 6 7 8 9 10; do
    cansend vcan0 029#0102              # node 1 Get_Encoder_Estimates, 2 bytes instead of 8
    cansend vcan0 041#01020304          # node 2 Heartbeat, 4 bytes instead of 8 (7 needed)
    cansend vcan0 069#0000C07F00000000  # node 3 estimates: position NaN
    cansend vcan0 023#00                # node 1 Get_Error, 1 byte instead of 8
    cansend vcan0 05E#DEADBEEFDEADBEEF  # node 2, command 0x1E: no ODrive message; not ours, ignored
  done
  echo done > "$out/rogue.done"
) > "$out/rogue.log" 2>&1 &
rogue=$!
malformed=$(bridge_field malformed_frames)
# Reached, or a reflex stops it (named in the log; the host accepts either while the bridge stays armed).
: > "$out/move-rogue.log"
move_or_reflex "$out/move-rogue.log" move-joints 20 -30 10 --timeout 120 || true
wait "$rogue"
# 40 of the 50 frames carry our nodes' ids and are malformed: once all are counted the burst is over
wait_status 10 bridge_shows malformed_frames -ge $((malformed + 40))
snapshot after-rogue
[ "$(bridge_field state)" = armed ] || fail "malformed frames stopped the control: $(cat "$out/bridge-status.json")"

log "3. bus-off: a fault; re-arming is explicit"
cansend vcan0 20000040#           # CAN_ERR_BUSOFF
wait_bridge fault 10
snapshot bus-off
bridge_holds fault 10  # it stays in fault: the next 10 statuses (1 s at 10 Hz; several under emulation)
snapshot bus-off-later
armctl --config "$cfg" bridge arm > "$out/arm-after-bus-off.log" 2>&1
wait_bridge armed 30
snapshot rearmed-after-bus-off

log "4. vcan0 down for 10 statuses, then up: a fault naming the interface, recovery on 'armctl bridge arm'"
ip link set vcan0 down
wait_status 10 bridge_says message "vcan0 is down"
snapshot link-down
bridge_holds fault 10  # down for the next 10 statuses (1 s at 10 Hz; several under emulation): still a fault
snapshot link-down-later
ip -details link show vcan0 > "$out/link-down.txt" 2>&1
ip link set vcan0 up
wait_status 10 bridge_says message "vcan0 is up again"
snapshot link-up
bridge_holds fault 10  # up again, and the next 10 statuses still a fault: re-arming is the operator's
snapshot link-up-later
armctl --config "$cfg" bridge arm > "$out/arm-after-link.log" 2>&1
wait_bridge armed 30
snapshot rearmed-after-link
# The drives were IDLE while the link was down: the arm fell, and a reflex may hold it when the drives take it again.
wait_status 30 bridge_shows commands_received -gt "$(( $(bridge_field commands_received) + 100 ))"
recover_at_rest 60
# From wherever it came to rest, a joint move first (a straight tool line from there may cross a joint's limit).
# Reached, or on a loaded machine a reflex stops the lecture's law (named: the control is back, the host accepts it).
: > "$out/move-after-link.log"
move_or_reflex "$out/move-after-link.log" move-joints 20 -30 10 --timeout 120 &&
  move_or_reflex "$out/move-after-link.log" move 0.3 0.1 30 --timeout 120 || true
bridge_status
snapshot end
armctl --config "$cfg" watch --count 1 > "$out/watch.log" 2>&1
log "done"
exit 0
