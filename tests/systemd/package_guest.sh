#!/bin/bash
# Runs inside the systemd VM (tools/vm/run-in-systemd-vm.sh; systemd is PID 1): installs the lcm-arm package and
# runs its units as an operator would (issue 32's list): install, arm-plant@arm1 and arm-controller@arm1 moving the
# arm, the controller killed and restarted, broken configs and keys, the journal's levels, keys by LoadCredential
# and their rotation, the real-time policy, the chain through arm-bridge@arm1 and the emulated drives on vcan0,
# stop, and upgrade, remove and purge. Each check is a line of /out/checks.txt; package_test.sh reads it on the host.
# The package is the one file in /var/cache/lcm-arm-test/ (package_test.sh puts it there).
# shellcheck disable=SC2317  # the functions run through check and wait_for
set -u
out=/out
mkdir -p "$out"
: > "$out/checks.txt"
# shellcheck source=tests/systemd/guest_lib.sh
. /usr/local/lib/lcm-arm-test/guest_lib.sh
debs=(/var/cache/lcm-arm-test/lcm-arm_*_amd64.deb)
[ -f "${debs[0]}" ] || abort "no package in /var/cache/lcm-arm-test"
deb=${debs[0]}
version=$(dpkg-deb -f "$deb" Version)
log "package $(basename "$deb"), version $version; $(systemctl --version | head -n 1)"

log "1. install with apt, offline: the dependencies are on the root already"
apt-get install -y --no-install-recommends "$deb" > "$out/apt-install.log" 2>&1 ||
  abort "apt-get install $deb: $(tail -n 5 "$out/apt-install.log")"
check "installed: dpkg says install ok installed" \
  test "$(dpkg-query -W -f '${Status} ${Version}' lcm-arm)" = "install ok installed $version"
for f in /usr/bin/{arm-plant,arm-controller,arm-bridge,armctl,arm-view,arm-lcm-spy} \
         /lib/systemd/system/arm-{plant,controller,bridge}@.service /etc/lcm-arm/arm.toml /etc/lcm-arm/physical-arm.toml; do
  check "installed: $f" test -e "$f"
done
modprobe vcan && ip link add dev vcan0 type vcan && ip link set vcan0 up
check "vcan0 is up" ip link show vcan0 up

log "2. arm-plant@arm1 and arm-controller@arm1 enabled and started; armctl moves the arm through them"
cp /etc/lcm-arm/arm.toml "$cfg"
# Plant-only flags go in a drop-in: ARM_ARGS of /etc/lcm-arm/arm1.env reaches all three units of the arm, and
# arm-controller refuses --lockstep and --can (exit 2), so ARM_ARGS="--can vcan0" there stops the controller. In lockstep, as in the VM tests of tests/vm: emulation
# cannot hold 1 kHz; and its stalls get ten times the command watchdog, which is meant for real hardware.
plant_args() {
  mkdir -p /etc/systemd/system/arm-plant@arm1.service.d
  printf '[Service]\nEnvironment="ARM_ARGS=%s"\n' "$*" > /etc/systemd/system/arm-plant@arm1.service.d/args.conf
}
plant_args --lockstep --set plant.command_timeout_ms=1000
mkdir -p /etc/systemd/system/arm-controller@arm1.service.d
printf '[Service]\nEnvironment="ARM_ARGS=--set controller.state_timeout_ms=2000"\n' \
  > /etc/systemd/system/arm-controller@arm1.service.d/args.conf
systemctl daemon-reload
check "enable --now arm-plant@arm1 arm-controller@arm1" systemctl enable --now arm-plant@arm1 arm-controller@arm1
check "arm-plant@arm1 is enabled" test "$(systemctl is-enabled arm-plant@arm1)" = enabled
check "both run" wait_for 60 systemctl is-active -q arm-plant@arm1 arm-controller@arm1
check "the controller takes states" wait_for 90 watch_shows "| idle "
check "armctl move-joints reaches the target through the units" move_joints move.log 30 -45 20
move_pose() { arm move "$@" --timeout 120 >> "$out/move.log" 2>&1; }
check "armctl move reaches a pose through the units" move_pose 0.25 0.15 30

log "8. the real-time settings are in effect: the loop's and LCM's threads SCHED_FIFO at 80, the others not"
thread_policies() {  # thread_policies PID: "comm policy priority" of each thread, from chrt and /proc
  local t
  for t in /proc/"$1"/task/*; do
    printf '%s %s\n' "$(cat "$t/comm")" "$(chrt -p "${t##*/}" | sed -n 's/.*policy: //p; s/.*priority: //p' | tr '\n' ' ')"
  done
}
for unit in arm-plant@arm1 arm-controller@arm1; do
  program=${unit%@*}
  thread_policies "$(main_pid "$unit")" > "$out/threads-$program.txt"
  check "$unit: $program (the loop) SCHED_FIFO 80" grep -qx "$program SCHED_FIFO 80 " "$out/threads-$program.txt"
  check "$unit: lcm-recv SCHED_FIFO 80" grep -qx "lcm-recv SCHED_FIFO 80 " "$out/threads-$program.txt"
  check "$unit: log-writer SCHED_OTHER" grep -qx "log-writer SCHED_OTHER 0 " "$out/threads-$program.txt"
  # shellcheck disable=SC2016  # awk's own $1 and $2
  check "$unit: memory locked (VmLck)" awk '$1 == "VmLck:" && $2 > 0 { ok = 1 } END { exit !ok }' \
    "/proc/$(main_pid "$unit")/status"
