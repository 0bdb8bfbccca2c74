#!/usr/bin/env bash
# run-in-systemd-vm.sh: runs a shell script inside a qemu VM whose PID 1 is systemd: this host's own Debian root,
# shared read-only over virtio-9p under a tmpfs overlay, booted with Debian's kernel. The script runs as a
# systemd service once multi-user.target is reached. Exits with the script's exit status; 124 on timeout; 125 if
# the harness or the VM failed. Run with --help for the usage. Needs what tools/vm/install-deps.sh installs.
set -euo pipefail

prog=run-in-systemd-vm
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
guest=$here/systemd-guest  # the initramfs's PID 1, the runner service and the masks

usage() {
  cat <<'EOF_USAGE'
usage: run-in-systemd-vm.sh [--timeout SECONDS] [--file HOSTPATH:GUESTPATH]... [--out DIR] [--quiet] SCRIPT

Boots Debian's kernel in qemu with a small initramfs (busybox, the virtio, 9p and overlay modules) that mounts
this host's root read-only over virtio-9p, puts a tmpfs overlay over it (writes stay in the guest) and hands
over to /lib/systemd/systemd. Units that are slow or of no use in a VM are masked (tools/vm/systemd-guest/
masked-units: gettys, timers, udev, dbus, logind, postgresql, ...; and most generators); lo gets multicast and a 224.0.0.0/4 route,
so that LCM's UDP multicast works on loopback. Once multi-user.target is reached, lcm-arm-vm-test.service runs
SCRIPT as /test.sh (by its #! line), reports its exit status and powers off.

  --timeout SECONDS   wall time for the whole run, boot included (default 300). The guest stops the script
                      8 s before the end, so that /out still comes back; if the VM does not finish anyway,
                      qemu is killed at SECONDS. Exit status 124.
  --file HOST:GUEST   copy a host file or directory to the absolute guest path GUEST (into the overlay, so
                      that it hides the host's file there). Repeatable.
  --out DIR           share DIR (created if missing) read-write with the guest as /out, and write the guest
                      console to DIR/console.log
  --quiet             do not copy the guest console to stdout (it is still in DIR/console.log with --out)
  SCRIPT              the guest script; its stdout and stderr go to the console and to the journal

Exit status: the guest script's; 124 if the timeout hit; 125 if the VM did not come up or the harness failed
(bad usage, missing package, ...). The harness's own messages go to stderr.

Guest: systemd as PID 1, the host's whole root read-only underneath (so host binaries and the build tree are at
their own paths), root, tmpfs on /tmp, 2 vCPUs, 1 GiB, no network but lo. The kernel's modules are the host's
(/lib/modules), so `modprobe vcan` works. The console shows a line "VM-READY ..." when the script starts.

Environment: ARM_VM_KERNEL_VERSION (default: the newest /boot/vmlinuz-* with CAN modules), ARM_VM_MEM (MiB,
default 1024), ARM_VM_SMP (default 2), ARM_VM_APPEND (extra kernel arguments, e.g. systemd.log_level=debug),
ARM_VM_CACHE_DIR (where the unpacked kernel is cached, shared with run-in-vm.sh; "none" for a temporary one).
EOF_USAGE
}

die() { echo "$prog: $*" >&2; exit 125; }
note() { echo "$prog: $*" >&2; }

# ---------------------------------------------------------------------------------------------- arguments
timeout_s=300
files=()
out_dir=""
quiet=0
while [ $# -gt 0 ]; do
  case $1 in
    --timeout) [ $# -ge 2 ] || die "--timeout needs a value"; timeout_s=$2; shift 2 ;;
    --timeout=*) timeout_s=${1#*=}; shift ;;
    --file) [ $# -ge 2 ] || die "--file needs HOSTPATH:GUESTPATH"; files+=("$2"); shift 2 ;;
    --file=*) files+=("${1#*=}"); shift ;;
    --out) [ $# -ge 2 ] || die "--out needs a directory"; out_dir=$2; shift 2 ;;
    --out=*) out_dir=${1#*=}; shift ;;
    --quiet) quiet=1; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    -*) usage >&2; die "unknown option: $1" ;;
    *) break ;;
  esac
