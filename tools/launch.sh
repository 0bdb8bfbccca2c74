#!/usr/bin/env bash
# Starts the lcm-arm processes that this machine runs in a deployment, and supervises them in the
# foreground: each line they print is prefixed with the process name; if one exits, launch.sh reports
# its status, stops the others and exits 1; on Ctrl-C (SIGINT) or SIGTERM it stops them all (SIGTERM,
# then SIGKILL after --stop-timeout) and exits 0 if they all stopped cleanly.
#
#   tools/launch.sh [DEPLOYMENT.toml] [--host NAME] [--lcm-url URL] [--config FILE] [--bin-dir DIR]
#                   [--arg PROCESS=ARG]... [--stop-timeout S] [--dry-run]
#
# Without a file it runs deploy/dev.toml: the whole simulated system on this machine. --host picks the
# machine in the file (default: this host's name; a host "*" matches any). --lcm-url and --config
# override the file; --arg adds one argument to one process (--arg plant=--lockstep). --dry-run prints
# the commands and starts nothing. Binaries come from --bin-dir, else this checkout's build/ (built on
# first use), else PATH. A deployment may hold several arms: [arms.NAME] gives each its channel prefix,
# and its own key files and config if it has them; a host then runs ARM.PROCESS (deploy/four-arms.toml).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# wait -n -p (which process ended) is bash 5.1's; Debian 12 has 5.2.
if [ "${BASH_VERSINFO[0]}" -lt 5 ] || { [ "${BASH_VERSINFO[0]}" -eq 5 ] && [ "${BASH_VERSINFO[1]}" -lt 1 ]; }; then
  echo "launch.sh: needs bash 5.1 or later, this is $BASH_VERSION" >&2
  exit 2
fi

deployment=""
host=$(hostname)
lcm_url_override=""
config_override=""
bin_dir=""
stop_timeout=5
dry_run=0
declare -a extra_args=()
usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --host) host=$2; shift 2 ;;
    --lcm-url) lcm_url_override=$2; shift 2 ;;
    --config) config_override=$2; shift 2 ;;
    --bin-dir) bin_dir=$2; shift 2 ;;
    --arg) extra_args+=("$2"); shift 2 ;;
    --stop-timeout) stop_timeout=$2; shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "launch.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
    *) [ -z "$deployment" ] || { echo "launch.sh: one deployment file only, got '$1'" >&2; exit 2; }
       deployment=$1; shift ;;
  esac
done
[ -n "$deployment" ] || deployment="$root/deploy/dev.toml"
[ -f "$deployment" ] || { echo "launch.sh: no deployment file '$deployment'" >&2; exit 2; }

# The deployment file, read by Python's tomllib: one line per setting, tab-separated.
plan=$(python3 - "$deployment" "$host" <<'PY'
import os, sys, tomllib
path, host = sys.argv[1], sys.argv[2]
PROCESSES = ("plant", "controller", "bridge", "view")
def fail(msg):
    print(f"launch.sh: {path}: {msg}", file=sys.stderr); sys.exit(2)
try:
    with open(path, "rb") as f:
        doc = tomllib.load(f)
except tomllib.TOMLDecodeError as e:
    fail(f"not valid TOML: {e}")
for key in doc:
    if key not in ("lcm_url", "config", "realtime", "arms", "hosts"):
        fail(f"unknown key '{key}' (expected lcm_url, config, realtime, arms, hosts)")
for key in ("lcm_url", "config", "realtime"):
    if not isinstance(doc.get(key, ""), str):
        fail(f"'{key}' must be a string")
# realtime: the loops' realtime.mode on this deployment's hosts, over the config's ("auto": where allowed).
realtime = doc.get("realtime", "")
if realtime not in ("", "auto", "on", "off"):
    fail(f"realtime = '{realtime}': expected \"auto\", \"on\" or \"off\"")
def beside(p):  # a path in the file is relative to the file's folder
    return p if not p or os.path.isabs(p) else os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), p))
# [arms.NAME]: several arms on one network, each with its channel prefix, and its own key and config if it has one.
arms = doc.get("arms", {})
if not isinstance(arms, dict):
    fail("'arms' must be a table of [arms.NAME]")
for arm, spec in arms.items():
    if not isinstance(spec, dict):
        fail(f"arms.{arm}: expected a table")
    for key in spec:
        if key not in ("channel_prefix", "key_file", "accept_key_file", "config"):
            fail(f"arms.{arm}: unknown key '{key}' (expected channel_prefix, key_file, accept_key_file, config)")
    for key in ("channel_prefix", "key_file", "accept_key_file", "config"):
        if not isinstance(spec.get(key, ""), str):
            fail(f"arms.{arm}.{key} must be a string")
    if not spec.get("channel_prefix"):
        fail(f"arms.{arm}: needs a channel_prefix, so that its channels are its own")
