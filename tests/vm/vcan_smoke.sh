#!/usr/bin/env bash
# vm.vcan_smoke: proves the VM harness (tools/vm/run-in-vm.sh) works before the real VM tests rely on it.
# In the guest: vcan0 exists and is up; candump sees what cansend sends (data, RTR, extended, CAN FD); a host
# binary passed with --bin runs there with the libraries ldd found for it; LCM's UDP multicast works on
# loopback (lcm-logplayer publishes, lcm-logger records); tools/vcan.sh manages a second interface. On the
# host: the guest's /out came back with the frames, and the guest's exit status is passed through.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
run_in_vm=$root/tools/vm/run-in-vm.sh

fail() { echo "vcan_smoke: FAIL: $*" >&2; exit 1; }

# The packages are installed by tools/test.sh (tools/vm/install-deps.sh), never from inside ctest: apt needs
# root and the network, takes minutes, and would race between tests running in parallel.
"$root/tools/vm/install-deps.sh" --check ||
  fail "the VM packages are missing; run tools/vm/install-deps.sh as root"

for t in lcm-gen lcm-logger lcm-logplayer; do
  command -v "$t" >/dev/null || fail "$t not found on the host (Debian package liblcm-bin)"
done

work=$(mktemp -d "${TMPDIR:-/tmp}/vcan_smoke.XXXXXX")
trap 'rm -rf "$work"' EXIT

# An LCM log with three events on channel ARM_SMOKE, for lcm-logplayer to publish in the guest, and a fourth
# half a second later: lcm-logger flushes its file only when an event arrives past --flush-interval since its last
# flush, so under a loaded emulation hello-2, received within a millisecond of hello-1, would wait in its buffer for
# the next event. The fourth is that event.
# Event layout (big-endian): sync 0xEDA1DA01, int64 event number, int64 utime, int32 channel length,
# int32 data length, channel, data.
be32() { printf '%b' "$(printf '\\x%02x' $(($1 >> 24 & 255)) $(($1 >> 16 & 255)) $(($1 >> 8 & 255)) $(($1 & 255)))"; }
be64() { be32 $(($1 >> 32)); be32 $(($1 & 0xffffffff)); }
lcm_event() {  # lcm_event NUMBER UTIME CHANNEL DATA
  printf '\xed\xa1\xda\x01'; be64 "$1"; be64 "$2"; be32 "${#3}"; be32 "${#4}"; printf '%s%s' "$3" "$4"
}
{
  lcm_event 0 1000000 ARM_SMOKE "hello-0"
  lcm_event 1 1010000 ARM_SMOKE "hello-1"
  lcm_event 2 1020000 ARM_SMOKE "hello-2"
  lcm_event 3 1520000 ARM_SMOKE "flush"
} > "$work/smoke.lcmlog"

cat > "$work/guest.sh" <<'GUEST'
#!/bin/sh
set -eu
out=/out
. /usr/local/lib/lcm-arm/guest_helpers.sh  # log, fail, wait_until (no sleeps: deadlines on /proc/uptime)

echo "== vcan0"
ip -d link show vcan0
ip -d -o link show vcan0 | grep -qw vcan || fail "vcan0 is not a vcan interface"
ip -o link show vcan0 | grep -qE '<([^>]*,)?UP(,[^>]*)?>' || fail "vcan0 is not UP"

echo "== candump / cansend"
candump -L vcan0 > /out/dump.log &
dump=$!
# send only once candump's raw socket is bound, else the first frames are lost
candump_bound() { grep -q 'vcan0 .* raw' /proc/net/can/rcvlist_all 2>/dev/null; }
wait_until 10 "candump binds to vcan0" candump_bound
cansend vcan0 06E#0000C03F          # 1.5f, little-endian
cansend vcan0 063#R                 # remote request
cansend vcan0 1F334455#1122334455667788  # extended id
cansend vcan0 123##1DEADBEEF        # CAN FD, flags 1 (bit rate switch)
dumped() { [ "$(wc -l < /out/dump.log)" -ge "$1" ]; }  # candump flushes each frame
wait_until 10 "candump writes the 4 frames (dump.log)" dumped 4
kill "$dump"
wait "$dump" || true
cat /out/dump.log
# (the kernel adds CANFD_FDF, 0x4, to the flags of a received CAN FD frame: 1 comes back as 5)
for f in '06E#0000C03F' '063#R' '1F334455#1122334455667788' '123##[15]DEADBEEF'; do
  grep -q "vcan0 $f\$" /out/dump.log || fail "candump did not see $f"
