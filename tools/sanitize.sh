#!/usr/bin/env bash
# Builds the whole suite with clang's AddressSanitizer and UndefinedBehaviorSanitizer (-fno-sanitize-recover=all)
# into build-asan/ (the build tools/fuzz.sh fuzzes with) and runs every test but the VM ones (they copy the
# binaries into a VM without the sanitizer runtimes' environment) and the allocation-counting and benchmark
# ones: the first report of either sanitizer stops the process and fails its test.
# Extra arguments go to ctest, e.g. tools/sanitize.sh -R bridge.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=tools/deps.sh
source "$root/tools/deps.sh"
arm_install_deps
arm_install_browser_deps "$root"  # the browser test drives the sanitized arm-view

build="$root/build-asan"
arm_sanitizer_build "$root"
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
cd "$build"
# Not the perf label either: the zero-allocation test replaces malloc itself, which ASan must own; nor the
# real-time tests (and the system-call count, which runs its processes so): mlockall would try to lock ASan's
# terabytes of shadow memory, so a sanitizer build refuses it (realtime.cpp), which those tests do not expect.
ctest --output-on-failure --timeout 600 -j "$(nproc)" -LE "vm|perf|bench" -E '^(Realtime|RealtimeAuto|SyscallCount)\.' "$@"
