#!/usr/bin/env bash
# package_test.sh DEB OUT_DIR: issue 32's test under a real systemd. Boots the systemd VM
# (tools/vm/run-in-systemd-vm.sh: this host's root, systemd as PID 1), where package_guest.sh installs DEB and runs
# its units through every step; then checks the guest's record (OUT_DIR/checks.txt) on the host: no check failed,
# and every step has its checks. The guest's console, journal, statuses and armctl logs are in OUT_DIR.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
[ $# -eq 2 ] || { echo "usage: package_test.sh DEB OUT_DIR" >&2; exit 2; }
deb=$1
out=$2
[ -f "$deb" ] || { echo "package_test.sh: no package $deb" >&2; exit 2; }
rm -rf "$out"
mkdir -p "$out"
start=$SECONDS
status=0
"$root/tools/vm/run-in-systemd-vm.sh" --timeout "${ARM_SYSTEMD_TIMEOUT:-1500}" --out "$out" --quiet \
  --file "$deb:/var/cache/lcm-arm-test/$(basename "$deb")" \
  --file "$here/guest_lib.sh:/usr/local/lib/lcm-arm-test/guest_lib.sh" \
  --file "$here/package_guest_keys.sh:/usr/local/lib/lcm-arm-test/package_guest_keys.sh" \
  --file "$here/package_guest_can.sh:/usr/local/lib/lcm-arm-test/package_guest_can.sh" \
  --file "$here/package_guest_lifecycle.sh:/usr/local/lib/lcm-arm-test/package_guest_lifecycle.sh" \
  "$here/package_guest.sh" 2> "$out/harness.log" || status=$?
cat "$out/harness.log" >&2
checks=$out/checks.txt
[ -f "$checks" ] || { echo "package_test.sh: the guest left no checks.txt (VM exit status $status)" >&2; exit 1; }
cat "$checks"
problems=()
grep -q '^FAIL' "$checks" && problems+=("$(grep -c '^FAIL' "$checks") checks failed")
# Each step of the issue's list has its checks (a scenario that stopped early has not).
for step in "installed: dpkg" "vcan0 is up" "armctl move-joints reaches" "SCHED_FIFO 80" "zero torque" \
            "NRestarts=1" "bumpless" "PRIORITY 4" "broken config: failed" "missing config: the status names the file" \
            "key with the wrong mode" "key with the wrong owner" "a signed move works" "an unsigned move is refused" \
            "rotation 3: a move signed with the old key is refused" "stop arm-plant@arm1: exit 0" \
            "a move through CAN" "stop arm-bridge@arm1: exit 0" "frames on vcan0" "upgrade: the edited conffile kept" \
            "remove: the configs kept" "purge: the shipped configs gone"; do
  grep -qF -- "$step" "$checks" || problems+=("no check of: $step")
done
[ "$status" -eq 0 ] || problems+=("the guest script exited $status")
echo "package_test.sh: $(grep -c '^PASS' "$checks") checks passed; run took $((SECONDS - start)) s;" \
  "$(grep -o 'systemd reached the script at [0-9.]*s' "$out/harness.log" || true)"
if [ ${#problems[@]} -gt 0 ]; then
  printf 'package_test.sh: %s\n' "${problems[@]}" >&2
  exit 1
fi
