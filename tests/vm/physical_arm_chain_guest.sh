#!/bin/sh
# Runs inside the VM (tools/vm/run-in-vm.sh), where vcan0 is a real SocketCAN bus: the physical arm
# (config/physical-arm.toml: rigid-body model, computed-torque control, one tick of actuation delay) over
# arm-controller <-LCM-> arm-bridge --can vcan0 <-CAN-> arm-plant --can vcan0, the emulated drives
# FREE-RUNNING on their own 1 kHz clock (no --lockstep). Writes its evidence to /out; the host checks it
# (physical_arm_chain_test.sh).
set -u
# On a machine whose kernel has vcan (tools/vcan.sh up), it runs directly: set ARM_CONFIG, ARM_OUT and
# ARM_GUEST_HELPERS (tests/vm/guest_helpers.sh) and put the four binaries on PATH (physical_arm_chain_test.sh
# --direct does that).
cfg=${ARM_CONFIG:-/etc/arm/physical-arm.toml}
out=${ARM_OUT:-/out}
# Busy loops beside the chain, started once the drives are armed: ARM_CPU_HOGS, or in the VM /etc/arm/cpu-hogs.
hogs=${ARM_CPU_HOGS:-$(cat /etc/arm/cpu-hogs 2>/dev/null || echo 0)}
mkdir -p "$out"
# Free-running: the plant steps on its own timer, whether or not the torques answering its last
# estimates have come back, as real drives do. Software emulation (no KVM) cannot hold 1 kHz: a late
# wake-up is counted as an overrun and the plant steps once, so simulated time runs slower than wall
# time, and a round trip over LCM and CAN spans a varying number of plant ticks. Computed torque is
# stable with two ticks of delay (controller.worst_case_delay_ticks = 2), which is what this checks;
# the rate the emulator actually held is measured and written to /out/rate.txt.
# Slow-emulation watchdogs: software emulation also stalls a process for tens of milliseconds now and
# then, so the watchdogs get ten times their defaults (which are meant for real hardware), as in
# can_chain_guest.sh; the controller's state timeout gets 500 ms (ten times its 50 ms), since states
# come every tick here, not every 20-200 ms as in lockstep.
slow="--set plant.can.watchdog_timeout_ms=1000 --set bridge.encoder_timeout_ms=500 \
--set bridge.heartbeat_timeout_ms=1500 --set bridge.command_timeout_ms=200 --set bridge.idle_timeout_ms=1000"
slow_controller="--set controller.state_timeout_ms=500"
# shellcheck source=tests/vm/guest_helpers.sh
. "${ARM_GUEST_HELPERS:-/usr/local/lib/lcm-arm/guest_helpers.sh}"
json_int() { sed -n "s/^  \"$1\": \([0-9-]*\),\{0,1\}$/\1/p" "$2"; }  # json_int KEY FILE (top-level keys)
measured=0
measure() {  # stops every process and writes the rate the emulator held to $out/rate.txt (also on failure)
  [ "$measured" = 0 ] || return 0
  measured=1
  [ -n "${t1:-}" ] || { t1=$(uptime_s); armctl --config "$cfg" bridge status --json > "$out/bridge-status-after.json"; }
  # Stop the plant first (its exit log has its ticks and overruns), then the rest.
  kill "$pid_plant"; wait "$pid_plant" 2>/dev/null
  plant_t1=$(uptime_s)
  for p in ${hog_pids:-}; do kill "$p" 2>/dev/null; done
  stop_all

  # The rate the emulator held: plant ticks (simulation steps) per second of guest wall time over its whole
  # run, its overrun count (1 kHz deadlines it missed), and the ARM_STATE rate the bridge published while
  # the arm moved (one per round of encoder estimates, i.e. per plant tick).
  ticks=$(sed -n 's/.*stopping after \([0-9]*\) ticks, \([0-9]*\) overruns.*/\1/p' "$out/plant.log")
  overruns=$(sed -n 's/.*stopping after \([0-9]*\) ticks, \([0-9]*\) overruns.*/\2/p' "$out/plant.log")
  [ -n "$ticks" ] || fail "no tick count in the plant's log"
  s0=$(json_int states_published "$out/bridge-status-before.json")
  s1=$(json_int states_published "$out/bridge-status-after.json")
  awk -v ticks="$ticks" -v overruns="$overruns" -v pt0="$plant_t0" -v pt1="$plant_t1" \
      -v s0="$s0" -v s1="$s1" -v t0="$t0" -v t1="$t1" 'BEGIN {
    pw = pt1 - pt0; mw = t1 - t0
    printf "plant_ticks %d\nplant_overruns %d\nplant_wall_s %.2f\n", ticks, overruns, pw
    printf "plant_rate_hz %.0f\n", ticks / pw
    printf "plant_deadlines_kept %.3f\n", ticks / (ticks + overruns)
    printf "moving_wall_s %.2f\nbridge_states_while_moving %d\n", mw, s1 - s0
    printf "bridge_state_rate_hz %.0f\n", (s1 - s0) / mw
  }' > "$out/rate.txt"
  grep "stopping\|round trip\|jitter\|state to command" "$out/plant.log" "$out/bridge.log" "$out/controller.log" \
    > "$out/latency.txt" 2>/dev/null
  log "rate: $(tr '\n' ' ' < "$out/rate.txt")"
}
on_failure() { measure; }  # the rate goes to /out on a failure too

