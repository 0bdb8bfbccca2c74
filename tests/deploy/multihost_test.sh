#!/usr/bin/env bash
# Three hosts on one Ethernet segment: network namespaces joined by a Linux bridge. arm-pc runs the
# plant (lockstep) and control-pc the controller, each started by tools/launch.sh from the shipped
# deploy/two-machines.toml; operator-pc runs armctl. LCM crosses the bridge as ttl=1 multicast.
#   multihost_test.sh BUILD_DIR
set -euo pipefail
build=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
[ "$(id -u)" -eq 0 ] || skip "needs root to create network namespaces"
command -v ip >/dev/null || skip "needs iproute2's ip"

tag="lcmarm$$"  # unique per run, so parallel runs do not clash
hosts=(arm ctl op)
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

echo "== armctl doctor on each host"
for h in "${hosts[@]}"; do
  on "$h" "$build/tools/armctl" doctor --lcm-url "$url" >"$work/doctor-$h.txt" || { cat "$work/doctor-$h.txt"; fail "doctor fails on $h"; }
  grep -q "^OK    multicast route  239.255.76.67 routes through eth0; ttl=1" "$work/doctor-$h.txt" || fail "doctor on $h: route"
done
cat "$work/doctor-op.txt"

echo "== arm-pc: the plant; control-pc: the controller (tools/launch.sh deploy/two-machines.toml)"
for pair in arm:arm-pc:plant=--lockstep ctl:control-pc:; do
  IFS=: read -r h name arg <<<"$pair"
  extra=()
  [ -z "$arg" ] || extra=(--arg "$arg")
  # ip netns exec, not the function on(): $! must be launch.sh itself, for the SIGTERM below.
  ip netns exec "$tag-$h" "$root/tools/launch.sh" "$root/deploy/two-machines.toml" --host "$name" --lcm-url "$url" \
    --bin-dir "$build" "${extra[@]}" >"$work/launch-$h.log" 2>&1 &
  launchers+=($!)
done
armctl=("$build/tools/armctl" --lcm-url "$url")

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
echo "== operator-pc: the arm still holds the first target"
on op "${armctl[@]}" watch --count 1 | tee "$work/watch.txt"
grep -q "holding  tool (0.3000, 0.1000, 30.00 deg)" "$work/watch.txt" || fail "watch from operator-pc does not show the pose held"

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
