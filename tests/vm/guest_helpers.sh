# guest_helpers.sh: what the scenarios that run in the VM (can_chain_guest.sh, physical_arm_chain_guest.sh,
# can_faults_guest.sh, vcan_smoke.sh's guest) share: logging, failing with the logs, starting and stopping the
# processes, the guest's clock, and waiting for the bridge's state. POSIX sh: with --direct the scenarios run
# under the host's sh. Sourced once $cfg (the config) and $out (the folder of evidence) are set. A scenario
# with more to do when it fails (measuring, say) defines on_failure after sourcing this.
# Nothing here sleeps: a wait looks at the real condition until it holds, with a deadline on the guest's
# /proc/uptime that only bounds a failing run; where the condition is the bridge's state, each look waits for
# the bridge's next status (armctl bridge status waits for one, at 10 Hz).
# shellcheck shell=sh disable=SC2154  # $cfg and $out are the scenario's
pids=""
# For the chains that are about CAN, not the loop's timing: the bridge's own loop_delay (the drives' own hold) gets the
# patience of tests/integration's patientPeers. Emulation cannot keep the delay the config's law is made for (the
# lecture's: none), and armctl's jog at normal priority answers late beside the real-time plant and bridge. The hold
# is tested in-process (OwnHoldChainTest) and, under load, in the physical chain (physical_arm_chain_guest.sh).
bridge_patience="--set controller.reflexes.loop_delay_window_ticks=1000 --set controller.reflexes.loop_delay_late_states=999"
log() { echo "[guest $(date +%H:%M:%S)] $*"; }
on_failure() { :; }
fail() { log "FAIL: $*"; on_failure; for f in "$out"/*.log; do echo "--- $f"; tail -n 20 "$f"; done; exit 1; }
start() {  # start NAME COMMAND...: in the background, its output in $out/NAME.log and its pid in $pid_NAME
  name=$1; shift
  "$@" > "$out/$name.log" 2>&1 &
  pids="$pids $!"
  eval "pid_$name=$!"
}
stop_all() { for p in $pids; do kill "$p" 2>/dev/null; done; for p in $pids; do wait "$p" 2>/dev/null; done; pids=""; }
uptime_s() { cut -d' ' -f1 /proc/uptime; }  # wall time in the guest, 10 ms resolution
later_than() { awk -v t="$(uptime_s)" -v d="$1" 'BEGIN { exit !(t > d) }'; }  # later_than UPTIME
deadline_in() { awk -v t="$(uptime_s)" -v s="$1" 'BEGIN { print t + s }'; }  # deadline_in SECONDS: an UPTIME
wait_until() {  # wait_until SECONDS WHAT COMMAND...: until COMMAND succeeds; fails naming WHAT after SECONDS
  wait_deadline=$(deadline_in "$1"); wait_s=$1; wait_what=$2; shift 2
  until "$@"; do later_than "$wait_deadline" && fail "$wait_what: not after $wait_s s"; done
  return 0
}

# The bridge. bridge_status writes its next status to $out/bridge-status.json (its exit status says nothing:
# armctl exits 4 when the state is fault); bridge_field reads a top-level field of it.
bridge_status() { armctl --config "$cfg" bridge status --json > "$out/bridge-status.json" 2>/dev/null; :; }
bridge_field() {  # a string without its quotes, or a number
  sed -n -e "s/^  \"$1\": \"\(.*\)\",\{0,1\}\$/\1/p" -e t -e "s/^  \"$1\": \([^\",]*\),\{0,1\}\$/\1/p" \
    "$out/bridge-status.json"
}
bridge_state() { bridge_status; bridge_field state; }
bridge_shows() {  # bridge_shows FIELD OP VALUE: the next status's FIELD compared with test(1)'s OP (= -ge ...)
  bridge_status; [ "$(bridge_field "$1")" "$2" "$3" ] 2>/dev/null
}
bridge_says() { bridge_status; bridge_field "$1" | grep -q -- "$2"; }  # bridge_says FIELD PATTERN: grep(1)'s
wait_status() {  # wait_status SECONDS TEST ARGS...: the bridge's statuses until TEST ARGS holds (bridge_shows, say)
  status_deadline=$(deadline_in "$1"); status_s=$1; shift
  until "$@"; do
    later_than "$status_deadline" && fail "bridge: not '$*' after $status_s s: $(cat "$out/bridge-status.json")"
  done
  return 0
}
wait_bridge() {  # wait_bridge STATE SECONDS: then the status is in $out/bridge-status-STATE.json too
  wait_status "$2" bridge_shows state = "$1"
  cp "$out/bridge-status.json" "$out/bridge-status-$1.json"
}
bridge_holds() {  # bridge_holds STATE N: each of the bridge's next N statuses shows STATE (N/10 s of its time)
  # Each armctl hears only statuses published after it started, so the N looks see N distinct statuses.
  holds=0
  while [ "$holds" -lt "$2" ]; do
    [ "$(bridge_state)" = "$1" ] || fail "bridge left '$1' at status $((holds + 1)) of $2: $(cat "$out/bridge-status.json")"
    holds=$((holds + 1))
  done
}

# Reflexes (docs/safety.md). A chain under software emulation runs its loops slower than it was proven for; then a
# reflex may stop the arm, which a scenario takes as its other allowed outcome: named, and the arm at rest.
# move_or_reflex LOG ARMCTL-ARGS...: 0 when the move is reached; 1 when a reflex ended it (armctl exits 4, or
# refuses the target because one is latched), with $out/outcome.txt saying "reflex"; fails on anything else.
move_or_reflex() {
  move_log=$1; shift
  move_status=0
  armctl --config "$cfg" "$@" >> "$move_log" 2>&1 || move_status=$?
  [ "$move_status" -eq 0 ] && return 0
  if [ "$move_status" -eq 4 ] || { [ "$move_status" -eq 1 ] && tail -n 1 "$move_log" | grep -q 'reflex stopped the arm'; }; then
    echo reflex > "$out/outcome.txt"
    log "a reflex: $(grep '^reflex' "$move_log" | tail -1)$(tail -n 1 "$move_log")"
    return 1
  fi
  fail "armctl $*: $(cat "$move_log")"
}
# capture_can FILE: candump -L of vcan0 into FILE, in the background ($dump is its pid). Beside the real-time loops
# (realtime.mode auto, granted to the guest's root) a candump at normal priority may not run for a while: its socket
# gets a buffer for tens of seconds of the chain's frames (SO_RCVBUFFORCE, as root), so that none is dropped.
capture_can() {
  candump -r 33554432 -L vcan0 > "$1" 2>&1 &
  dump=$!
}
# The controller has taken states: its status is idle and no longer waits for ARM_STATE (each look waits for its next
# status, armctl watch --count 1).
took_state() {
  armctl --config "$cfg" watch --count 1 > "$out/watch-before-arming.log" 2>&1 &&
    grep -q '| idle ' "$out/watch-before-arming.log" && ! grep -q 'waiting for' "$out/watch-before-arming.log"
}
seq_of() { sed -n 's/^state seq *\([0-9]*\).*/\1/p' "$1"; }  # seq_of WATCH-LOG: the state seq armctl watch showed
# wait_states N FILE WHAT: armctl watch into FILE until the arm has published N states after the one FILE showed (N ms
# of the arm's own clock at 1 kHz); fails naming WHAT when its states stop (60 s of the guest's clock).
wait_states() {
  states_from=$(seq_of "$2")
  states_deadline=$(deadline_in 60)
  until armctl --config "$cfg" watch --count 1 > "$2" 2>&1 && [ "$(seq_of "$2")" -ge $((states_from + $1)) ]; do
    later_than "$states_deadline" && fail "the arm's states stopped $3: $(cat "$2")"
  done
  return 0
}
# recover_at_rest SECONDS: armctl recover until the controller takes it (it refuses while the arm still moves).
recover_at_rest() {
  recover_deadline=$(deadline_in "$1")
  until armctl --config "$cfg" recover > "$out/recover.log" 2>&1; do
    later_than "$recover_deadline" && fail "armctl recover: $(cat "$out/recover.log")"
  done
}