prefixes = [spec["channel_prefix"] for spec in arms.values()]
if len(set(prefixes)) != len(prefixes):
    fail("two arms have the same channel_prefix: each arm needs its own")
hosts = doc.get("hosts")
if not isinstance(hosts, dict) or not hosts:
    fail("no [hosts.NAME] table")
entry = hosts.get(host, hosts.get("*"))
if entry is None:
    fail(f"no host '{host}' (hosts: {', '.join(sorted(hosts))}); pick one with --host")
name = host if host in hosts else "*"
for key in entry:
    if key not in ("processes", "args"):
        fail(f"hosts.{name}: unknown key '{key}' (expected processes, args)")
processes = entry.get("processes", [])
if not isinstance(processes, list) or not processes:
    fail(f"hosts.{name}.processes: expected a non-empty list of {', '.join(PROCESSES)}, or ARM.PROCESS for an arm of [arms]")
args = entry.get("args", {})
config = beside(doc.get("config", ""))
print("lcm_url\t" + doc.get("lcm_url", ""))
for p in processes:
    arm, _, kind = p.rpartition(".") if isinstance(p, str) else ("", "", p)
    if kind not in PROCESSES:
        fail(f"hosts.{name}.processes: unknown process '{p}' (expected one of {', '.join(PROCESSES)}, or ARM.PROCESS)")
    if arm and arm not in arms:
        fail(f"hosts.{name}.processes: '{p}' names arm '{arm}', which has no [arms.{arm}] table")
    extra = []
    process_config = config
    if arm:
        spec = arms[arm]
        extra = ["--channel-prefix", spec["channel_prefix"]]
        for key in ("key_file", "accept_key_file"):  # each arm its own keys, and its own rotation
            if spec.get(key):
                extra += ["--set", f"security.{key} = '" + beside(spec[key]) + "'"]
        process_config = beside(spec.get("config", "")) or config
    if realtime and kind != "view":  # arm-view is no control loop
        extra += ["--realtime-mode", realtime]
    print("\t".join(["process", p, kind, process_config] + extra + args.get(p, [])))
if len(set(processes)) != len(processes):
    fail(f"hosts.{name}.processes: a process is named twice")
for p, a in args.items():
    if p not in processes or not isinstance(a, list) or not all(isinstance(x, str) for x in a):
        fail(f"hosts.{name}.args.{p}: expected a list of strings for a process of this host")
PY
)

lcm_url="" processes=()
declare -A process_args=() kind_of=() config_of=()
while IFS=$'\t' read -r -a fields; do
  case "${fields[0]}" in
    lcm_url) lcm_url=${fields[1]:-} ;;
    process) processes+=("${fields[1]}"); kind_of[${fields[1]}]=${fields[2]}; config_of[${fields[1]}]=${fields[3]}
             process_args[${fields[1]}]=$(printf '%s\t' "${fields[@]:4}") ;;
  esac
done <<<"$plan"
[ -z "$lcm_url_override" ] || lcm_url=$lcm_url_override
for extra in "${extra_args[@]}"; do
  p=${extra%%=*}
  [ -n "${process_args[$p]+set}" ] || { echo "launch.sh: --arg $extra: '$p' does not run on this host (${processes[*]})" >&2; exit 2; }
  process_args[$p]+="${extra#*=}"$'\t'
done

binary_of() {  # the program of a process: --bin-dir, this checkout's build/, then PATH
  local program="arm-$1"
  local candidates=()
  [ -z "$bin_dir" ] || candidates+=("$bin_dir/$program" "$bin_dir/$1/$program")
  [ -n "$bin_dir" ] || candidates+=("$root/build/$1/$program")
  for c in "${candidates[@]}"; do [ -x "$c" ] && { echo "$c"; return 0; }; done
  command -v "$program" || return 1
}

missing=()
[ "$dry_run" = 1 ] || for p in "${processes[@]}"; do
  binary_of "${kind_of[$p]}" >/dev/null || missing+=("arm-${kind_of[$p]}")
