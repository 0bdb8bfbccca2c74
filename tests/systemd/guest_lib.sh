# guest_lib.sh: what package_guest.sh's steps share inside the systemd VM (tools/vm/run-in-systemd-vm.sh): the
# record of checks, waits on conditions, units' properties, the journal and the arm through armctl.
# A check that fails is recorded (FAIL in $out/checks.txt) and the scenario goes on to its next step, so that one
# run shows every step; the script's exit status is 1 if any check failed. Waits look at the real condition until
# it holds, with a deadline on the guest's /proc/uptime that only bounds a failing run.
# shellcheck shell=bash disable=SC2154  # $out is the scenario's
failures=0
log() { echo "[systemd-guest $(cut -d' ' -f1 /proc/uptime)s] $*"; }
pass() { echo "PASS $*" >> "$out/checks.txt"; log "PASS $*"; }
fail() { echo "FAIL $*" >> "$out/checks.txt"; log "FAIL $*"; failures=$((failures + 1)); }
check() {  # check WHAT COMMAND...: PASS when COMMAND succeeds, else FAIL
  local what=$1; shift
  if "$@"; then pass "$what"; else fail "$what"; fi
}
abort() { fail "$*"; log "cannot go on"; finish; }
finish() {
  log "$(grep -c '^PASS' "$out/checks.txt") checks passed, $failures failed"
  journalctl -b --no-pager -o short-monotonic > "$out/journal.txt" 2>&1
  [ "$failures" -eq 0 ]
  exit $?
}

uptime_s() { cut -d' ' -f1 /proc/uptime; }
later_than() { awk -v t="$(uptime_s)" -v d="$1" 'BEGIN { exit !(t > d) }'; }
wait_for() {  # wait_for SECONDS COMMAND...: until COMMAND succeeds (0), or 1 after SECONDS
  local deadline
  deadline=$(awk -v t="$(uptime_s)" -v s="$1" 'BEGIN { print t + s }')
  shift
  until "$@"; do later_than "$deadline" && return 1; done
  return 0
}

prop() { systemctl show -P "$2" "$1"; }  # prop UNIT PROPERTY: its value
prop_is() { [ "$(prop "$1" "$2")" = "$3" ]; }  # prop_is UNIT PROPERTY VALUE
unit_failed_for_good() {  # the unit ended failed with exit status 2 and is not restarting
  prop_is "$1" ActiveState failed && prop_is "$1" Result exit-code && prop_is "$1" ExecMainStatus 2 &&
    prop_is "$1" NRestarts 0
}
status_says() {  # status_says UNIT TEXT: `systemctl status UNIT` shows TEXT (kept in $out/status-UNIT.txt)
  systemctl status --no-pager -l -n 20 "$1" > "$out/status-$1.txt" 2>&1
  grep -qF -- "$2" "$out/status-$1.txt"
}
journal_has() {  # journal_has UNIT TEXT: the unit's journal of this boot holds TEXT
  journalctl -b -u "$1" --no-pager -o cat | grep -qF -- "$2"
}
main_pid() { prop "$1" MainPID; }

# The arm, through armctl as an operator runs it. $armctl_key: the --set that gives armctl a key, or empty.
armctl_key=()
cfg=/etc/lcm-arm/arm1.toml
arm() { armctl --config "$cfg" "${armctl_key[@]}" "$@"; }
watch_line() { arm watch --count 1 2>/dev/null | tail -n 1; }  # one line of state and status
watch_shows() { watch_line | tee "$out/watch-last.txt" | grep -qF -- "$1"; }
move_joints() {  # move_joints LOG Q1 Q2 Q3 (degrees): armctl's move-joints reached the target
  local log_file=$1; shift
  arm move-joints "$@" --timeout 120 >> "$out/$log_file" 2>&1
}