done

log "3. the controller killed: the plant's watchdog zeroes the torque, systemd restarts the controller, a move works"
before_kill=$(prop arm-controller@arm1 MainPID)
watch_line > "$out/watch-before-kill.txt"
systemctl kill -s KILL arm-controller@arm1
check "the plant says: zero torque" wait_for 30 journal_has arm-plant@arm1 "zero torque applied"
check "systemd restarted the controller (NRestarts=1)" wait_for 60 prop_is arm-controller@arm1 NRestarts 1
check "a new controller process" wait_for 30 \
  bash -c "[ \"\$(systemctl show -P MainPID arm-controller@arm1)\" != $before_kill ] && systemctl is-active -q arm-controller@arm1"
check "the restarted controller holds the arm where it is (idle)" wait_for 90 watch_shows "| idle "
cp "$out/watch-last.txt" "$out/watch-after-restart.txt"
# Bumpless: a simulated second (1000 states) after the restart, the arm is where the killed controller left it. (In
# lockstep the plant does not step while no controller answers it.)
seq_of() { sed -n 's/^state seq *\([0-9]*\).*/\1/p' "$1"; }
q_of() { sed -n 's/.* q ( *\([-0-9.]*\), *\([-0-9.]*\), *\([-0-9.]*\)) deg.*/\1 \2 \3/p' "$1"; }
restart_seq=$(seq_of "$out/watch-after-restart.txt")
a_second_later() { watch_line > "$out/watch-settled.txt"; [ "$(seq_of "$out/watch-settled.txt")" -ge $((restart_seq + 1000)) ]; }
bumpless() {
  wait_for 120 a_second_later || return 1
  awk -v a="$(q_of "$out/watch-before-kill.txt")" -v b="$(q_of "$out/watch-settled.txt")" 'BEGIN {
    n = split(a, p); m = split(b, q); if (n != 3 || m != 3) exit 1
    for (i = 1; i <= 3; i++) { d = p[i] - q[i]; if (d < 0) d = -d; if (d > 0.5) exit 1 } }'
}
check "bumpless: a second after the restart the joints are within 0.5 deg of where they were" bumpless
check "a move after the restart" move_joints move-after-restart.log -20 30 10

log "5. the journal holds the processes' lines at their levels"
journalctl -b -u arm-controller@arm1 -u arm-plant@arm1 -o json --no-pager > "$out/journal-arm1.json"
priority_of() {  # priority_of TEXT: the PRIORITY of the first journal line with TEXT
  python3 -c 'import json,sys
for l in open(sys.argv[1]):
    e = json.loads(l); m = e.get("MESSAGE")
    if isinstance(m, str) and sys.argv[2] in m: print(e.get("PRIORITY")); break' "$out/journal-arm1.json" "$1"
}
check "the journal of arm-controller@arm1 holds its lines" journal_has arm-controller@arm1 "arm-controller"
check "an info line is PRIORITY 6" test "$(priority_of "SCHED_FIFO")" = 6
check "the plant's warning (zero torque) is PRIORITY 4" test "$(priority_of "zero torque applied")" = 4

log "4. broken configs: exit 2, no restart loop, and systemctl status says why"
sed 's/^rate_hz = 1000.0/rate_hz = 0.0/' /etc/lcm-arm/arm.toml > /etc/lcm-arm/broken.toml
systemctl start arm-controller@broken
check "broken config: failed with exit 2, not restarted" wait_for 60 unit_failed_for_good arm-controller@broken
check "broken config: the status names the key" status_says arm-controller@broken "rate_hz"
systemctl start arm-controller@nofile
check "missing config: failed with exit 2, not restarted" wait_for 60 unit_failed_for_good arm-controller@nofile
check "missing config: the status names the file" status_says arm-controller@nofile "/etc/lcm-arm/nofile.toml"
mkdir -p /etc/lcm-arm/keys
armctl keygen /etc/lcm-arm/keys/arm1.key > /dev/null
for bad in mode owner; do
  cp -p /etc/lcm-arm/keys/arm1.key "/etc/lcm-arm/keys/bad$bad.key"
  sed "s|^key_file = \"\"|key_file = \"/etc/lcm-arm/keys/bad$bad.key\"|" /etc/lcm-arm/arm.toml > "/etc/lcm-arm/bad$bad.toml"
done
chmod 0644 /etc/lcm-arm/keys/badmode.key
chown nobody:nogroup /etc/lcm-arm/keys/badowner.key
for bad in mode owner; do
  systemctl start "arm-controller@bad$bad"
  check "key with the wrong $bad: failed with exit 2, not restarted" wait_for 60 unit_failed_for_good "arm-controller@bad$bad"
  check "key with the wrong $bad: the status names the file" status_says "arm-controller@bad$bad" "/etc/lcm-arm/keys/bad$bad.key"
  # The DynamicUser cannot enter root's keys folder: the status says how a unit gets a key.
  check "key with the wrong $bad: the status points to LoadCredential" status_says "arm-controller@bad$bad" \
    "give the key through LoadCredential="
done

# shellcheck source=tests/systemd/package_guest_keys.sh
. /usr/local/lib/lcm-arm-test/package_guest_keys.sh
# shellcheck source=tests/systemd/package_guest_can.sh
. /usr/local/lib/lcm-arm-test/package_guest_can.sh
# shellcheck source=tests/systemd/package_guest_lifecycle.sh
. /usr/local/lib/lcm-arm-test/package_guest_lifecycle.sh
finish