log "physical arm, emulated drives free-running: two targets through the whole chain"
plant_t0=$(uptime_s)
# The arm powers up hanging straight down, at rest: free-running, idle drives give no torque, and an arm
# started anywhere else swings under gravity until it is armed, so the pose it is held at (and whether the
# first straight line from there stays inside the joint limits) would be chance.
start plant arm-plant --config "$cfg" $slow --can vcan0 --set 'plant.initial_position_rad=[-1.5707963267948966, 0.0, 0.0]'
# The controller first, the drives armed after: the controller answers states from the start, so torque
# (gravity compensation) follows the arming at once. Armed on start (--arm) before the controller runs, the
# bridge gives the arm zero torque until the first command and it falls under gravity first, a transient
# that with the delays of emulation sometimes went unstable (joint 3 spinning) before the first move.
start bridge arm-bridge --config "$cfg" $slow --can vcan0
start controller arm-controller --config "$cfg" $slow_controller
# Every state, for the host to measure the joints' speeds (check_joint_speeds.py).
start logger lcm-logger --flush-interval=1 -c ARM_STATE -f "$out/states.lcm"
wait_bridge idle 60
# Arm once the controller has taken states (its status no longer waits for ARM_STATE), not after a fixed time.
wait_until 60 "the controller takes a state" took_state
armctl --config "$cfg" bridge arm > "$out/arm.log" 2>&1 || fail "armctl bridge arm: $(cat "$out/arm.log")"
wait_bridge armed 60
armctl --config "$cfg" watch --count 1 > "$out/watch-armed.log" 2>&1
log "armed: $(cat "$out/watch-armed.log")"
grep -q "rigid_body" "$out/plant.log" || fail "the plant does not run the rigid-body model: $(cat "$out/plant.log")"
grep -q "computed_torque" "$out/controller.log" || fail "the controller does not run computed torque"
armctl --config "$cfg" bridge status --json > "$out/bridge-status-before.json"
hog_pids=""
i=0
while [ "$i" -lt "$hogs" ]; do
  sh -c 'while :; do :; done' &
  hog_pids="$hog_pids $!"
  i=$((i + 1))
done
[ "$hogs" -eq 0 ] || log "$hogs busy loops beside the chain"
t0=$(uptime_s)
# Either each move is reached, or a reflex stops the arm: armctl exits 4 naming it (or refuses the next target,
# naming it), and the arm must then come to rest. Anything else fails.
echo reached > "$out/outcome.txt"
: > "$out/move.log"
# From hanging down, a joint move first (a straight tool line from the stretched arm starts on a singularity),
# then the pose target from there.
if move_or_reflex "$out/move.log" move-joints 45 -60 30 --timeout 150; then
  armctl --config "$cfg" watch --count 1 > "$out/watch-1.log" 2>&1
  log "move 1: $(grep '^reached' "$out/move.log" | tail -1)"
  move_or_reflex "$out/move.log" move 0.30 0.10 30 --timeout 150 || true
fi
# Reached: it holds for 2000 states (2 s of the arm's own clock at 1 kHz), the controller still holding. A reflex may
# also trip while it holds: under load, emulation starves the loops until the commands come too late, and the drives
# then hold the arm on their own (loop_delay). That reflex is the reflex outcome too, named, and the arm must come to
# rest; any other reflex while holding (a velocity, an oscillation) stays a failure: the law is unstable.
if [ "$(cat "$out/outcome.txt")" = reached ]; then
  t1=$(uptime_s)
  armctl --config "$cfg" bridge status --json > "$out/bridge-status-after.json"
  armctl --config "$cfg" watch --count 1 > "$out/watch-2.log" 2>&1
  log "move 2: $(grep '^reached' "$out/move.log" | tail -1)"
  cp "$out/watch-2.log" "$out/watch-hold.log"
  wait_states 2000 "$out/watch-hold.log" "while holding"
  log "2000 states later: $(cat "$out/watch-hold.log")"
  if grep -q '| fault .*reflex loop_delay' "$out/watch-hold.log"; then
    echo reflex > "$out/outcome.txt"
    log "a reflex while holding: $(sed 's/.*| \(reflex [^|]*\)|.*/\1/' "$out/watch-hold.log")"
  fi
fi
if [ "$(cat "$out/outcome.txt")" = reflex ]; then
  # The reaction brings the arm to rest: 2000 states later (2 s of the arm's own clock), the host checks the last
  # half second of them.
  armctl --config "$cfg" watch --count 1 > "$out/watch-reflex.log" 2>&1
  wait_states 2000 "$out/watch-reflex.log" "after the reflex"
  log "after the reflex: $(cat "$out/watch-reflex.log")"
  t1=$(uptime_s)
  armctl --config "$cfg" bridge status --json > "$out/bridge-status-after.json"
  measure
  log "done"
  exit 0
fi

measure
log "done"
exit 0
