#!/usr/bin/env bash
# Four hosts on one Ethernet segment: network namespaces joined by a Linux bridge. arm-pc runs the
# plant (lockstep) and control-pc the controller, each started by tools/launch.sh from the shipped
# deploy/two-machines.toml with a key ([security] key_file); operator-pc runs armctl with the key.
# intruder-pc has no key: its targets, and the commands and states it forges, move nothing.
# LCM crosses the bridge as ttl=1 multicast.
#   multihost_test.sh BUILD_DIR
set -euo pipefail
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
[ "$(id -u)" -eq 0 ] || skip "needs root to create network namespaces"
command -v ip >/dev/null || skip "needs iproute2's ip"

tag="lcmarm$$"  # unique per run, so parallel runs do not clash
hosts=(arm ctl op intruder)
work=$(mktemp -d)
launchers=()
cleanup() {
  for pid in "${launchers[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${launchers[@]}"; do wait "$pid" 2>/dev/null || true; done
  for ns in "${hosts[@]/#/$tag-}" "$tag-br"; do ip netns del "$ns" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
ip netns add "$tag-br" 2>/dev/null || skip "cannot create a network namespace (ip netns add failed)"
ip -n "$tag-br" link add br0 type bridge mcast_snooping 0 || skip "no Linux bridge in this kernel"
ip -n "$tag-br" link set br0 up
i=0
for h in "${hosts[@]}"; do
  i=$((i + 1))
  ip netns add "$tag-$h"
  ip -n "$tag-br" link add "v-$h" type veth peer name eth0 netns "$tag-$h" || skip "no veth in this kernel"
  ip -n "$tag-br" link set "v-$h" master br0 up
  ip -n "$tag-$h" link set lo up
  ip -n "$tag-$h" addr add "192.0.2.$i/24" dev eth0  # TEST-NET-1: documentation addresses, never routed
  ip -n "$tag-$h" link set eth0 up
  ip -n "$tag-$h" route add 224.0.0.0/4 dev eth0   # the multicast route of docs/deploying.md
done
port=$((7884 + ${ARM_TEST_PORT_OFFSET:-0}))
url="udpm://239.255.76.67:$port?ttl=1"
on() { local h=$1; shift; ip netns exec "$tag-$h" "$@"; }

# One key for the arm's three hosts (the namespaces share this file system, as if it had been copied).
key="$work/arm.key"
"$build/tools/armctl" keygen "$key" >/dev/null
with_key=(--set "security.key_file = '$key'")

echo "== armctl doctor on each host"
for h in "${hosts[@]}"; do
  keyed=("${with_key[@]}")
  [ "$h" != intruder ] || keyed=()
  on "$h" "$build/tools/armctl" doctor --lcm-url "$url" "${keyed[@]}" >"$work/doctor-$h.txt" || { cat "$work/doctor-$h.txt"; fail "doctor fails on $h"; }
  grep -q "^OK    multicast route  239.255.76.67 routes through eth0; ttl=1" "$work/doctor-$h.txt" || fail "doctor on $h: route"
done
cat "$work/doctor-op.txt"
grep -q "^OK    authentication   signed messages with key" "$work/doctor-op.txt" || fail "doctor on op: the key"
grep -q "^WARN  authentication   unauthenticated (no security.key_file) and ttl=1" "$work/doctor-intruder.txt" ||
  { cat "$work/doctor-intruder.txt"; fail "doctor without a key at ttl=1 does not warn"; }

echo "== arm-pc: the plant; control-pc: the controller (tools/launch.sh deploy/two-machines.toml)"
for pair in arm:arm-pc:plant ctl:control-pc:controller; do
  IFS=: read -r h name process <<<"$pair"
  extra=(--arg "$process=--set" --arg "$process=security.key_file = '$key'")
  [ "$process" != plant ] || extra+=(--arg plant=--lockstep)
  # ip netns exec, not the function on(): $! must be launch.sh itself, for the SIGTERM below.
  ip netns exec "$tag-$h" "$root/tools/launch.sh" "$root/deploy/two-machines.toml" --host "$name" --lcm-url "$url" \
    --bin-dir "$build" "${extra[@]}" >"$work/launch-$h.log" 2>&1 &
  launchers+=($!)
done
armctl=("$build/tools/armctl" --lcm-url "$url" "${with_key[@]}")

echo "== operator-pc: armctl move 0.3 0.1 30 over ttl=1"
status=0
on op "${armctl[@]}" move 0.3 0.1 30 --timeout 60 >"$work/move.txt" 2>&1 || status=$?
cat "$work/move.txt"
[ "$status" -eq 0 ] || { cat "$work"/launch-*.log; fail "armctl move exited $status, expected 0 (reached)"; }
python3 - "$work/move.txt" <<'PY' || fail "the final pose is not the target"
import re, sys
m = re.search(r"^reached: tool x (\S+) m, y (\S+) m, alpha (\S+) deg", open(sys.argv[1]).read(), re.M)
x, y, alpha = (float(v) for v in m.groups())
print(f"final pose x {x} m, y {y} m, alpha {alpha} deg")
assert abs(x - 0.3) < 1e-3 and abs(y - 0.1) < 1e-3 and abs(alpha - 30) < 0.2
PY

echo "== operator-pc with ttl=0: its target never leaves the host: the controller never takes it"
status=0
on op "$build/tools/armctl" move 0.2 0.2 90 --lcm-url "udpm://239.255.76.67:$port?ttl=0" --timeout 2 \
  >"$work/ttl0.txt" 2>&1 || status=$?
cat "$work/ttl0.txt"
[ "$status" -eq 3 ] || fail "a ttl=0 target from another host: armctl exited $status, expected 3 (timeout)"
grep -q "not acknowledged\|timed out" "$work/ttl0.txt" || fail "armctl did not say it timed out"
echo "== intruder-pc, no key, ttl=1: its target reaches the controller, which rejects it unsigned"
status=0
on intruder "$build/tools/armctl" move 0.2 0.2 90 --lcm-url "$url" --timeout 2 >"$work/intruder.txt" 2>&1 || status=$?
cat "$work/intruder.txt"
[ "$status" -eq 3 ] || fail "an unsigned target from intruder-pc: armctl exited $status, expected 3 (never acknowledged)"
echo "== intruder-pc forges commands, targets, stops and states for 2 s"
on intruder "$build/tests/integration/bus_attacker" --lcm-url "$url" --forge --duration 2 ||
  fail "bus_attacker failed on intruder-pc"
echo "== operator-pc: the arm still holds the first target, and the controller counted the intruder"
on op "${armctl[@]}" watch --count 1 | tee "$work/watch.txt"
grep -q "holding  tool (0.3000, 0.1000, 30.00 deg)" "$work/watch.txt" || fail "watch from operator-pc does not show the pose held"
python3 - "$work/watch.txt" <<'PY' || fail "the controller did not count the intruder's messages by reason"
import re, sys
m = re.search(r"signed, key [0-9a-f]{8}, rejected (\d+) unsigned, (\d+) bad MAC", open(sys.argv[1]).read())
unsigned, bad_mac = int(m.group(1)), int(m.group(2))
print(f"the controller rejected {unsigned} unsigned and {bad_mac} bad-MAC messages")
assert unsigned > 0 and bad_mac > 0
PY

echo "== stopping both launchers (SIGTERM)"
for pid in "${launchers[@]}"; do kill -TERM "$pid"; done
for i in 0 1; do
  status=0
  wait "${launchers[$i]}" || status=$?
  cat "$work/launch-${hosts[$i]}.log" | grep -v "no command for more than" || true
  [ "$status" -eq 0 ] || fail "launch.sh on ${hosts[$i]} exited $status"
  grep -q "all stopped cleanly" "$work/launch-${hosts[$i]}.log" || fail "launch.sh on ${hosts[$i]} did not stop cleanly"
done
launchers=()
echo "PASS"
