#!/usr/bin/env bash
# Starts lcm-spy with lcm-arm's message types, so that every channel shows its decoded fields.
# Debian 12's /usr/bin/lcm-spy passes -Xincgc, which Java 17 refuses, and ignores CLASSPATH: this script
# runs lcm.spy.Spy directly instead, with LCM's jars (Debian's or an LCM installed from source) and ours.
#
#   tools/lcm-spy.sh [--lcm-url URL] [--config FILE] [--types-jar JAR] [--dry-run|--print-url|--print-classpath]
#
# The LCM URL is chosen as the processes choose it: --lcm-url, else [lcm] url of --config FILE, else
# LCM_DEFAULT_URL, else LCM's default (udpm://239.255.76.67:7667?ttl=0).
# Jars: LCM_JAR and JCHART2D_JAR override the search for lcm.jar and jchart2d; ARM_TYPES_JAR or
# --types-jar overrides ours (default: build/lcmtypes/arm_lcmtypes/arm_lcmtypes.jar, or
# PREFIX/share/java/lcm-arm-types.jar when this script is installed in PREFIX/bin).
# --dry-run prints the java command line instead of running it; --print-url and --print-classpath print
# the URL chosen ("" for LCM's default) and the class path.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)

die() { echo "lcm-spy.sh: $*" >&2; exit 1; }

url="" config="" types_jar=${ARM_TYPES_JAR:-} print=""
while [ $# -gt 0 ]; do
  case "$1" in
    --lcm-url) url=$2; shift 2 ;;
    --lcm-url=*) url=${1#*=}; shift ;;
    --config) config=$2; shift 2 ;;
    --types-jar) types_jar=$2; shift 2 ;;
    --dry-run|--print-url|--print-classpath) print=${1#--}; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "lcm-spy.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done

if [ -z "$url" ] && [ -n "$config" ]; then
  [ -r "$config" ] || { echo "lcm-spy.sh: cannot read config file '$config'" >&2; exit 2; }
  command -v python3 >/dev/null || die "python3 is needed to read '$config' (Debian package python3)"
  url=$(python3 - "$config" <<'EOF'
import sys, tomllib
try:
    with open(sys.argv[1], "rb") as f:
        print(tomllib.load(f).get("lcm", {}).get("url", ""))
except (OSError, tomllib.TOMLDecodeError) as e:
    sys.exit(f"lcm-spy.sh: config file '{sys.argv[1]}': {e}")
EOF
) || exit 2
fi
[ -z "$url" ] && url=${LCM_DEFAULT_URL:-}
[ "$print" = print-url ] && { echo "$url"; exit 0; }

command -v java >/dev/null || die "java not found: install Debian's default-jre (or default-jdk-headless)"

# lcm.jar: Debian's liblcm-java, or an LCM installed from source (PREFIX/share/java, also named by pkg-config).
find_lcm_jar() {
  if [ -n "${LCM_JAR:-}" ]; then
    [ -r "$LCM_JAR" ] && echo "$LCM_JAR"
    return 0
  fi
  local candidates=()
  command -v pkg-config >/dev/null && candidates+=("$(pkg-config --variable=classpath lcm-java 2>/dev/null || true)")
  local gen
  gen=$(command -v lcm-gen || true)
  [ -n "$gen" ] && candidates+=("$(dirname "$(readlink -f "$gen")")/../share/java/lcm.jar")
  candidates+=(/usr/local/share/java/lcm.jar /usr/share/java/lcm.jar)
  local c
  for c in "${candidates[@]}"; do
    if [ -n "$c" ] && [ -r "$c" ]; then echo "$c"; return 0; fi
  done
}
lcm_jar=$(find_lcm_jar)
[ -n "$lcm_jar" ] || die "lcm.jar not found${LCM_JAR:+ (LCM_JAR=$LCM_JAR)}: install Debian's liblcm-java, or set LCM_JAR"
java_dir=$(dirname "$lcm_jar")

# jchart2d (lcm-spy's charts) and, for a source install, the jars it depends on, beside lcm.jar.
jars=("$lcm_jar")
if [ -n "${JCHART2D_JAR:-}" ]; then
  [ -r "$JCHART2D_JAR" ] || die "JCHART2D_JAR=$JCHART2D_JAR is not readable"
  jars+=("$JCHART2D_JAR")
else
  chart=""
  for c in "$java_dir"/jchart2d.jar "$java_dir"/jchart2d-*.jar /usr/share/java/jchart2d.jar; do
    [ -r "$c" ] && { chart=$c; break; }
  done
  [ -n "$chart" ] || die "jchart2d.jar not found beside $lcm_jar or in /usr/share/java: install Debian's libjchart2d-java, or set JCHART2D_JAR"
  jars+=("$chart")
fi
# Debian's jchart2d finds its own dependencies; a source install puts its bundled ones beside lcm.jar.
if [ "$java_dir" != /usr/share/java ]; then
  for dep in xmlgraphics-commons jide-oss; do
    for c in "$java_dir/$dep".jar "$java_dir/$dep"-*.jar; do
      if [ -r "$c" ]; then jars+=("$c"); break; fi
    done
  done
fi

if [ -z "$types_jar" ]; then
  for c in "$root/build/lcmtypes/arm_lcmtypes/arm_lcmtypes.jar" "$root/share/java/lcm-arm-types.jar"; do
    [ -r "$c" ] && { types_jar=$c; break; }
  done
  [ -n "$types_jar" ] || die "arm_lcmtypes.jar not found: build it (tools/deps.sh installs default-jdk-headless; then cmake --build build --target arm_lcmtypes_jar), or pass --types-jar"
fi
[ -r "$types_jar" ] || die "types jar '$types_jar' is not readable"
jars+=("$types_jar")

classpath=$(IFS=:; echo "${jars[*]}")
cmd=(java -Djava.net.preferIPv4Stack=true -Xmx256m -cp "$classpath" lcm.spy.Spy)
[ -n "$url" ] && cmd+=(--lcm-url "$url")
case $print in
  print-classpath) echo "$classpath"; exit 0 ;;
  dry-run) printf '%q ' "${cmd[@]}"; echo; exit 0 ;;
esac
# lcm-spy's type finder also reads CLASSPATH; a stale one must not shadow our jar.
unset CLASSPATH
exec "${cmd[@]}"
