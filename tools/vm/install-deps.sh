#!/usr/bin/env bash
# install-deps.sh: installs the Debian packages that tools/vm/run-in-vm.sh needs, when any are missing.
# Quiet and quick when nothing is missing, so it is safe to call before every run.
#
#   tools/vm/install-deps.sh           install what is missing (as root, or through sudo), then check
#   tools/vm/install-deps.sh --check   install nothing: list what is missing and exit 1, or exit 0
#   tools/vm/install-deps.sh --kernel  print the kernel version run-in-vm.sh would boot (exit 1 if none)
set -euo pipefail

prog=install-deps
export PATH="$PATH:/usr/local/sbin:/usr/sbin:/sbin"

# The newest kernel in /boot whose CAN modules are installed: the one run-in-vm.sh boots (it asks --kernel).
pick_kernel() {
  local k ver
  for k in /boot/vmlinuz-*; do
    [ -e "$k" ] || continue
    ver=${k#/boot/vmlinuz-}
    [ -d "/lib/modules/$ver/kernel/drivers/net/can" ] && printf '%s\n' "$ver"
  done | sort -V | tail -n 1
}

# Each need is "PACKAGE TEST...": the package is missing when the test fails. Testing for the commands and
# files rather than for package names accepts equivalents: the dynamic busybox package, or a versioned
# linux-image-* package without the linux-image-amd64 metapackage.
missing_packages() {
  local need=()
  command -v qemu-system-x86_64 >/dev/null || need+=(qemu-system-x86)
  [ -n "$(pick_kernel)" ] || need+=(linux-image-amd64)
  command -v busybox >/dev/null || need+=(busybox-static)
  local t
  for t in candump cansend canplayer cangen; do
    command -v "$t" >/dev/null || { need+=(can-utils); break; }
  done
  command -v ip >/dev/null || need+=(iproute2)
  command -v cpio >/dev/null || need+=(cpio)
  command -v xz >/dev/null || need+=(xz-utils)
  command -v zstd >/dev/null || need+=(zstd)
  command -v setpriv >/dev/null || need+=(util-linux)
  echo "${need[*]}"
}

mode=install
case ${1:-} in
  "") ;;
  --check) mode=check ;;
  --kernel) mode=kernel ;;
  -h|--help) sed -n '2,8s/^# \{0,1\}//p' "$0"; exit 0 ;;
  *) echo "$prog: unknown argument '$1' (try --help)" >&2; exit 2 ;;
esac

if [ "$mode" = kernel ]; then
  kver=$(pick_kernel)
  [ -n "$kver" ] || { echo "$prog: no /boot/vmlinuz-* with CAN modules in /lib/modules/<version>/kernel/drivers/net/can" >&2; exit 1; }
  echo "$kver"
  exit 0
fi

missing=$(missing_packages)
if [ -z "$missing" ]; then
  exit 0
fi
if [ "$mode" = check ]; then
  echo "$prog: missing Debian packages for the VM tests: $missing" >&2
  echo "$prog: install them with tools/vm/install-deps.sh (as root, or a user with sudo)" >&2
  exit 1
fi

command -v apt-get >/dev/null || { echo "$prog: need apt-get to install: $missing" >&2; exit 1; }
sudo=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "$prog: need root or sudo to install: $missing" >&2; exit 1; }
  sudo=(sudo)
fi
echo "$prog: installing Debian packages: $missing"
log=$(mktemp "${TMPDIR:-/tmp}/install-deps.XXXXXX")
trap 'rm -f "$log"' EXIT
apt_opts=(-qq -o DPkg::Lock::Timeout=600)  # wait for a concurrent apt-get instead of failing
# shellcheck disable=SC2086  # $missing is a list of package names
if ! "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get "${apt_opts[@]}" update >"$log" 2>&1 ||
   ! "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get "${apt_opts[@]}" install -y --no-install-recommends \
     $missing >>"$log" 2>&1; then
  cat "$log" >&2
  echo "$prog: apt-get failed (output above)" >&2
  exit 1
fi

still=$(missing_packages)
if [ -n "$still" ]; then
  echo "$prog: still missing after the install: $still" >&2
  [[ " $still " == *" linux-image-amd64 "* ]] &&
    echo "$prog: (no /boot/vmlinuz-<version> with /lib/modules/<version>/kernel/drivers/net/can)" >&2
  exit 1
fi
echo "$prog: done; the VM will boot kernel $(pick_kernel)"
