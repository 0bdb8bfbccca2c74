#!/bin/busybox sh
# shellcheck shell=dash  # busybox ash; dash is the nearest shellcheck knows
# PID 1 of the run-in-vm.sh guest. The console is ttyS0; the results (status, /out) go to ttyS1, a file on the
# host, where kernel messages cannot get in between.
export PATH=/usr/local/bin:/usr/bin:/bin:/usr/sbin:/sbin
export HOME=/root TERM=dumb LANG=C.UTF-8
mount -t devtmpfs devtmpfs /dev 2>/dev/null
exec </dev/console >/dev/console 2>&1
stty -onlcr 2>/dev/null
mkdir -p /dev/pts /dev/shm
ln -sf /proc/self/fd /dev/fd  # for bash's <(...); devtmpfs has none of these links
ln -sf /proc/self/fd/0 /dev/stdin
ln -sf /proc/self/fd/1 /dev/stdout
ln -sf /proc/self/fd/2 /dev/stderr
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devpts devpts /dev/pts
mount -t tmpfs tmpfs /dev/shm
mount -t tmpfs tmpfs /tmp
mount -t tmpfs tmpfs /run
hostname vm
IP="busybox ip"  # starts much faster under TCG than iproute2's ip, which loads eight libraries

user_processes_left() {  # kernel threads have no executable; zombies neither
  for d in /proc/[0-9]*; do
    [ "$d" = /proc/1 ] || [ ! -e "$d/exe" ] || return 0
  done
  return 1
}

send_out() {  # write /out as a tar archive onto the virtio disk the host attached; print the outcome
  while read -r m; do
    [ -n "$m" ] && { insmod "$m" || { echo "insmod-failed:$m"; return; }; }
  done </etc/vm/out-modules
  # No wait: insmod probes the disk before it returns, and devtmpfs makes /dev/vda before the probe returns.
  [ -b /dev/vda ] || { echo "no-disk"; return; }
  if tar -C /out -cf /dev/vda . && sync; then echo ok; else echo "tar-failed"; fi
}

finish() {  # finish STATUS: stop stragglers, send /out, report the status on ttyS1, power off
  status=$1
  read -r end _ </proc/uptime
  timed_out=no
  if [ -e /run/vm-timed-out ]; then
    echo "vm: the script ran out of time (the --timeout less the boot and a margin of 8 s); killed it"
    status=124
    timed_out=yes
  fi
  if user_processes_left; then
    kill -TERM -1 2>/dev/null
    n=0
    while user_processes_left && [ $n -lt 20 ]; do sleep 0.05; n=$((n + 1)); done
    kill -KILL -1 2>/dev/null
  fi
  out=none
  [ -e /etc/vm/want-out ] && out=$(send_out)
  {
    echo "VM-READY-UPTIME=${ready:-}"
    echo "VM-END-UPTIME=$end"
    echo "VM-OUT=$out"
    echo "VM-SCRIPT-TIMED-OUT=$timed_out"
    echo "VM-EXIT-STATUS=$status"
  } >/dev/ttyS1
  echo "VM-EXIT-STATUS=$status"
  poweroff -f
  sleep 2
  reboot -f
}

setup_failed() {
  echo "vm: setup failed: $*"
  dmesg | tail -n 30
  finish 125
}

$IP link set lo up || setup_failed "ip link set lo up"
$IP link set lo multicast on || setup_failed "ip link set lo multicast on"
$IP route add 224.0.0.0/4 dev lo || setup_failed "ip route add 224.0.0.0/4 dev lo"
while read -r m; do
  [ -n "$m" ] && { insmod "$m" || setup_failed "insmod $m"; }
done </etc/vm/modules
$IP link add dev vcan0 type vcan || setup_failed "ip link add dev vcan0 type vcan"
$IP link set vcan0 up || setup_failed "ip link set vcan0 up"

read -r ready _ </proc/uptime
echo "VM-READY uptime=${ready}s kernel=$(uname -r)"
cd /
chmod 755 /test.sh
if [ "$(head -c 2 /test.sh)" = "#!" ]; then
  /test.sh </dev/null &
else
  /bin/sh /test.sh </dev/null &
fi
test_pid=$!
# A watchdog stops the script a little before the host's --timeout kills the VM, so that /out still comes back.
read -r host_timeout </etc/vm/timeout
budget=$((host_timeout - ${ready%.*} - 8))
watchdog=""
if [ "$budget" -ge 1 ]; then
  (sleep "$budget"; : >/run/vm-timed-out; kill -TERM "$test_pid"; sleep 2; kill -KILL "$test_pid") 2>/dev/null &
  watchdog=$!
fi
wait "$test_pid"
rc=$?
[ -z "$watchdog" ] || kill "$watchdog" 2>/dev/null
finish "$rc"
