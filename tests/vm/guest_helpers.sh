# guest_helpers.sh: what the chain scenarios that run in the VM (can_chain_guest.sh, physical_arm_chain_guest.sh,
# can_faults_guest.sh) share: logging, failing with the logs, starting and stopping the processes, the guest's
# clock, and waiting for the bridge's state. POSIX sh: with --direct the scenarios run under the host's sh.
# Sourced once $cfg (the config) and $out (the folder of evidence) are set. A scenario with more to do when it
# fails (measuring, say) defines on_failure after sourcing this.
# shellcheck shell=sh disable=SC2154  # $cfg and $out are the scenario's
pids=""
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
bridge_state() { armctl --config "$cfg" bridge status --json > "$out/bridge-status.json" 2>/dev/null; \
                 sed -n 's/^  "state": "\(.*\)",$/\1/p' "$out/bridge-status.json"; }
wait_bridge() {  # wait_bridge STATE SECONDS: each look waits for the bridge's next status (10 Hz)
  deadline=$(awk -v t="$(uptime_s)" -v s="$2" 'BEGIN { print t + s }')
  while [ "$(bridge_state)" != "$1" ]; do
    later_than "$deadline" && fail "bridge not '$1' after $2 s: $(cat "$out/bridge-status.json")"
  done
  cp "$out/bridge-status.json" "$out/bridge-status-$1.json"
}
