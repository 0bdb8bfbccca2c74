# package_guest_lifecycle.sh: the package's life in package_guest.sh (sourced): an upgrade to a higher version (the
# same package re-versioned) keeps a user's edit of a conffile and the instances enabled; remove keeps the configs;
# purge takes them and what the package made, and leaves the operator's own files.
# shellcheck shell=bash disable=SC2154  # guest_lib.sh's and package_guest.sh's
log "install -> upgrade -> remove -> purge"
echo "# edited by the operator" >> /etc/lcm-arm/arm.toml
up_version="$version+up1"
rm -rf /tmp/up && dpkg-deb -R "$deb" /tmp/up
sed -i "s/^Version: .*/Version: $up_version/" /tmp/up/DEBIAN/control
mkdir -p /var/cache/lcm-arm-test/up
up_deb=/var/cache/lcm-arm-test/up/lcm-arm_${up_version}_amd64.deb
dpkg-deb -b /tmp/up "$up_deb" > /dev/null
apt-get install -y --no-install-recommends "$up_deb" > "$out/apt-upgrade.log" 2>&1
check "upgrade: $up_version installed" test "$(dpkg-query -W -f '${Status} ${Version}' lcm-arm)" = "install ok installed $up_version"
check "upgrade: the edited conffile kept" grep -qx "# edited by the operator" /etc/lcm-arm/arm.toml
check "upgrade: no .dpkg-new or .dpkg-old left" test -z "$(find /etc/lcm-arm -name '*.dpkg-*')"
check "upgrade: the instances stay enabled" test "$(systemctl is-enabled arm-plant@arm1 arm-controller@arm1 | sort -u)" = enabled
apt-get remove -y lcm-arm > "$out/apt-remove.log" 2>&1
check "remove: config-files left" test "$(dpkg-query -W -f '${Status}' lcm-arm)" = "deinstall ok config-files"
check "remove: the programs gone" test ! -e /usr/bin/arm-controller -a ! -e /lib/systemd/system/arm-controller@.service
check "remove: the configs kept, the edit too" grep -qx "# edited by the operator" /etc/lcm-arm/arm.toml
apt-get purge -y lcm-arm > "$out/apt-purge.log" 2>&1
check "purge: the package is gone" bash -c "! dpkg-query -W -f '\${Status}' lcm-arm 2>/dev/null | grep -q ok"
check "purge: the shipped configs gone" test ! -e /etc/lcm-arm/arm.toml -a ! -e /etc/lcm-arm/physical-arm.toml
check "purge: the enabled instances' links gone" \
  test -z "$(find /etc/systemd/system -name 'arm-*@*.service' -type l 2>/dev/null)"
check "purge: the logs directory gone" test ! -e /var/log/lcm-arm -a ! -e /var/log/private/lcm-arm
check "purge: the operator's files left (arm1.toml, keys)" test -e /etc/lcm-arm/arm1.toml -a -e /etc/lcm-arm/keys/arm1.key
dpkg -L lcm-arm > /dev/null 2>&1 && fail "purge: dpkg still lists files of lcm-arm"
