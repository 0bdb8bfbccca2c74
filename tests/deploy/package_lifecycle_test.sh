#!/usr/bin/env bash
# The Debian package's install, upgrade, remove and purge, into a directory (dpkg --root, the maintainer scripts
# run chrootless under $DPKG_ROOT), never into this machine's root: what each step must leave, and what it must not.
# The upgrade is the same package repacked with a higher version and one conffile changed. The units under a real
# systemd are the VM test's (tests/systemd).
#   package_lifecycle_test.sh [DEB]      (default: the newest build/lcm-arm_*.deb; none: skipped, exit 77)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
deb=${1:-$(ls -t "$root"/build/lcm-arm_*.deb 2>/dev/null | head -n 1 || true)}
[ -n "$deb" ] && [ -f "$deb" ] || skip "no package: run tools/package.sh first"
[ "$(id -u)" -eq 0 ] || skip "dpkg --root needs root to give the files their owners"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
host_had_etc=$([ -e /etc/lcm-arm ] && echo yes || echo no)

# The next version: the same files, Version + "+next", and demo-scenario.toml changed upstream.
dpkg-deb -R "$deb" "$work/next"
sed -i 's/^Version: .*/&+next/' "$work/next/DEBIAN/control"
echo "# changed upstream" >>"$work/next/etc/lcm-arm/demo-scenario.toml"
dpkg-deb --root-owner-group -b "$work/next" "$work/next.deb" >/dev/null

r=$work/root
mkdir -p "$r/var/lib/dpkg/info" "$r/var/lib/dpkg/updates" "$r/etc/systemd/system/multi-user.target.wants"
touch "$r/var/lib/dpkg/status" "$r/var/lib/dpkg/available"
run_dpkg() { dpkg --root="$r" --force-script-chrootless --force-depends --log=/dev/null "$@" >"$work/dpkg.log" 2>&1 ||
  { cat "$work/dpkg.log"; fail "dpkg $*"; }; }
has() { [ -e "$r$1" ] || [ -L "$r$1" ] || fail "$2: $1 is missing"; }
hasnt() { [ ! -e "$r$1" ] && [ ! -L "$r$1" ] || fail "$2: $1 is left"; }

run_dpkg -i "$deb"
for f in /usr/bin/arm-plant /usr/bin/armctl /usr/bin/arm-lcm-spy /lib/systemd/system/arm-controller@.service \
         /etc/lcm-arm/arm.toml /usr/share/java/lcm-arm-types.jar /usr/lib/python3/dist-packages/arm/__init__.py; do
  has "$f" install
done
hasnt /var/log/lcm-arm install  # systemd makes it at the bridge's first start
echo "install: programs, units, conffiles, types"

# What an operator and systemd add: an edit of a conffile, an arm's config and key, a key drop-in, an enabled
# instance, and the logs of a DynamicUser.
echo "# the operator's edit" >>"$r/etc/lcm-arm/arm.toml"
cp "$r/etc/lcm-arm/arm.toml" "$r/etc/lcm-arm/arm1.toml"
mkdir -p "$r/etc/lcm-arm/keys" "$r/etc/systemd/system/arm-controller@arm1.service.d" "$r/var/log/private/lcm-arm"
head -c 32 /dev/urandom >"$r/etc/lcm-arm/keys/arm1.key"
printf '[Service]\nLoadCredential=arm-key:/etc/lcm-arm/keys/arm1.key\n' \
  >"$r/etc/systemd/system/arm-controller@arm1.service.d/key.conf"
ln -s /lib/systemd/system/arm-plant@.service "$r/etc/systemd/system/multi-user.target.wants/arm-plant@arm1.service"
echo "can log" >"$r/var/log/private/lcm-arm/arm1-can.log"
ln -s private/lcm-arm "$r/var/log/lcm-arm"

run_dpkg -i "$work/next.deb"
dpkg-query --root="$r" -W -f='${Version}' lcm-arm | grep -q '+next$' || fail "upgrade: the version is not the next one"
grep -q "the operator's edit" "$r/etc/lcm-arm/arm.toml" || fail "upgrade: the edit of /etc/lcm-arm/arm.toml is lost"
grep -q "changed upstream" "$r/etc/lcm-arm/demo-scenario.toml" || fail "upgrade: an unedited conffile was not updated"
grep -q "keep the old programs until restarted" "$work/dpkg.log" || fail "upgrade: postinst did not say what to restart"
echo "upgrade: the operator's edit kept, an unedited conffile updated, a note on restarting"

run_dpkg -r lcm-arm
for f in /usr/bin/arm-plant /lib/systemd/system/arm-plant@.service /usr/share/java/lcm-arm-types.jar \
         /usr/lib/python3/dist-packages/arm; do
  hasnt "$f" remove
done
for f in /etc/lcm-arm/arm.toml /etc/lcm-arm/arm1.toml /var/log/private/lcm-arm/arm1-can.log \
         /etc/systemd/system/multi-user.target.wants/arm-plant@arm1.service; do
  has "$f" remove
done
echo "remove: the programs gone; conffiles, configs, logs and enabled instances kept"

run_dpkg -P lcm-arm
for f in /etc/lcm-arm/arm.toml /etc/lcm-arm/demo-scenario.toml /var/log/lcm-arm /var/log/private/lcm-arm \
         /etc/systemd/system/multi-user.target.wants/arm-plant@arm1.service; do
  hasnt "$f" purge
done
for f in /etc/lcm-arm/arm1.toml /etc/lcm-arm/keys/arm1.key /etc/systemd/system/arm-controller@arm1.service.d/key.conf; do
  has "$f" purge
done
left=$(cd "$r" && find . -not -type d -not -path './var/lib/dpkg/*' | sort | tr '\n' ' ')
[ "$left" = "./etc/lcm-arm/arm1.toml ./etc/lcm-arm/keys/arm1.key ./etc/systemd/system/arm-controller@arm1.service.d/key.conf " ] ||
  fail "purge: left $left"
echo "purge: conffiles, logs and enabled instances gone; the operator's config, key and drop-in kept"

[ "$host_had_etc" = yes ] || [ ! -e /etc/lcm-arm ] || fail "the dry run wrote /etc/lcm-arm on this machine"
echo "PASS"
