#!/usr/bin/env bash
# Builds lcm-arm into build/ and runs the whole test suite with ctest. Exits non-zero on any failure.
# On a fresh Debian 12 machine it first installs the packages it needs (tools/deps.sh, tools/vm/install-deps.sh),
# with chromium and the npm packages of the browser test (tests/browser).
# Extra arguments go to ctest, e.g. tools/test.sh -L vm (only the VM tests) or -LE vm (all but them).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=tools/deps.sh
source "$root/tools/deps.sh"

arm_install_deps
arm_install_browser_deps "$root"  # arm-view's page in a real browser
bash "$root/tools/vm/install-deps.sh"  # qemu and Debian's kernel: the CAN tests run in a VM with a real vcan0
arm_build "$root"
cd "$root/build"
ctest --output-on-failure --timeout 600 -j "$(nproc)" "$@"
