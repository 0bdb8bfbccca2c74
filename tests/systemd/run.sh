#!/usr/bin/env bash
# run.sh BUILD_DIR: the test under a real systemd (issue 32), by hand: the package, then package_test.sh, whose
# evidence lands in BUILD_DIR/systemd-package.out. 5 to 14 minutes under software emulation, so not in CI: ctest
# registers it in a configuration of its own, run by `ctest -C systemd -L systemd` (docs/testing.md).
# The package: $ARM_SYSTEMD_DEB if set, else the one tools/package.sh builds (the path on its last line).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
[ $# -eq 1 ] || { echo "usage: run.sh BUILD_DIR" >&2; exit 2; }
build=$(cd "$1" && pwd)
deb=${ARM_SYSTEMD_DEB:-}
if [ -z "$deb" ]; then
  [ -x "$root/tools/package.sh" ] || { echo "run.sh: no tools/package.sh; set ARM_SYSTEMD_DEB to a package" >&2; exit 2; }
  deb=$("$root/tools/package.sh" | tail -n 1)
fi
exec "$here/package_test.sh" "$deb" "$build/systemd-package.out"
