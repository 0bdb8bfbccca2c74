#!/usr/bin/env bash
# run-in-vm.sh: runs a shell script inside a small qemu VM whose Debian kernel has real SocketCAN (vcan0 is up),
# with the given host binaries (and every shared library ldd lists for them) installed in /usr/local/bin.
# Exits with the guest script's exit status; 124 on timeout; 125 if the harness or the VM failed.
# Run with --help for the usage. Needs the Debian packages that tools/vm/install-deps.sh installs.
set -euo pipefail

prog=run-in-vm
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
self="$here/$(basename "${BASH_SOURCE[0]}")"
guest_init="$here/guest-init.sh"  # the guest's PID 1

usage() {
  cat <<'EOF'
usage: run-in-vm.sh [--timeout SECONDS] [--bin PATH]... [--file HOSTPATH:GUESTPATH]... [--out DIR]
                    [--module NAME]... [--quiet] [--no-strip] SCRIPT

Boots Debian's kernel in qemu with an initramfs that holds busybox, bash, iproute2's ip, can-utils (candump,
cansend, canplayer, cangen), the CAN kernel modules and the given host binaries. The guest brings up lo (with
multicast and a 224.0.0.0/4 route, so LCM's UDP multicast works on loopback) and vcan0, runs SCRIPT as
/test.sh (by its #! line, else by /bin/sh, which is bash), reports its exit status and powers off.

  --timeout SECONDS   wall time for the whole run, boot included (default 120). A guest watchdog stops the
                      script 8 s before the end, so that /out still comes back; if the VM does not finish
                      anyway, qemu is killed at SECONDS (then only console.log is in DIR). Exit status 124.
  --bin PATH          copy a host binary to /usr/local/bin/<basename> in the guest, with every shared library
                      ldd lists for it, at the same path as on the host; debug sections are stripped from
                      the copies (symbols stay). Repeatable.
  --file HOST:GUEST   copy a host file or directory to the absolute guest path GUEST. Repeatable.
  --out DIR           copy what the guest script leaves under /out into DIR (created if missing), and write
                      the guest console to DIR/console.log
  --module NAME       also load this kernel module (and its dependencies) before the script. Repeatable.
  --quiet             do not copy the guest console to stdout (it is still in DIR/console.log with --out)
  --no-strip          copy the --bin binaries and their libraries with their debug sections
  SCRIPT              the guest script; its stdout and stderr go to the console (this script's stdout)

Exit status: the guest script's; 124 if the timeout hit (qemu is killed); 125 if the VM did not come up or
the harness failed (bad usage, missing package, ...). The harness's own messages go to stderr.

Guest: PATH=/usr/local/bin:/usr/bin:/bin:/usr/sbin:/sbin, cwd /, stdin /dev/null, root, tmpfs on /tmp, 2 vCPUs,
1 GiB. Busybox applets are in /bin (and at their usual paths, e.g. /usr/bin/env); bash is /bin/sh; iproute2's
ip and can-utils are in /usr/bin. No network but lo and vcan0. The console starts with a line "VM-READY ...".
Processes the script leaves behind are killed when it exits.

Environment: ARM_VM_KERNEL_VERSION (default: the newest /boot/vmlinuz-* with CAN modules), ARM_VM_MEM (MiB,
default 1024), ARM_VM_SMP (default 2), ARM_VM_APPEND (extra kernel arguments), ARM_VM_CACHE_DIR (where the
base initramfs and the unpacked kernel are cached; default ${XDG_CACHE_HOME:-~/.cache}/lcm-arm-vm; "none" to
build everything afresh in a temporary directory).
EOF
}

die() { echo "$prog: $*" >&2; exit 125; }
note() { echo "$prog: $*" >&2; }

# ---------------------------------------------------------------------------------------------- arguments
timeout_s=120
bins=()
files=()
out_dir=""
extra_modules=()
quiet=0
strip_bins=1
while [ $# -gt 0 ]; do
  case $1 in
    --timeout) [ $# -ge 2 ] || die "--timeout needs a value"; timeout_s=$2; shift 2 ;;
    --timeout=*) timeout_s=${1#*=}; shift ;;
    --bin) [ $# -ge 2 ] || die "--bin needs a path"; bins+=("$2"); shift 2 ;;
    --bin=*) bins+=("${1#*=}"); shift ;;
    --file) [ $# -ge 2 ] || die "--file needs HOSTPATH:GUESTPATH"; files+=("$2"); shift 2 ;;
    --file=*) files+=("${1#*=}"); shift ;;
    --out) [ $# -ge 2 ] || die "--out needs a directory"; out_dir=$2; shift 2 ;;
    --out=*) out_dir=${1#*=}; shift ;;
    --module) [ $# -ge 2 ] || die "--module needs a name"; extra_modules+=("$2"); shift 2 ;;
    --module=*) extra_modules+=("${1#*=}"); shift ;;
    --quiet) quiet=1; shift ;;
    --no-strip) strip_bins=0; shift ;;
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
need_cmd ldd libc-bin
need_cmd busybox busybox-static
need_cmd ip iproute2
need_cmd xz xz-utils
need_cmd perl perl-base
strip_cmd=$(command -v strip || true)  # binutils; without it the binaries go in with their debug sections
for t in candump cansend canplayer cangen; do need_cmd "$t" can-utils; done

