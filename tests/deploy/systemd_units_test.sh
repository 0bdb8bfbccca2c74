#!/usr/bin/env bash
# The unit templates of deploy/systemd: systemd-analyze verify accepts each without a word (it only
# warns, exit 0, on a setting it cannot parse, so any output fails here), each keeps the settings an
# operator relies on, and each ExecStart line, run as written, starts the real process, which stops
# with status 0 on SIGTERM (so a clean stop never counts as a failure for Restart=on-failure).
#   systemd_units_test.sh UNITS_DIR BUILD_DIR
set -euo pipefail
units=$1
build=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
command -v systemd-analyze >/dev/null || skip "systemd-analyze is missing (Debian package systemd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
port=$((7886 + ${ARM_TEST_PORT_OFFSET:-0}))

for p in plant controller bridge; do
  unit="$units/arm-$p@.service"
  [ -f "$unit" ] || fail "no $unit"
  for setting in "Restart=on-failure" "RestartPreventExitStatus=2" "StartLimitBurst=" "LimitRTPRIO=" \
                 "LimitMEMLOCK=infinity" "User=lcm-arm" "EnvironmentFile=-/etc/lcm-arm/%i.env" \
                 "ExecStart=/usr/local/bin/arm-$p --config /etc/lcm-arm/%i.toml --realtime-mode auto \$ARM_ARGS"; do
    grep -qxF -- "$setting" "$unit" || grep -q "^${setting//\$/\\\$}" "$unit" || fail "arm-$p@.service lacks $setting"
  done
  grep -q '^CPUSchedulingPolicy=' "$unit" && fail "arm-$p@.service sets CPUSchedulingPolicy: it would make every thread real time, the log writer too"
  # verify needs the binary that ExecStart names: point it at this build.
  sed "s#/usr/local/bin/arm-$p#$build/$p/arm-$p#" "$unit" >"$work/arm-$p@.service"
  out=$(cd "$work" && systemd-analyze verify --man=no "arm-$p@arm1.service" 2>&1) || fail "verify arm-$p@: $out"
  [ -z "$out" ] || fail "systemd-analyze verify arm-$p@.service: $out"
  echo "verified arm-$p@.service"
done

# logged FILE TEXT PID SECONDS: true once FILE has a line holding TEXT; false if process PID ends first, or after
# SECONDS. tail -f follows the file with inotify, so nothing sleeps; its --pid makes it end with the process.
logged() {
  local fd follower line
  exec {fd}< <(exec timeout "$4" tail -n +1 -f --pid="$3" "$1")
  follower=$!
  while IFS= read -r -u "$fd" line; do
    if [[ $line == *"$2"* ]]; then
      kill "$follower" 2>/dev/null
      exec {fd}<&-
      return 0
    fi
  done
  exec {fd}<&-
  return 1
}

# ExecStart as systemd would run it for instance "test", with this checkout's config in place of
# /etc/lcm-arm/test.toml, ARM_ARGS giving a private LCM URL and the process's own ARM_PLANT_ARGS (or ...) unset.
for p in plant controller; do
  line=$(sed -n 's/^ExecStart=//p' "$units/arm-$p@.service")
  line=${line//\/usr\/local\/bin\/arm-$p/$build/$p/arm-$p}
  line=${line//\/etc\/lcm-arm\/%i.toml/$root/config/arm.toml}
  ARM_ARGS="--lcm-url udpm://239.255.76.67:$port?ttl=0"
  line=${line//\$ARM_ARGS/$ARM_ARGS}
  process_args="\$ARM_$(echo "$p" | tr a-z A-Z)_ARGS"  # this process's own variable, unset here: nothing
  [[ "$line" == *"$process_args"* ]] || fail "arm-$p@.service's ExecStart lacks $process_args"
  line=${line//$process_args/}
  read -r -a cmd <<<"$line"
  "${cmd[@]}" >"$work/$p.log" 2>&1 &
  pid=$!
  logged "$work/$p.log" "listening on" "$pid" 60 ||
    { cat "$work/$p.log"; fail "arm-$p did not start from its ExecStart line"; }
  kill -TERM "$pid"
  status=0
  wait "$pid" || status=$?
  [ "$status" -eq 0 ] || { cat "$work/$p.log"; fail "arm-$p exited $status on SIGTERM, expected 0"; }
  echo "arm-$p from its ExecStart line: started, and exited 0 on SIGTERM"
done

# Under a unit stderr is the journal, which JOURNAL_STREAM names (device:inode): what stops a process (here a missing
# config, refused by the command line) is filed as an error, <3> on each line, as its log lines are at their levels.
# A file stands in for the journal's stream.
journal="$work/journal-stream"
: >"$journal"
status=0
JOURNAL_STREAM=$(stat -c '%d:%i' "$journal") "$build/controller/arm-controller" --config "$work/missing.toml" \
  >/dev/null 2>>"$journal" || status=$?
[ "$status" -eq 2 ] || fail "arm-controller with a missing config exited $status, expected 2"
grep -q '^<3>--config: File does not exist: .*missing.toml' "$journal" || fail "not filed as an error in the journal: $(cat "$journal")"
: >"$journal.other"
JOURNAL_STREAM=$(stat -c '%d:%i' "$journal") "$build/controller/arm-controller" --config "$work/missing.toml" \
  >/dev/null 2>>"$journal.other" || true
grep -q '^--config: File does not exist' "$journal.other" || fail "a stderr that is not the journal got a priority: $(cat "$journal.other")"
echo "a fatal error into the journal: $(head -c 60 "$journal")"
echo "PASS"
