#!/usr/bin/env bash
# tools/demo.sh with its output redirected to a file, as people run it in CI or under nohup: the file holds
# the whole run (every step's progress, its outcome and the summary), not only what was written last.
#   demo_output_test.sh BUILD_DIR [CONFIG_FILE] [PORT]
set -euo pipefail
build=$(cd "$1" && pwd)
root=$(cd "$(dirname "$0")/../.." && pwd)
fail() { echo "FAIL: $*"; [ -f "${log:-}" ] && { echo "--- $log:"; cat "$log"; }; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
log="$work/demo.log"
config=${2:-$root/config/arm.toml}
port=$((${3:-7887} + ${ARM_TEST_PORT_OFFSET:-0}))

# The run is real time: on a shared machine a process can be descheduled for tens of ms, which the default
# timeouts (50 ms, meant for the control loop) would take for a dead peer, and the loop_delay reflex (the plant's
# brakes, then the controller's latch until armctl recover) for a loop that cannot be trusted. Late states also make
# the lecture's law (made for no delay) overshoot: joint 3 passed its 4 rad/s limit by 0.5 % in CI and the
# joint_velocity reflex stopped the demo. So the loops run real time where the machine allows it (realtime.mode auto,
# what a user on a busy machine should do; docs/realtime.md), and the velocity limit gets a margin. This test is
# about the output; the reflexes are tested in tests/controller, tests/nodes and the VM.
bash "$root/tools/demo.sh" --bin "$build" --config "$config" --run-dir "$work/run" \
  --set controller.state_timeout_ms=1000 --set plant.command_timeout_ms=1000 \
  --set controller.reflexes.loop_delay_window_ticks=1000 --set controller.reflexes.loop_delay_late_states=999 \
  --set 'realtime.mode="auto"' --set 'arm.joint_velocity_limit_rad_s=[8.0, 8.0, 8.0]' \
  --lcm-url "udpm://239.255.76.67:$port?ttl=0" --view-listen 127.0.0.1:0 >"$log" 2>&1 </dev/null ||
  fail "the demo exited with $?"

# Every step's header, its progress and how it ended, in the order the demo runs them.
for header in "pose (0.30, 0.10) m, 30 deg, through IK" "pose (0.15, 0.25) m, 90 deg, through IK" \
              "pose (0.45, 0.00) m: beyond the reach" "joints (45, -60, 30) deg" \
              "pose (0.25, -0.15) m, -45 deg, elbow down" "pose (0.35, 0.05) m, 0 deg, nearest elbow"; do
  grep -qxF "== $header" "$log" || fail "no header '== $header'"
done
[ "$(grep -c '^accepted: ' "$log")" -eq 5 ] || fail "expected 5 'accepted:' lines, one per reachable step"
[ "$(grep -c '^reached: ' "$log")" -eq 5 ] || fail "expected 5 'reached:' lines"
[ "$(grep -c '^rejected: ' "$log")" -eq 1 ] || fail "expected 1 'rejected:' line"
[ "$(grep -c '^moving: ' "$log")" -ge 5 ] || fail "the progress lines are missing"
grep -q '^== summary$' "$log" || fail "no summary"
[ "$(grep -cE '  ok  ' "$log")" -eq 6 ] || fail "expected six steps 'ok' in the summary"
# The order survives too: the first step's outcome comes before the second step's header.
first=$(grep -n '^reached: ' "$log" | head -1 | cut -d: -f1)
second=$(grep -nxF '== pose (0.15, 0.25) m, 90 deg, through IK' "$log" | cut -d: -f1)
[ "$first" -lt "$second" ] || fail "the first step's outcome is not before the second step"
grep -q '^== the demo took [0-9]* s$' "$log" || fail "no closing line"
grep -qE '^== watch the arm live, and click to move it: open http://127\.0\.0\.1:[0-9]+/ in a browser$' "$log" ||
  fail "no URL of the live view"
grep -q 'arm-view: target ' "$work/run/view.log" && fail "the view sent a target nobody clicked"
grep -q 'arm-view: stopped' "$work/run/view.log" || fail "arm-view was not stopped cleanly"
[ -s "$work/run/run.png" ] && [ -s "$work/run/run.csv" ] || fail "no plot or CSV of the run"
grep -qE '^arm-sim: 6/6 moves as expected; .* [0-9]+x real time' "$log" || fail "no batch run of the same targets"
[ -s "$work/run/sim.lcm" ] || fail "no LCM log of the batch run"
echo "PASS: $(wc -l <"$log") lines, every step with its progress and outcome"