done
[ ${#missing[@]} -eq 0 ] || mapfile -t missing < <(printf '%s\n' "${missing[@]}" | sort -u)
if [ ${#missing[@]} -gt 0 ]; then
  [ -z "$bin_dir" ] && [ -f "$root/CMakeLists.txt" ] || { echo "launch.sh: cannot find ${missing[*]}" >&2; exit 2; }
  echo "launch.sh: building ${missing[*]} into build/"
  # shellcheck source=tools/deps.sh
  source "$root/tools/deps.sh"
  arm_install_deps
  arm_build "$root" "${missing[@]}"
fi

label_of() { case "$1" in *.*) echo "$1" ;; *) echo "arm-$1" ;; esac; }  # arm-plant; left.plant
width=6  # "launch"
for p in "${processes[@]}"; do [ ${#p} -le $width ] || width=${#p}; done
say() { printf "%-${width}s | %s\n" launch "$*"; }

declare -a commands=()
for p in "${processes[@]}"; do
  IFS=$'\t' read -r -a args <<<"${process_args[$p]}" || true
  cmd=("$(binary_of "${kind_of[$p]}" || echo "arm-${kind_of[$p]}")")
  config=${config_override:-${config_of[$p]}}
  [ -z "$config" ] || cmd+=(--config "$config")
  [ -z "$lcm_url" ] || cmd+=(--lcm-url "$lcm_url")
  cmd+=("${args[@]}")
  commands+=("$(printf '%q ' "${cmd[@]}")")
done

shown_url=${lcm_url:-"LCM's default (this host only)"}
say "host '$host', deployment ${deployment#"$root"/}: ${processes[*]}; LCM URL $shown_url"
if [ "$dry_run" = 1 ]; then
  for i in "${!processes[@]}"; do printf '%s\n' "${commands[$i]}"; done
  exit 0
fi

declare -A name_of=()
pids=() prefixers=()
run_dir=$(mktemp -d "${TMPDIR:-/tmp}/lcm-arm-launch.XXXXXX")  # the FIFOs to the prefixers
stopped=0
on_exit() {  # also when launch.sh itself fails: leave no process behind
  [ "$stopped" = 1 ] || for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  rm -rf "$run_dir"
}
trap on_exit EXIT
stopping=0
trap 'stopping=1' INT TERM
for i in "${!processes[@]}"; do
  p=${processes[$i]}
  mkfifo "$run_dir/$p"
  # The prefixer outlives a Ctrl-C, so the last lines of a stopping process still get through.
  ( trap '' INT TERM; exec sed -u "s#^#$(printf "%-${width}s | " "$p")#" <"$run_dir/$p" ) &
  prefixers+=($!)
  eval "exec ${commands[$i]}" >"$run_dir/$p" 2>&1 </dev/null &
  pids+=($!)
  name_of[$!]=$(label_of "$p")
  say "started ${name_of[$!]} (pid $!)"
done

describe() {  # describe STATUS: how a process ended
  if [ "$1" -gt 128 ]; then echo "was killed by signal $(($1 - 128)) (SIG$(kill -l "$1"))"; else echo "exited with status $1"; fi
}

failed=0
while [ "$stopping" = 0 ]; do
  done_pid=""
  status=0
  wait -n -p done_pid "${pids[@]}" || status=$?
  [ -n "${done_pid:-}" ] || continue  # a signal interrupted wait
  say "${name_of[$done_pid]} $(describe "$status") while running: stopping the others"
  failed=1
  live=()
  for pid in "${pids[@]}"; do [ "$pid" = "$done_pid" ] || live+=("$pid"); done
  pids=("${live[@]}")
  break
done
trap '' INT TERM
[ "$failed" = 1 ] || say "stopping ${processes[*]}"

for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
# Whatever has not stopped when the timeout runs out is killed; the statuses below tell which.
( sleep "$stop_timeout"; for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done ) >/dev/null 2>&1 &
killer=$!
for pid in "${pids[@]}"; do
  status=0
  wait "$pid" || status=$?
  if [ "$status" -eq 137 ]; then
    say "${name_of[$pid]} did not stop within ${stop_timeout} s after SIGTERM: killed"
    failed=1
  else
    say "${name_of[$pid]} $(describe "$status")"
    [ "$status" -eq 0 ] || failed=1
  fi
done
stopped=1
kill "$killer" 2>/dev/null || true
wait "$killer" 2>/dev/null || true
# A process stopped before it opened its FIFO (one that failed at once, the others stopped at its heels) leaves its
# prefixer waiting to open the reading end, for ever: an empty writer lets it through to the end of its input.
# Opened non-blocking, the writer fails at once where no prefixer waits; poked until each prefixer has ended.
for i in "${!processes[@]}"; do
  for _ in $(seq 50); do
    kill -0 "${prefixers[$i]}" 2>/dev/null || break
    dd if=/dev/null of="$run_dir/${processes[$i]}" oflag=nonblock conv=notrunc status=none 2>/dev/null || true
    sleep 0.1
  done
done
wait "${prefixers[@]}" 2>/dev/null || true
if [ "$failed" = 0 ]; then say "all stopped cleanly"; exit 0; fi
exit 1
