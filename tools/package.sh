#!/usr/bin/env bash
# Builds the Debian package of lcm-arm on Debian 12: build/lcm-arm_VERSION_amd64.deb, its path on the last line.
#   tools/package.sh                 build (Release, in build/package), package, check, lintian
#   tools/package.sh --check [DEB]   only the checks and lintian, of DEB or the newest build/lcm-arm_*.deb
#                                    (exit 77 if there is none: ctest -L package skips)
# The version is the project's (CMakeLists.txt's project VERSION), then +git, the number of commits and the commit:
# 0.1.0+git364.gfad3952, which grows with every commit on one branch (and .dirty when the tree has changes).
# ARM_PACKAGE_VERSION=... overrides it (an upgrade test builds a higher one).
# The build is its own directory, build/package, configured for /usr (the units' ExecStart, /etc/lcm-arm) with
# Debian's build flags and no tests; build/ stays the developers' /usr/local build that the tests run from.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=tools/deps.sh
source "$root/tools/deps.sh"

die() { echo "package.sh: $*" >&2; exit 1; }

# check_package DEB: the files, the control fields and the units that the package must hold; then lintian.
check_package() {
  local deb=$1 contents info problems=()
  contents=$(dpkg-deb -c "$deb" | awk '{print $6}' | sed 's#^\./#/#')
  info=$(dpkg-deb -I "$deb")
  local file
  for file in /usr/bin/arm-plant /usr/bin/arm-controller /usr/bin/arm-bridge /usr/bin/armctl /usr/bin/arm-view \
              /usr/bin/arm-lcm-spy /lib/systemd/system/arm-plant@.service /lib/systemd/system/arm-controller@.service \
              /lib/systemd/system/arm-bridge@.service /etc/lcm-arm/arm.toml /usr/share/java/lcm-arm-types.jar \
              /usr/lib/python3/dist-packages/arm/__init__.py /usr/lib/python3/dist-packages/arm/joint_state_t.py \
              /usr/share/doc/lcm-arm/copyright /usr/share/doc/lcm-arm/changelog.gz /usr/share/doc/lcm-arm/README.md \
              /usr/share/doc/lcm-arm/deploying.md /usr/share/doc/lcm-arm/examples/two-machines.toml; do
    grep -qxF "$file" <<<"$contents" || problems+=("no $file")
  done
  grep -q '^/usr/local' <<<"$contents" && problems+=("files under /usr/local")
  grep -q '^ Depends: .*libc6' <<<"$info" || problems+=("no Depends from dpkg-shlibdeps (libc6 missing)")
  local conffiles
  conffiles=$(dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles)
  for file in $(grep '^/etc/lcm-arm/' <<<"$contents" | grep -v '/$'); do
    grep -qxF "$file" <<<"$conffiles" || problems+=("$file is not a conffile")
  done
  local tree unit
  tree=$(mktemp -d)
  dpkg-deb -x "$deb" "$tree"
  for unit in plant controller bridge; do
    grep -q "^ExecStart=/usr/bin/arm-$unit --config /etc/lcm-arm/%i.toml " "$tree/lib/systemd/system/arm-$unit@.service" ||
      problems+=("arm-$unit@.service: ExecStart is not /usr/bin/arm-$unit")
  done
  # arm-lcm-spy finds the types jar beside its own prefix: /usr/bin/../share/java.
  grep -qF '"$root/share/java/lcm-arm-types.jar"' "$tree/usr/bin/arm-lcm-spy" ||
    problems+=("arm-lcm-spy does not look for PREFIX/share/java/lcm-arm-types.jar")
  rm -rf "$tree"
  if [ ${#problems[@]} -gt 0 ]; then
    for file in "${problems[@]}"; do echo "package.sh: $deb: $file" >&2; done
    return 1
  fi
  echo "package.sh: $(wc -l <<<"$contents") entries, $(wc -l <<<"$conffiles") conffiles; $(grep '^ Depends:' <<<"$info")"
  # Errors fail; each warning left is explained in docs/deploying.md, "lintian".
  lintian --fail-on error --no-tag-display-limit "$deb" >&2 || die "lintian reports errors on $deb"
}

package_version() {
  local base
  base=$(sed -n 's/^project(lcm_arm VERSION \([0-9.]*\).*/\1/p' "$root/CMakeLists.txt")
  [ -n "$base" ] || die "no project VERSION in $root/CMakeLists.txt"
  if ! git -C "$root" rev-parse --git-dir >/dev/null 2>&1; then echo "$base"; return; fi
  local version
  version="$base+git$(git -C "$root" rev-list --count HEAD).g$(git -C "$root" rev-parse --short=7 HEAD)"
  git -C "$root" diff --quiet HEAD -- || version="$version.dirty"
  echo "$version"
}

if [ "${1:-}" = --check ]; then
  deb=${2:-$(ls -t "$root"/build/lcm-arm_*.deb 2>/dev/null | head -n 1 || true)}
  # 77: ctest's "skipped" (ctest -L package), when no package was built.
  [ -n "$deb" ] && [ -f "$deb" ] || { echo "package.sh: no package to check: run tools/package.sh first"; exit 77; }
  arm_install_packages dpkg-dev lintian >&2
  check_package "$deb"
  echo "$deb"
  exit 0
fi
[ $# -eq 0 ] || die "unknown argument '$1' (tools/package.sh [--check [DEB]])"

arm_install_deps >&2
# dpkg-shlibdeps for CPack's Depends, dpkg-buildflags; help2man for the man pages; lintian
arm_install_packages dpkg-dev help2man lintian >&2
version=${ARM_PACKAGE_VERSION:-$(package_version)}
# The changelog's date: the commit's, so that one commit gives one package.
SOURCE_DATE_EPOCH=$(git -C "$root" log -1 --format=%ct 2>/dev/null || date +%s)
export SOURCE_DATE_EPOCH
# Debian's flags (hardening: PIE, bindnow, fortify, stack protector) without -g: the package strips its programs.
export DEB_BUILD_MAINT_OPTIONS=hardening=+all
cxxflags="$(dpkg-buildflags --get CPPFLAGS) $(dpkg-buildflags --get CXXFLAGS | sed 's/\(^\| \)-g\( \|$\)/ /')"
ldflags=$(dpkg-buildflags --get LDFLAGS)
build="$root/build/package"
arm_cmake_build "$build" "build/package/ (Release, for /usr)" -S "$root" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX=/usr -DBUILD_TESTING=OFF -DBUILD_BENCHMARKS=OFF -DCMAKE_UNITY_BUILD=ON \
  -DCMAKE_CXX_FLAGS="$cxxflags" -DCMAKE_CXX_FLAGS_RELEASE="-DNDEBUG" -DCMAKE_EXE_LINKER_FLAGS="$ldflags" \
  -DARM_MAN_PAGES=ON -DARM_PACKAGE_VERSION="$version" >&2
[ -f "$build/lcmtypes/arm_lcmtypes/arm_lcmtypes.jar" ] ||
  die "the types jar was not built (a JDK and lcm.jar: default-jdk-headless, liblcm-java); see $build/build.log"
rm -rf "$build/cpack"
(cd "$build" && cpack -G DEB -B "$build/cpack" >"$build/cpack.log" 2>&1) ||
  { tail -n 30 "$build/cpack.log" >&2; die "cpack failed (log: $build/cpack.log)"; }
deb="$root/build/lcm-arm_${version}_amd64.deb"
mv "$build/cpack/lcm-arm_${version}_amd64.deb" "$deb"
check_package "$deb" >&2
echo "$deb"