# install-deps.sh --kernel picks it (the newest kernel in /boot whose CAN modules are installed), and prints nothing
# when there is none.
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
make_vm_workspace run-in-vm

# ---------------------------------------------------------------------------------------------- base initramfs
# busybox, bash, ip, can-utils, the CAN modules, /etc and /init (guest-init.sh). It depends only on the host's
# packages and on these scripts, so it is cached, keyed on the kernel version and a fingerprint of all its inputs.
modules=(can can-raw can-dev vcan "${extra_modules[@]}")
busybox_bin=$(command -v busybox)
bash_bin=$(command -v bash)
base_tools=()
for t in ip candump cansend canplayer cangen; do base_tools+=("$(command -v "$t")"); done
mod_list=$(resolve_modules "${modules[@]}") ||
  die "kernel $kver has no module $(grep '^MISSING' <<<"$mod_list" | cut -d' ' -f2 | tr '\n' ' ')"
# /out goes back as a tar archive written to a virtio disk: a serial port manages only ~170 KB/s under TCG.
out_modules=(virtio_pci virtio_blk)
out_mod_list=$(resolve_modules "${out_modules[@]}") ||
  die "kernel $kver has no module $(grep '^MISSING' <<<"$out_mod_list" | cut -d' ' -f2 | tr '\n' ' ')"

build_base() {  # build_base OUTFILE: also writes OUTFILE.list, the files it holds
  local root=$tmp/base f
  rm -rf "$root"
  mkdir -p "$root"/{bin,sbin,usr/bin,usr/sbin,usr/local/bin,lib,etc/vm,proc,sys,dev,tmp,run,root,out,var/tmp}
  # Debian's busybox-static runs its own applets in preference to PATH (FEATURE_PREFER_APPLETS): under busybox
  # sh, "ip" would be busybox's ip, not iproute2's. So scripts run under bash (/bin/sh), which honours PATH.
  add_elf "$root" "$bash_bin" /bin/bash
  ln -s bash "$root/bin/sh"
  declare -A real=([busybox]=1 [bash]=1 [sh]=1)
  for f in "${base_tools[@]}"; do
    add_elf "$root" "$f" "/usr/bin/$(basename "$f")"
    real[$(basename "$f")]=1
  done
  ln -s /usr/bin/ip "$root/bin/ip"  # where Debian has it too
  ln -s /usr/bin/ip "$root/sbin/ip"
  add_elf "$root" "$busybox_bin" /bin/busybox
  # Every applet as /bin/NAME and at its usual path (/usr/bin/env, ...), unless a real tool has the name.
  # (perl, which Debian always has, makes the ~500 links in one process.)
  "$busybox_bin" --list-full | perl -MFile::Path=make_path -e '
    my ($root, @real) = @ARGV; my %real = map { $_ => 1 } @real;
    while (my $applet = <STDIN>) {
      chomp $applet; (my $name = $applet) =~ s{.*/}{}; (my $dir = $applet) =~ s{/[^/]*$}{};
      next if $real{$name};
      make_path("$root/$dir");
      for my $link ("$root/bin/$name", "$root/$applet") {
        symlink("/bin/busybox", $link) or die "symlink $link: $!" unless -e $link or -l $link;
      }
    }' "$root" "${!real[@]}" || die "cannot link the busybox applets"
  [ -e /etc/ld.so.cache ] && cp /etc/ld.so.cache "$root/etc/ld.so.cache"
  : > "$root/etc/vm/modules"
  : > "$root/etc/vm/out-modules"
  for f in $mod_list; do add_module "$root" "$f" modules; done
  for f in $out_mod_list; do add_module "$root" "$f" out-modules; done
  printf 'root:x:0:0:root:/root:/bin/sh\nnobody:x:65534:65534:nobody:/nonexistent:/bin/false\n' > "$root/etc/passwd"
  printf 'root:x:0:\nnogroup:x:65534:\n' > "$root/etc/group"
  printf '127.0.0.1\tlocalhost\n::1\tlocalhost ip6-localhost\n' > "$root/etc/hosts"
  printf '%s: files\n' passwd group shadow hosts networks protocols services > "$root/etc/nsswitch.conf"
  echo vm > "$root/etc/hostname"
  add_file "$root" "$guest_init" /init
  (cd "$root" && find . ! -type d | sed 's/^\.//') > "$1.list.part"
  make_cpio "$root" "$1"
  mv -f "$1.list.part" "$1.list"
  rm -rf "$root"
}

