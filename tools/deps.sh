#!/usr/bin/env bash
# Installs the Debian packages lcm-arm needs to build, test and run, if any are missing.
# Sourced by tools/test.sh and tools/demo.sh; run it alone to prepare a machine.
set -euo pipefail

ARM_PACKAGES=(
  cmake g++ make pkg-config
  liblcm-dev liblcm-bin liblcm-java libglib2.0-dev   # LCM 1.3.1; its pkg-config file needs glib
  libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev                                    # Google Benchmark: bench/ micro-benchmarks
  libboost-dev                                        # Boost.Beast (header-only): arm-view's HTTP and WebSocket server
  libsodium-dev                                       # crypto_auth: the MACs of signed messages (security.key_file)
  default-jdk-headless                                # javac/jar for the LCM types jar (lcm-spy)
  libjchart2d-java                                    # lcm-spy's charts (tools/lcm-spy.sh)
  xvfb                                                # X server in memory: the lcm-spy tests run it headless
  gnuplot-nox                                         # armctl plot draws its PNG with gnuplot
  python3
  iproute2                                            # ip: armctl doctor's route and CAN checks, the network-namespace tests
  systemd                                             # systemd-analyze verify checks deploy/systemd
  clang libclang-rt-14-dev                            # tools/fuzz.sh: libFuzzer with ASan and UBSan
  ccache                                              # rebuilds, and the same sources in test/demo/CI, from cache
  strace                                              # the syscall-count test: system calls per tick, counted
)

# The browser test (tests/browser): Debian's chromium and Node.js; npm ci then brings playwright-core.
ARM_BROWSER_PACKAGES=(chromium nodejs)

arm_missing_packages() {  # arm_missing_packages PACKAGE...: those not installed
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  echo "${missing[@]:-}"
}

arm_install_packages() {  # arm_install_packages PACKAGE...: installs those missing, with apt-get
  local missing start=$SECONDS
  missing=$(arm_missing_packages "$@")
  [ -z "$missing" ] && return 0
  echo "lcm-arm: installing Debian packages: $missing"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "lcm-arm: need root or sudo to install: $missing" >&2; return 1; }
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  # shellcheck disable=SC2086
  $sudo apt-get update -qq
  # shellcheck disable=SC2086
  $sudo apt-get install -y -qq --no-install-recommends $missing
  echo "lcm-arm: packages installed in $((SECONDS - start)) s"
}

arm_install_deps() { arm_install_packages "${ARM_PACKAGES[@]}"; }

# arm_install_browser_deps ROOT: chromium and Node.js from Debian, then tests/browser's npm packages, exactly as
# package-lock.json pins them, unless they already are (a stamp holds the lock's checksum). Node.js from another
# source brings its own npm; Debian's comes as a package. If npm fails, only the browser test fails, saying so.
arm_install_browser_deps() {
  local dir=$1/tests/browser
  arm_install_packages "${ARM_BROWSER_PACKAGES[@]}"
  command -v npm >/dev/null || arm_install_packages npm
  local lock stamp="$dir/node_modules/.lcm-arm-lock"
  lock=$(sha256sum "$dir/package-lock.json" | cut -d' ' -f1)
  [ "$(cat "$stamp" 2>/dev/null)" = "$lock" ] && return 0
  if (cd "$dir" && npm ci --no-audit --no-fund --prefer-offline --loglevel=error >/dev/null); then
    echo "$lock" >"$stamp"
  else
    echo "lcm-arm: npm ci in tests/browser failed: the browser test will fail" >&2
  fi
}

# cmake arguments every build shares: ccache as the compiler launcher when it is installed.
arm_cmake_launcher() {
  if command -v ccache >/dev/null; then echo "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"; fi
}

# arm_progress LOG: reads a build's output, keeps all of it in LOG, and prints a line per target built
# ("[ 42%] arm-plant"), so that a long first build shows where it is; an up-to-date build prints nothing.
arm_progress() {
  local log=$1
  tee -a "$log" | awk '
    /^\[ *[0-9]+%\] Built target / { pct = $0; sub(/\].*/, "]", pct); if (work) print "  " pct " " $NF; work = 0; fflush() }
    /^\[ *[0-9]+%\] (Building|Linking|Generating)/ { work = 1 }'
}

# arm_cmake_build BUILD_DIR LABEL CMAKE_ARGS... -- [TARGET...]: configure and build, each phase with its time,
# the build's progress by target, and on a failure the end of the log with its path. Quiet when up to date.
arm_cmake_build() {
  local build=$1 label=$2
  shift 2
  local args=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do args+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  local targets=()
  [ $# -gt 0 ] && targets=(--target "$@")
  mkdir -p "$build"
  local log="$build/build.log" start=$SECONDS status=0
  : >"$log"
  # ccache hashes paths relative to the checkout, so another clone on this machine (CI's) hits the same cache.
  local source_root
  source_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$source_root} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
  # shellcheck disable=SC2046
  cmake "${args[@]}" -B "$build" $(arm_cmake_launcher) >>"$log" 2>&1 || status=$?
  if [ "$status" -ne 0 ]; then
    echo "lcm-arm: configuring $label failed; the end of $log:" >&2
    tail -n 30 "$log" >&2
    return "$status"
  fi
  local configured=$((SECONDS - start))
  # pipefail: the pipeline fails with cmake's status, the filter's being 0.
  if cmake --build "$build" -j "$(nproc)" "${targets[@]}" 2>&1 | arm_progress "$log"; then status=0; else status=$?; fi
  if [ "$status" -ne 0 ]; then
    echo "lcm-arm: building $label failed; the end of $log:" >&2
    grep -E -m 20 'error|Error' "$log" >&2 || true
    tail -n 30 "$log" >&2
    return "$status"
  fi
  local built=$((SECONDS - start - configured))
  if [ "$built" -gt 10 ]; then echo "lcm-arm: $label configured in $configured s, built in $built s (log: $log)"; fi
}

arm_build() {  # arm_build ROOT [TARGET...]: configure and build into ROOT/build
  local root=$1
  shift
  # -g1: line tables, enough for backtraces and perf; full -g costs a third of the build's time. Unity builds
  # (each target's sources compiled eight to a file) parse the heavy headers once per eight files, and save
  # another third. A build configured by hand in a directory of its own compiles file by file, and shows a
  # missing include that a unity build hides.
  arm_cmake_build "$root/build" "build/" -S "$root" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_UNITY_BUILD=ON -- "$@"
}

# arm_sanitizer_build ROOT [TARGET...]: the one ASan+UBSan build, ROOT/build-asan, that tools/sanitize.sh runs the
# tests from and tools/fuzz.sh fuzzes with. clang compiles it in about half GCC's time; ARM_FUZZ=ON adds the
# fuzz_<target> binaries, and libFuzzer's coverage hooks to the code they reach. -O1 -g1, as OSS-Fuzz builds.
arm_sanitizer_build() {
  local root=$1
  shift
  # A build-asan/ made with GCC (before clang built it) cannot switch compilers in place; ccache refills it.
  local cache="$root/build-asan/CMakeCache.txt"
  if [ -f "$cache" ] && ! grep -q '^CMAKE_CXX_COMPILER:.*clang' "$cache"; then rm -rf "$root/build-asan"; fi
  arm_cmake_build "$root/build-asan" "build-asan/" -S "$root" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_CXX_FLAGS="-O1 -g1" -DARM_FUZZ=ON -DBUILD_BENCHMARKS=OFF -DCMAKE_UNITY_BUILD=ON -- "$@"
}

if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  arm_install_deps
fi