done

echo "== host binary with its libraries"
/usr/local/bin/lcm-gen --help > /out/lcm-gen-help.txt 2>&1 || fail "lcm-gen --help failed: $(cat /out/lcm-gen-help.txt)"
grep -q 'lcm-gen' /out/lcm-gen-help.txt || fail "unexpected lcm-gen --help output"
head -n 2 /out/lcm-gen-help.txt

echo "== LCM UDP multicast on loopback"
ip route show 224.0.0.0/4
# It flushes its file after writing an event received more than --flush-interval after the last flush. Played at
# normal speed (-s 1), the 3 events are sent at least 10 ms apart (their log times), and LCM stamps each with its
# arrival time (SO_TIMESTAMP): with a 1 ms interval each is flushed once written, and the file shows all 3.
lcm-logger --flush-interval=1 -f /out/lcm.log > /out/lcm-logger.log 2>&1 &
logger=$!
# It records every message once it has subscribed. It opens its file, joins 239.255.76.67 (LCM's default
# group, 434CFFEF in /proc/net/igmp), subscribes and only then enters its main loop, where its main thread
# waits in poll(2): syscall 7 in /proc/PID/syscall (x86-64). LCM's self-test before that waits in pselect6, 270.
logger_subscribed() {
  kill -0 "$logger" 2>/dev/null || fail "lcm-logger exited: $(cat /out/lcm-logger.log)"
  [ -e /out/lcm.log ] && grep -q 434CFFEF /proc/net/igmp && [ "$(cut -d' ' -f1 "/proc/$logger/syscall")" = 7 ]
}
wait_until 20 "lcm-logger subscribes (lcm-logger.log)" logger_subscribed
lcm-logplayer -s 1 /data/smoke.lcmlog
recorded() { [ "$(grep -ao 'hello-[0-9]' /out/lcm.log | sort -u | wc -l)" -ge 3 ]; }
wait_until 20 "lcm-logger records the 3 messages lcm-logplayer published" recorded
kill -INT "$logger"
wait "$logger" || true
echo "lcm-logger recorded the 3 messages lcm-logplayer published"

echo "== tools/vcan.sh"
/opt/vcan.sh up vcan1
/opt/vcan.sh status vcan1 > /dev/null || fail "vcan.sh status vcan1 after up"
/opt/vcan.sh down vcan1
if /opt/vcan.sh status vcan1 > /dev/null; then fail "vcan.sh status vcan1 after down"; fi

echo "guest: all checks passed"
exit 3   # a distinctive status: the host checks that it is passed through
GUEST

out=$work/out
rc=0
"$run_in_vm" --timeout 150 \
  --bin "$(command -v lcm-gen)" --bin "$(command -v lcm-logger)" --bin "$(command -v lcm-logplayer)" \
  --file "$work/smoke.lcmlog:/data/smoke.lcmlog" --file "$root/tools/vcan.sh:/opt/vcan.sh" \
  --file "$here/guest_helpers.sh:/usr/local/lib/lcm-arm/guest_helpers.sh" \
  --out "$out" "$work/guest.sh" || rc=$?

[ "$rc" -ne 124 ] || fail "the VM timed out"
[ "$rc" -ne 125 ] || fail "the VM did not come up (see the messages above)"
[ "$rc" -eq 3 ] || fail "the guest script failed (exit status $rc; see its output above)"
[ -s "$out/console.log" ] || fail "no console.log in --out"
grep -q '^guest: all checks passed$' "$out/console.log" || fail "console.log lacks the guest's last line"
[ -f "$out/dump.log" ] || fail "dump.log did not come back from the guest's /out"
grep -q 'vcan0 06E#0000C03F$' "$out/dump.log" || fail "dump.log lacks 'vcan0 06E#0000C03F': $(cat "$out/dump.log")"
[ "$(wc -l < "$out/dump.log")" -eq 4 ] || fail "dump.log should hold exactly 4 frames: $(cat "$out/dump.log")"
[ "$(grep -ao 'hello-[0-9]' "$out/lcm.log" | sort -u | wc -l)" -eq 3 ] || fail "lcm.log lacks the 3 LCM messages"
echo "vcan_smoke: PASS"