cache_dir=${ARM_VM_CACHE_DIR:-${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/lcm-arm-vm}
if [ "$cache_dir" = none ] || ! mkdir -p "$cache_dir" 2>/dev/null || [ ! -w "$cache_dir" ]; then
  cache_dir=""
fi
base_key=$({
  echo "kernel=$kver modules=${modules[*]} ${out_modules[*]}"
  cat "$self" "$guest_init" "$here/boot-image.sh" | sha256sum
  fingerprint "$busybox_bin" "$bash_bin" "${base_tools[@]}" /etc/ld.so.cache
  for f in $mod_list $out_mod_list; do stat -L -c '%n %s %Y' "$moddir/$f"; done
} | sha256sum | cut -c1-16)
if [ -n "$cache_dir" ]; then
  base_img=$cache_dir/base-$kver-$base_key.cpio.gz
  if [ ! -s "$base_img" ] || [ ! -e "$base_img.list" ]; then
    build_base "$tmp/base.cpio.gz"
    # rename into place, so that runs in parallel never see half a file
    cp "$tmp/base.cpio.gz.list" "$base_img.list.$$" && mv -f "$base_img.list.$$" "$base_img.list"
    cp "$tmp/base.cpio.gz" "$base_img.$$" && mv -f "$base_img.$$" "$base_img"
    find "$cache_dir" -maxdepth 1 -name 'base-*' ! -name "$(basename "$base_img")*" -mmin +60 -delete 2>/dev/null || true
  fi
else
  base_img=$tmp/base.cpio.gz
  build_base "$base_img"
fi

# The kernel: its uncompressed ELF image when it has a PVH entry (much faster under TCG), else the bzImage.
boot_kernel=$kernel
vmlinux_key=$(stat -L -c '%s-%Y' "$kernel")
if [ -n "$cache_dir" ]; then
  vmlinux=$cache_dir/vmlinux-$kver-$vmlinux_key
  if [ ! -s "$vmlinux" ] && [ ! -e "$vmlinux.nopvh" ]; then
    if extract_vmlinux "$kernel" "$tmp/vmlinux"; then
      mv -f "$tmp/vmlinux" "$vmlinux.$$" && mv -f "$vmlinux.$$" "$vmlinux"
    else
      : > "$vmlinux.nopvh"
    fi
    find "$cache_dir" -maxdepth 1 -name 'vmlinux-*' ! -name "$(basename "$vmlinux")*" -delete 2>/dev/null || true
  fi
  [ -s "$vmlinux" ] && boot_kernel=$vmlinux
elif extract_vmlinux "$kernel" "$tmp/vmlinux"; then
  boot_kernel=$tmp/vmlinux
fi

# ---------------------------------------------------------------------------------------------- per-run initramfs
run_root=$tmp/run
mkdir -p "$run_root/usr/local/bin" "$run_root/etc/vm" "$run_root/out"
while IFS= read -r f; do copied["$run_root|$f"]=1; done < "$base_img.list"  # the base has these already
declare -A bin_names=()
for b in "${bins[@]}"; do
  [ -f "$b" ] || die "--bin $b: no such file"
  [ -x "$b" ] || die "--bin $b: not executable"
  name=$(basename "$b")
  [ -z "${bin_names[$name]:-}" ] || die "--bin: two binaries named $name (${bin_names[$name]} and $b)"
  bin_names[$name]=$b
  add_elf "$run_root" "$b" "/usr/local/bin/$name" "$([ "$strip_bins" = 1 ] && echo strip)"
done
for spec in "${files[@]}"; do
  [[ $spec == *:* ]] || die "--file $spec: expected HOSTPATH:GUESTPATH"
  src=${spec%:*}
  dst=${spec##*:}
  [[ $dst == /* ]] || die "--file $spec: the guest path must be absolute"
  [ -e "$src" ] || die "--file $spec: $src does not exist"
  mkdir -p "$run_root$(dirname "$dst")"
  cp -a "$src" "$run_root$dst" || die "--file $spec: copy failed"
done
cp "$script" "$run_root/test.sh"
chmod 755 "$run_root/test.sh"
[ -n "$out_dir" ] && : > "$run_root/etc/vm/want-out"
echo "$timeout_s" > "$run_root/etc/vm/timeout"
make_cpio "$run_root" "$tmp/run.cpio.gz"
# The kernel unpacks concatenated archives one after the other.
cat "$base_img" "$tmp/run.cpio.gz" > "$tmp/initrd.cpio.gz"
initrd_bytes=$(stat -c %s "$tmp/initrd.cpio.gz")

# ---------------------------------------------------------------------------------------------- boot
if [ -r /dev/kvm ] && [ -w /dev/kvm ]; then
  accel=(-accel kvm -cpu host)
else
  # la57=off: 5-level paging makes every TCG page walk longer
  accel=(-accel "tcg,thread=multi" -cpu "max,la57=off")
fi
# Kernel arguments that only save boot time: no crypto self-tests (~0.5 s under TCG), no zeroing of every page.
fast_boot="mitigations=off cryptomgr.notests=1 initcall_blacklist=crypto_kdf108_init init_on_alloc=0"
console=$tmp/console.raw
results=$tmp/results.raw
: > "$console"
: > "$results"
qemu_cmd=(qemu-system-x86_64 -nodefaults -no-user-config -display none -machine pc "${accel[@]}"
  -m "$mem" -smp "$smp" -no-reboot
  -kernel "$boot_kernel" -initrd "$tmp/initrd.cpio.gz"
  -append "console=ttyS0 quiet panic=-1 $fast_boot ${ARM_VM_APPEND:-}"
  -serial "file:$console" -serial "file:$results")
if [ -n "$out_dir" ]; then
  # sparse: it takes only the space of what the guest writes; cache=unsafe: qemu need not flush it
  truncate -s 4G "$tmp/out.img"
  qemu_cmd+=(-drive "file=$tmp/out.img,format=raw,if=virtio,cache=unsafe")
fi
# Until it ends or the --timeout; killed with this script even without its trap (SIGKILL from a test runner).
run_qemu "$timeout_s" "$console" "$quiet" "$tmp/qemu.log" "${qemu_cmd[@]}"

# ---------------------------------------------------------------------------------------------- results
tr -d '\r' < "$results" > "$tmp/results.txt"
if [ -n "$out_dir" ]; then
  mkdir -p "$out_dir"
  tr -d '\r' < "$console" > "$out_dir/console.log"
fi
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
out_state=$(sed -n 's/^VM-OUT=//p' "$tmp/results.txt" | tail -n 1)
if [ -n "$out_dir" ]; then
  [ "$out_state" = ok ] || die "the guest could not send /out back ($out_state); guest exit status was $status"
  tar -xf "$tmp/out.img" -C "$out_dir" --no-same-owner || die "could not unpack the guest's /out archive"
fi
if grep -qx 'VM-SCRIPT-TIMED-OUT=yes' "$tmp/results.txt"; then
  note "timeout: the guest's watchdog stopped the script before the --timeout of ${timeout_s}s; $summary"
  exit 124
fi
note "guest exit status $status; VM ready at ${ready:-?}s guest uptime, script done at ${guest_end:-?}s," \
  "qemu ran ${wall}s; $summary"
exit "$status"
