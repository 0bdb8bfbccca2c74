#!/usr/bin/env bash
# The main job: the simulated arm under LCM control. Builds lcm-arm (installing Debian packages on a
# fresh machine), starts arm-plant (real time, 1 kHz) and arm-controller, sends the arm through a few
# targets with armctl (pose targets through IK, a joint target, an elbow change and one unreachable
# pose), prints progress and a summary, and stops everything it started, also on Ctrl-C. lcm-logger
# records the whole run; at the end armctl draws it (run.png) and exports it (run.csv), and arm-sim runs
# the same targets again in batch, far faster than real time (config/demo-scenario.toml). arm-view draws the
# arm live in a browser at the URL it prints; in a terminal, the arm stays yours after the steps: click in
# the page to move it, Ctrl-C to end.
#
#   tools/demo.sh [--lcm-url URL] [--config FILE] [--set KEY=VALUE]... [--bin BUILD_DIR] [--run-dir DIR]
#                 [--view-listen ADDR:PORT] [--obstacle]
# --set overrides a config key in every process (as their own --set does);
# --obstacle puts a wall in the plant (the line y = 0, [plant.obstacle]) and runs the arm into it: the collision
#   reflex stops it, armctl recover clears it, and a move away from the wall follows (docs/safety.md, "Reflexes");
# --view-listen serves the live view there instead of 127.0.0.1:8080 (port 0: any free port);
# --bin runs the binaries of an existing build (tests do) instead of installing and building first;
# --run-dir puts the run's logs, recording, CSV and plot there instead of BUILD_DIR/demo-DATE.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=tools/deps.sh
source "$root/tools/deps.sh"

config="$root/config/arm.toml"
lcm_args=()
set_args=()
bin=""
run_dir=""
view_listen=127.0.0.1:8080
obstacle=0
while [ $# -gt 0 ]; do
  case "$1" in
    --lcm-url) lcm_args=(--lcm-url "$2"); shift 2 ;;
    --config) config=$2; shift 2 ;;
    --set) set_args+=(--set "$2"); shift 2 ;;
    --bin) bin=$(cd "$2" && pwd); shift 2 ;;
    --run-dir) run_dir=$2; shift 2 ;;
    --view-listen) view_listen=$2; shift 2 ;;
    --obstacle) obstacle=1; shift ;;
    -h|--help) sed -n '2,17s/^# \{0,1\}//p' "$0"; exit 0 ;;
    *) echo "demo.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done

start=$SECONDS
if [ -z "$bin" ]; then
  arm_install_deps
  echo "== building arm-plant, arm-controller, arm-view, armctl and arm-sim into build/"
  arm_build "$root" arm-plant arm-controller arm-view armctl arm-sim
  bin="$root/build"
fi
[ -n "$run_dir" ] || run_dir="$bin/demo-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$run_dir"
if [ "$obstacle" = 1 ]; then
  set_args+=(--set plant.obstacle.enabled=true --set 'plant.obstacle.point_m=[0.3, 0.0]'
             --set 'plant.obstacle.normal=[0.0, 1.0]')
fi
common=(--config "$config" "${lcm_args[@]}" "${set_args[@]}")
pids=()
cleanup() {
  trap - EXIT INT TERM
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  echo "== stopped arm-plant, arm-controller, arm-view and lcm-logger; their logs are in ${run_dir#"$root"/}/"
  echo "== the demo took $((SECONDS - start)) s"
}
trap cleanup EXIT
trap 'echo; echo "== interrupted"; exit 130' INT TERM

# The URL the processes use (--lcm-url, else the config's [lcm] url, else LCM_DEFAULT_URL), for lcm-logger.
url=$("$root/tools/lcm-spy.sh" --print-url --config "$config" "${lcm_args[@]}")
echo "== recording every message with lcm-logger into ${run_dir#"$root"/}/run.lcm"
lcm-logger ${url:+"--lcm-url=$url"} --quiet --force "$run_dir/run.lcm" >"$run_dir/lcm-logger.log" 2>&1 &
logger_pid=$!
pids+=("$logger_pid")

