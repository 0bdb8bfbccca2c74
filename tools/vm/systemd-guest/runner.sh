#!/bin/bash
# The ExecStart of lcm-arm-vm-test.service in the run-in-systemd-vm.sh guest: runs /test.sh once the system is
# up, stops it 8 s before the host's --timeout, reports on ttyS1 (the host's results file) and powers off.
read -r ready _ </proc/uptime
echo "VM-READY uptime=${ready}s kernel=$(uname -r) $(systemctl --version | head -n 1) state=$(systemctl is-system-running)"
read -r host_timeout </etc/vm/timeout
budget=$((host_timeout - ${ready%.*} - 8))
cd / || exit 125
/test.sh </dev/null 2>&1 &
test_pid=$!
watchdog=""
if [ "$budget" -ge 1 ]; then
  (sleep "$budget"; : >/run/vm-timed-out; kill -TERM "$test_pid"; sleep 2; kill -KILL "$test_pid") 2>/dev/null &
  watchdog=$!
fi
wait "$test_pid"
status=$?
[ -z "$watchdog" ] || kill "$watchdog" 2>/dev/null
read -r end _ </proc/uptime
timed_out=no
if [ -e /run/vm-timed-out ]; then
  echo "vm: the script ran out of time (the --timeout less the boot and a margin of 8 s); killed it"
  status=124
  timed_out=yes
fi
sync
{
  echo "VM-READY-UPTIME=$ready"
  echo "VM-END-UPTIME=$end"
  echo "VM-SCRIPT-TIMED-OUT=$timed_out"
  echo "VM-EXIT-STATUS=$status"
} >/dev/ttyS1
echo "VM-EXIT-STATUS=$status"
systemctl poweroff --no-block
