#!/usr/bin/env bash
# armctl doctor in a fresh network namespace, where lo is down and there is no route: it fails and
# names the fix. The fixes it printed are then applied as printed, and it passes, LCM self test and all.
#   doctor_netns_test.sh ARMCTL
set -euo pipefail
armctl=$1
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
[ "$(id -u)" -eq 0 ] || skip "needs root to create network namespaces"
command -v ip >/dev/null || skip "needs iproute2's ip"
ns="lcmarm-doctor-$$"
ip netns add "$ns" 2>/dev/null || skip "cannot create a network namespace (ip netns add failed)"
work=$(mktemp -d)
trap 'ip netns del "$ns" 2>/dev/null || true; rm -rf "$work"' EXIT
url="udpm://239.255.76.67:$((7883 + ${ARM_TEST_PORT_OFFSET:-0}))?ttl=0"
doctor() { ip netns exec "$ns" "$armctl" doctor --lcm-url "$url" "$@"; }
status_of() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print({c["name"]: c["status"] for c in d["checks"]}[sys.argv[2]])' "$@"; }

echo "== a fresh namespace: lo down, no route"
status=0; doctor >"$work/before.txt" || status=$?
cat "$work/before.txt"
[ "$status" -eq 1 ] || fail "doctor exited $status, expected 1"
grep -q '^FAIL  multicast route  no route to 239.255.76.67 (the kernel: Network is unreachable)' "$work/before.txt" ||
  fail "no route failure, with the kernel's reason"
grep -q 'fix: sudo ip route add 224.0.0.0/4 dev lo$' "$work/before.txt" || fail "the route fix is missing"
grep -q '^FAIL  lcm self test' "$work/before.txt" || fail "the self test did not fail"
status=0; doctor --json >"$work/before.json" || status=$?
[ "$status" -eq 1 ] || fail "doctor --json exited $status, expected 1"
[ "$(status_of "$work/before.json" "multicast route")" = fail ] || fail "JSON: multicast route is not fail"

echo "== applying the fixes doctor printed for its failures"
python3 - "$work/before.json" >"$work/fixes" <<'PY'
import json, sys
seen = []
for check in json.load(open(sys.argv[1]))["checks"]:
    if check["status"] != "fail":
        continue
    for fix in check["fix"]:
        if not fix.startswith("#") and fix not in seen:
            seen.append(fix)
print("\n".join(seen))
PY
cat "$work/fixes"
grep -qx 'sudo ip link set lo up' "$work/fixes" || fail "lo up is not among the fixes"
while IFS= read -r fix; do
  ip netns exec "$ns" bash -c "${fix#sudo }" || fail "the fix '$fix' failed"
done <"$work/fixes"

echo "== after the fixes"
status=0; doctor >"$work/after.txt" || status=$?
cat "$work/after.txt"
[ "$status" -eq 0 ] || fail "doctor exited $status after the fixes, expected 0"
grep -q '^OK    multicast route  239.255.76.67 routes through lo' "$work/after.txt" || fail "route not OK"
grep -q '^OK    lcm self test    published and received' "$work/after.txt" || fail "self test not OK"

echo "== lo's MULTICAST flag, as LCM's guide asks"
grep -q 'fix: sudo ip link set lo multicast on$' "$work/after.txt" || fail "the lo multicast fix is missing"
ip netns exec "$ns" ip link set lo multicast on
doctor | tee "$work/multicast.txt"
grep -q '^OK    loopback         LCM multicast goes through lo: up, MULTICAST' "$work/multicast.txt" || fail "lo not OK"

echo "== ttl=1 through lo: other hosts would hear nothing"
status=0
ip netns exec "$ns" "$armctl" doctor --lcm-url "udpm://239.255.76.67:$((7883 + ${ARM_TEST_PORT_OFFSET:-0}))?ttl=1" \
  >"$work/ttl1.txt" || status=$?
cat "$work/ttl1.txt"
[ "$status" -eq 1 ] || fail "ttl=1 through lo: doctor exited $status, expected 1"
grep -q 'they will not hear this one' "$work/ttl1.txt" || fail "ttl=1 through lo not explained"

echo "== an ip that fails: doctor says what it printed, and the route only warns"
mkdir "$work/broken-ip"
printf '#!/bin/sh\necho "Cannot open netlink socket: Permission denied" >&2\nexit 1\n' >"$work/broken-ip/ip"
chmod +x "$work/broken-ip/ip"
ip netns exec "$ns" env PATH="$work/broken-ip:$PATH" "$armctl" doctor --lcm-url "$url" | tee "$work/broken-ip.txt"
grep -q '^WARN  multicast route  cannot ask the kernel for the route to 239.255.76.67: ip route get failed: Cannot open netlink socket: Permission denied$' \
  "$work/broken-ip.txt" || fail "a failing ip is not reported"

echo "== --can with no such interface"
status=0; doctor --can --set 'can.interface="vcan7"' --json >"$work/can.json" || status=$?
[ "$status" -eq 1 ] || fail "doctor --can exited $status, expected 1"
[ "$(status_of "$work/can.json" "can interface")" = fail ] || fail "JSON: can interface is not fail"
grep -q '"sudo ip link add dev vcan7 type vcan"' "$work/can.json" || fail "the vcan fix is missing"
echo "PASS"