echo "== starting arm-plant (1 kHz, real time) and arm-controller"
"$bin/plant/arm-plant" "${common[@]}" >"$run_dir/plant.log" 2>&1 &
pids+=($!)
"$bin/controller/arm-controller" "${common[@]}" >"$run_dir/controller.log" 2>&1 &
pids+=($!)
"$bin/view/arm-view" "${common[@]}" --control --listen "$view_listen" >"$run_dir/view.log" 2>&1 &
view_pid=$!
pids+=("$view_pid")
sleep 0.5
for pid in "${pids[@]}"; do
  [ "$pid" = "$view_pid" ] || kill -0 "$pid" 2>/dev/null || { echo "a process did not start:"; cat "$run_dir"/*.log; exit 1; }
done
# The view is for watching: if it cannot start (its port is taken), the demo goes on without it.
view_url=""
for _ in $(seq 50); do
  view_url=$(grep -o 'serving http://[^ ]*' "$run_dir/view.log" | head -1 | cut -d' ' -f2 || true)
  [ -n "$view_url" ] || ! kill -0 "$view_pid" 2>/dev/null || { sleep 0.1; continue; }
  break
done
if [ -n "$view_url" ]; then
  echo "== watch the arm live, and click to move it: open $view_url in a browser"
else
  echo "== arm-view did not start, so there is no live view (try --view-listen 127.0.0.1:8081):"
  tail -n 3 "$run_dir/view.log"
fi

armctl=("$bin/tools/armctl" "${common[@]}")
summary=()
step() {  # step "description" expected(reached|rejected|reflex) armctl-args...
  local what=$1 expected=$2
  shift 2
  echo
  echo "== $what"
  local start end status=0 out log="$run_dir/step-$((${#summary[@]} + 1)).log"
  start=$(date +%s.%N)
  # tee writes to the inherited stdout: a copy to /dev/stderr would reopen (and truncate) a log file.
  "${armctl[@]}" "$@" --timeout 60 | tee "$log" || status=$?
  out=$(cat "$log")
  end=$(date +%s.%N)
  local result
  case $status in 0) result=reached ;; 1) result=rejected ;; 4) result=reflex ;; *) result="timeout/error ($status)" ;; esac
  local detail
  detail=$(grep -E '^(reached|rejected|reflex)' <<<"$out" | head -1 | sed -E 's/^reached: .*(error [^;]*);.*/\1/; s/^rejected: //')
  local mark="ok"
  [ "$result" = "$expected" ] || mark="UNEXPECTED"
  summary+=("$(printf '%-44s %-9s %6.2f s  %-10s %s' "$what" "$result" "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" "$mark" "$detail")")
}

if [ "$obstacle" = 1 ]; then
  step "pose (0.30, 0.10) m, 0 deg: above the wall" reached move 0.30 0.10 0
  step "pose (0.30, -0.10) m: through the wall at y = 0" reflex move 0.30 -0.10 0
  echo
  echo "== armctl recover: refused while the arm still moves or touches the wall"
  recovered=0
  for _ in 1 2 3 4 5 6 7 8 9 10; do
    if "${armctl[@]}" recover; then recovered=1; break; fi
    sleep 0.5
  done
  [ "$recovered" = 1 ] || summary+=("armctl recover                               refused UNEXPECTED")
  step "pose (0.25, 0.15) m, 20 deg: away from the wall" reached move 0.25 0.15 20
else
  step "pose (0.30, 0.10) m, 30 deg, through IK" reached move 0.30 0.10 30
  step "pose (0.15, 0.25) m, 90 deg, through IK" reached move 0.15 0.25 90
  step "pose (0.45, 0.00) m: beyond the reach" rejected move 0.45 0.00 0
  step "joints (45, -60, 30) deg" reached move-joints 45 -60 30
  step "pose (0.25, -0.15) m, -45 deg, elbow down" reached move 0.25 -0.15 -45 --elbow down
  step "pose (0.35, 0.05) m, 0 deg, nearest elbow" reached move 0.35 0.05 0 --elbow nearest
fi

echo
echo "== summary"
printf '%-44s %-9s %8s  %-10s %s\n' "target" "result" "time" "expected" "detail"
for line in "${summary[@]}"; do echo "$line"; done
echo
"${armctl[@]}" watch --count 1

echo
kill -INT "$logger_pid" 2>/dev/null || true
wait "$logger_pid" 2>/dev/null || true
echo "== the recorded run"
"${armctl[@]}" log2csv "$run_dir/run.lcm" -o "$run_dir/run.csv"
"${armctl[@]}" plot "$run_dir/run.lcm" -o "$run_dir/run.png" \
  --title "tools/demo.sh: arm-plant at 1 kHz in real time, six targets ($(basename "$config"))"
echo "   log:  ${run_dir#"$root"/}/run.lcm   (replay: lcm-logplayer ${run_dir#"$root"/}/run.lcm)"
echo "   plot: ${run_dir#"$root"/}/run.png"
echo "   csv:  ${run_dir#"$root"/}/run.csv"
if [ "$obstacle" = 0 ]; then  # the batch's targets do not avoid the wall
  echo
  echo "== the same targets in batch: arm-sim, the plant and the controller in one process on memq://, simulated time"
  "$bin/sim/arm-sim" --config "$config" "${set_args[@]}" --log-level warn --log "$run_dir/sim.lcm" \
    "$root/config/demo-scenario.toml"
fi
unexpected=$(printf '%s\n' "${summary[@]}" | grep -c UNEXPECTED || true)
[ "$unexpected" -eq 0 ] || { echo "== $unexpected step(s) did not end as expected"; exit 1; }
# In a terminal the arm stays under control for the operator's clicks; under CI or nohup the demo ends here.
if [ -n "$view_url" ] && [ -t 0 ] && [ -t 1 ] && [ -z "${CI:-}" ]; then
  echo
  echo "== the arm is still running: click in $view_url to move it; Ctrl-C ends the demo"
  trap 'echo; exit 0' INT TERM
  ended=""
  wait -n -p ended "${pids[@]:1}" 2>/dev/null || true  # not lcm-logger's: it was stopped above
  echo "== a process ended (pid $ended): stopping the demo; the logs are in ${run_dir#"$root"/}/"
fi
