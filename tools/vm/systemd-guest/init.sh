#!/bin/busybox sh
# shellcheck shell=dash  # busybox ash; dash is the nearest shellcheck knows
# PID 1 of the run-in-systemd-vm.sh initramfs: mounts the host's root (virtio-9p, read-only) under a tmpfs
# overlay, adds what /stage holds (the test script, the harness's units and masks, the --file copies), mounts
# /out (the second 9p share, read-write) and hands over to systemd. Any failure is reported on ttyS1, as the
# runner would, and the VM powers off.
export PATH=/bin
mount -t devtmpfs devtmpfs /dev
exec </dev/console >/dev/console 2>&1
mount -t proc proc /proc
mount -t sysfs sysfs /sys

fail() {
  echo "systemd-vm init: $*"
  dmesg | tail -n 20
  printf 'VM-EXIT-STATUS=125\n' >/dev/ttyS1
  poweroff -f
}

while read -r m; do
  [ -n "$m" ] && { insmod "$m" || fail "insmod $m"; }
done </etc/vm/modules
mkdir -p /lower /upper /newroot
# msize: 9p's default 8 KiB messages make every read of a library many round trips under TCG.
mount -t 9p -o trans=virtio,version=9p2000.L,ro,cache=loose,msize=512000 hostroot /lower ||
  fail "mount the host root (9p tag hostroot)"
mount -t tmpfs -o mode=755 tmpfs /upper || fail "mount the tmpfs upper"
mkdir -p /upper/data /upper/work
mount -t overlay overlay -o lowerdir=/lower,upperdir=/upper/data,workdir=/upper/work /newroot ||
  fail "mount the overlay"
# The 9p share crosses the host's own mounts: its /proc, /sys (where systemd would take the host's tmpfs
# /sys/fs/cgroup for a legacy hierarchy), /dev, /run and /tmp show through. The guest's own go over them.
mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs /newroot/tmp || fail "mount /tmp"
mount -t tmpfs -o mode=755,nosuid,nodev tmpfs /newroot/run || fail "mount /run"
cp -a /stage/. /newroot/ || fail "copy /stage into the root"
# The host is a docker container: its /.dockerenv would make systemd run as in a container (no udev, no
# modules, ...). Removing it in the overlay leaves a whiteout: the host's file stays.
rm -f /newroot/.dockerenv /newroot/run/.containerenv
mkdir -p /newroot/out
if [ -e /etc/vm/want-out ]; then
  mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000 out /newroot/out || fail "mount /out (9p tag out)"
fi
for m in /dev /proc /sys; do mount --move "$m" "/newroot$m" || fail "move $m"; done
exec switch_root /newroot /lib/systemd/systemd
