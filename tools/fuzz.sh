#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz: one per LCM type, one for the bridge's CAN receive path) with clang,
# ASan and UBSan into build-asan/ (the build tools/sanitize.sh tests: after it, nothing is left to build), and
# runs each for ARM_FUZZ_SECONDS (default 60) s, ARM_FUZZ_JOBS (default 2) at a time, starting from the
# committed corpus tests/fuzz/corpus/<target>/ (never written to: what a run finds goes to
# build-asan/fuzz-run/<target>/corpus). Exits non-zero on any crash, leak, timeout or failed invariant, and
# prints the input that caused it; rerun it with build-asan/tests/fuzz/fuzz_<target> INPUT.
#   tools/fuzz.sh [TARGET...]     e.g. tools/fuzz.sh bridge_can lcm_joint_state_t
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=tools/deps.sh
source "$root/tools/deps.sh"
arm_install_deps

seconds=${ARM_FUZZ_SECONDS:-60}
jobs=${ARM_FUZZ_JOBS:-2}
build="$root/build-asan"
corpus="$root/tests/fuzz/corpus"
arm_sanitizer_build "$root" fuzz_targets

if [ $# -gt 0 ]; then
  targets=("$@")
else
  targets=()
  for dir in "$corpus"/*/; do targets+=("$(basename "$dir")"); done
fi
work="$build/fuzz-run"
rm -rf "$work"
mkdir -p "$work"
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}

# bridge_can creates an LCM memq:// bus per input, whose glib keeps a few allocations for the process's life:
# libFuzzer would then run a full leak scan after every input (3 inputs a second instead of hundreds). Its
# leaks are still checked once, when the run ends.
declare -A extra_flags=([bridge_can]="-detect_leaks=0")

run_target() {  # run_target NAME: exit status of the fuzzer
  local name=$1 dir="$work/$1"
  mkdir -p "$dir/corpus" "$dir/crashes"
  # shellcheck disable=SC2086
  "$build/tests/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    ${extra_flags[$name]:-} -artifact_prefix="$dir/crashes/" "$dir/corpus" "$corpus/$name" > "$dir/log" 2>&1
}

echo "fuzzing ${#targets[@]} targets for $seconds s each, $jobs at a time"
start=$(date +%s)
running=0
for name in "${targets[@]}"; do
  [ -d "$corpus/$name" ] || { echo "no corpus for '$name' in tests/fuzz/corpus"; exit 2; }
  ( run_target "$name"; echo $? > "$work/$name/status" ) &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait

failed=0
for name in "${targets[@]}"; do
  dir="$work/$name"
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log")
  cov=$(grep -o 'cov: [0-9]*' "$dir/log" | tail -1 || true)
  status=$(cat "$dir/status" 2>/dev/null || echo "?")
  crashes=$(find "$dir/crashes" -type f | head -5)
  if [ "$status" = 0 ] && [ -z "$crashes" ]; then
    printf '%-26s ok      %10s runs, %s\n' "$name" "${runs:-?}" "${cov:-cov: ?}"
  else
    failed=$((failed + 1))
    printf '%-26s FAILED  (exit %s)\n' "$name" "$status"
    grep -E 'ERROR|invariant failed|SUMMARY|^    #[0-9] ' "$dir/log" | head -20 || true
    for input in $crashes; do echo "  crash input: $input"; done
    echo "  log: $dir/log"
  fi
done
echo "fuzzing took $(( $(date +%s) - start )) s"
passed=$(( ${#targets[@]} - failed ))
echo "fuzz: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