done
[ $# -eq 1 ] || { usage >&2; die "expected one SCRIPT argument, got $#"; }
script=$1
if [ ! -f "$script" ] || [ ! -r "$script" ]; then die "script not found or not readable: $script"; fi
if [[ ! $timeout_s =~ ^[0-9]+$ ]] || [ "$timeout_s" -eq 0 ]; then
  die "--timeout must be a positive whole number of seconds, got '$timeout_s'"
fi
mem=${ARM_VM_MEM:-1024}
smp=${ARM_VM_SMP:-2}

# ---------------------------------------------------------------------------------------------- host tools
export PATH="$PATH:/usr/local/sbin:/usr/sbin:/sbin"
need_cmd() {  # need_cmd COMMAND PACKAGE
  command -v "$1" >/dev/null 2>&1 || die "'$1' not found (Debian package $2); run tools/vm/install-deps.sh"
}
need_cmd qemu-system-x86_64 qemu-system-x86
need_cmd cpio cpio
need_cmd busybox busybox-static
need_cmd xz xz-utils
[ -x /lib/systemd/systemd ] || die "/lib/systemd/systemd is missing: the guest boots this host's systemd (Debian package systemd)"
strip_cmd=""  # boot-image.sh's add_file copies as they are
kver=${ARM_VM_KERNEL_VERSION:-$(bash "$here/install-deps.sh" --kernel 2>/dev/null || true)}
[ -n "$kver" ] ||
  die "no /boot/vmlinuz-* with /lib/modules/<version>/kernel/drivers/net/can; install linux-image-amd64 (tools/vm/install-deps.sh)"
kernel=/boot/vmlinuz-$kver
moddir=/lib/modules/$kver
[ -r "$kernel" ] || die "kernel $kernel is missing or not readable"
[ -r "$moddir/modules.dep" ] || die "$moddir/modules.dep is missing; is the kernel's module package installed?"

# ---------------------------------------------------------------------------------------------- temp dir, cleanup
# shellcheck source=tools/vm/boot-image.sh
source "$here/boot-image.sh"
make_vm_workspace run-in-systemd-vm

# ---------------------------------------------------------------------------------------------- initramfs
# Small enough to build on every run (~1 s): busybox, the modules to reach the root, and /stage, which is copied
# over the overlay before systemd starts.
root=$tmp/initramfs
stage=$root/stage
mkdir -p "$root"/{bin,dev,proc,sys,etc/vm} "$stage"/{etc/vm,etc/systemd/system/multi-user.target.wants} \
  "$stage"/{etc/systemd/system/sysinit.target.wants,etc/systemd/journald.conf.d,usr/lib/lcm-arm-vm}
add_file "$root" "$(command -v busybox)" /bin/busybox
for a in sh mount umount mkdir cp insmod switch_root poweroff dmesg tail printf cat; do ln -s busybox "$root/bin/$a"; done
add_file "$root" "$guest/init.sh" /init
chmod 755 "$root/init"
mod_list=$(resolve_modules virtio_pci 9pnet_virtio 9p overlay) ||
  die "kernel $kver has no module $(grep '^MISSING' <<<"$mod_list" | cut -d' ' -f2 | tr '\n' ' ')"
: > "$root/etc/vm/modules"
for f in $mod_list; do add_module "$root" "$f" modules; done
[ -n "$out_dir" ] && : > "$root/etc/vm/want-out"

units=$stage/etc/systemd/system
add_file "$stage" "$guest/runner.sh" /usr/lib/lcm-arm-vm/runner.sh
add_file "$stage" "$guest/lcm-arm-vm-test.service" /etc/systemd/system/lcm-arm-vm-test.service
add_file "$stage" "$guest/lcm-arm-vm-lo.service" /etc/systemd/system/lcm-arm-vm-lo.service
ln -s ../lcm-arm-vm-test.service "$units/multi-user.target.wants/"
ln -s ../lcm-arm-vm-lo.service "$units/sysinit.target.wants/"
grep -v '^#' "$guest/masked-units" | while read -r u; do [ -n "$u" ] && ln -sf /dev/null "$units/$u"; done
mkdir -p "$stage/etc/systemd/system-generators"
grep -v '^#' "$guest/masked-generators" | while read -r g; do
  [ -n "$g" ] && ln -sf /dev/null "$stage/etc/systemd/system-generators/$g"
done
# Volatile journal: nothing to flush to /var, nothing left in the overlay's memory but the run's own.
printf '[Journal]\nStorage=volatile\n' > "$stage/etc/systemd/journald.conf.d/vm.conf"
: > "$stage/etc/fstab"  # the host's fstab names the host's disks
echo systemd-vm > "$stage/etc/hostname"
echo "$timeout_s" > "$stage/etc/vm/timeout"
for spec in "${files[@]}"; do
  [[ $spec == *:* ]] || die "--file $spec: expected HOSTPATH:GUESTPATH"
  src=${spec%:*}
  dst=${spec##*:}
  [[ $dst == /* ]] || die "--file $spec: the guest path must be absolute"
  [ -e "$src" ] || die "--file $spec: $src does not exist"
  mkdir -p "$stage$(dirname "$dst")"
  cp -a "$src" "$stage$dst" || die "--file $spec: copy failed"
done
cp "$script" "$stage/test.sh"
chmod 755 "$stage/test.sh" "$stage/usr/lib/lcm-arm-vm/runner.sh"
make_cpio "$root" "$tmp/initrd.cpio.gz"
initrd_bytes=$(stat -c %s "$tmp/initrd.cpio.gz")

# The kernel: its uncompressed ELF image when it has a PVH entry (much faster under TCG), else the bzImage.
cache_dir=${ARM_VM_CACHE_DIR:-${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/lcm-arm-vm}
if [ "$cache_dir" = none ] || ! mkdir -p "$cache_dir" 2>/dev/null || [ ! -w "$cache_dir" ]; then cache_dir=$tmp; fi
boot_kernel=$kernel
vmlinux=$cache_dir/vmlinux-$kver-$(stat -L -c '%s-%Y' "$kernel")
if [ ! -s "$vmlinux" ] && [ ! -e "$vmlinux.nopvh" ]; then
  if extract_vmlinux "$kernel" "$tmp/vmlinux"; then
    mv -f "$tmp/vmlinux" "$vmlinux.$$" && mv -f "$vmlinux.$$" "$vmlinux"
  else
    : > "$vmlinux.nopvh"
  fi
fi
[ -s "$vmlinux" ] && boot_kernel=$vmlinux

# ---------------------------------------------------------------------------------------------- boot
if [ -r /dev/kvm ] && [ -w /dev/kvm ]; then
  accel=(-accel kvm -cpu host)
else
  accel=(-accel "tcg,thread=multi" -cpu "max,la57=off")  # la57=off: 5-level paging slows every TCG page walk
fi
fast_boot="mitigations=off cryptomgr.notests=1 initcall_blacklist=crypto_kdf108_init init_on_alloc=0"
console=$tmp/console.raw
results=$tmp/results.raw
: > "$console"
: > "$results"
qemu_cmd=(qemu-system-x86_64 -nodefaults -no-user-config -display none -machine pc "${accel[@]}"
  -m "$mem" -smp "$smp" -no-reboot
  -kernel "$boot_kernel" -initrd "$tmp/initrd.cpio.gz"
  -append "console=ttyS0 quiet panic=-1 $fast_boot systemd.unit=multi-user.target ${ARM_VM_APPEND:-}"
  -serial "file:$console" -serial "file:$results"
  -fsdev "local,id=hostroot,path=/,security_model=none,readonly=on,multidevs=remap"
  -device "virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot")
if [ -n "$out_dir" ]; then
  mkdir -p "$out_dir" || die "cannot create --out $out_dir"
  qemu_cmd+=(-fsdev "local,id=out,path=$(cd "$out_dir" && pwd),security_model=none"
    -device "virtio-9p-pci,fsdev=out,mount_tag=out")
fi
# Until it ends or the --timeout; killed with this script even without its trap (SIGKILL from a test runner).
run_qemu "$timeout_s" "$console" "$quiet" "$tmp/qemu.log" "${qemu_cmd[@]}"

# ---------------------------------------------------------------------------------------------- results
tr -d '\r' < "$results" > "$tmp/results.txt"
[ -n "$out_dir" ] && tr -d '\r' < "$console" > "$out_dir/console.log"
wall=$(awk -v a="$start_ns" -v b="$end_ns" 'BEGIN { printf "%.2f", (b - a) / 1e9 }')
ready=$(sed -n 's/^VM-READY-UPTIME=//p' "$tmp/results.txt" | tail -n 1)
guest_end=$(sed -n 's/^VM-END-UPTIME=//p' "$tmp/results.txt" | tail -n 1)
status=$(sed -n 's/^VM-EXIT-STATUS=\([0-9]\{1,3\}\)$/\1/p' "$tmp/results.txt" | tail -n 1)
summary="kernel $kver ($( [ "$boot_kernel" = "$kernel" ] && echo bzImage || echo PVH)), ${accel[1]%%,*}, initramfs $initrd_bytes bytes"

if [ "$timed_out" = 1 ]; then
  note "timeout: killed the VM after ${timeout_s}s; $summary"
  exit 124
fi
if [ -z "$status" ]; then
  note "the VM did not report an exit status (qemu exit status $qemu_rc after ${wall}s; $summary)"
  [ -s "$tmp/qemu.log" ] && sed 's/^/  qemu: /' "$tmp/qemu.log" >&2
  if [ "$quiet" = 1 ]; then
    note "last lines of the guest console:"
    tr -d '\r' < "$console" | tail -n 40 | sed 's/^/  /' >&2
  fi
  exit 125
fi
if grep -qx 'VM-SCRIPT-TIMED-OUT=yes' "$tmp/results.txt"; then
  note "timeout: the guest stopped the script before the --timeout of ${timeout_s}s; $summary"
  exit 124
fi
note "guest exit status $status; systemd reached the script at ${ready:-?}s guest uptime, script done at" \
  "${guest_end:-?}s, qemu ran ${wall}s; $summary"
exit "$status"
